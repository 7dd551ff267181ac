// Images backed by transparent huge pages. On these machines the first touch
// of a fresh 4 KiB page costs about 10 us (a fault and the page's clearing):
// a new 1280x720 float image, 2700 pages, costs more than decoding a frame.
// A 2 MiB page is one fault and clears at memory speed.
#ifndef AEROFIT_VISION_SRC_HUGE_PAGES_H_
#define AEROFIT_VISION_SRC_HUGE_PAGES_H_

#include <cstddef>
#include <opencv2/core.hpp>

namespace aerofit {

// An allocator for cv::Mat (set `mat.allocator` before `create`) that maps
// buffers of 256 KiB and more on their own (in 2 MiB steps), asking for huge pages
// (madvise; the system may refuse), and leaves smaller ones, and any it
// could not map, to OpenCV's. The pixels are the same either way.
cv::MatAllocator* HugePageAllocator();

// `bytes` of fresh memory that asks for huge pages (mmap, then madvise; the
// system may refuse the huge pages and still give the memory), nullptr if
// it cannot be mapped. MAP_NORESERVE: a block reserved for frames that
// may not come costs nothing until it is touched. Free with UnmapHugePages.
void* MapHugePages(std::size_t bytes);
void UnmapHugePages(void* p, std::size_t bytes);

}  // namespace aerofit

#endif  // AEROFIT_VISION_SRC_HUGE_PAGES_H_
