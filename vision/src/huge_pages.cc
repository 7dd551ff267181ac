#include "huge_pages.h"

#include <sys/mman.h>

namespace aerofit {
namespace {

constexpr std::size_t kMinBytes = std::size_t{256} << 10;
constexpr std::size_t kHugePage = std::size_t{2} << 20;

std::size_t Mapped(std::size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }

class HugePages : public cv::MatAllocator {
 public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data0, std::size_t* step,
                         cv::AccessFlag flags, cv::UMatUsageFlags usage) const override {
    std::size_t total = CV_ELEM_SIZE(type);
    for (int i = dims - 1; i >= 0; --i) total *= sizes[i];
    if (data0 != nullptr || total < kMinBytes) {
      return cv::Mat::getStdAllocator()->allocate(dims, sizes, type, data0, step, flags, usage);
    }
    void* p = MapHugePages(Mapped(total));
    if (p == nullptr) {
      return cv::Mat::getStdAllocator()->allocate(dims, sizes, type, data0, step, flags, usage);
    }
    // Continuous rows, as OpenCV's own allocator lays them out.
    if (step != nullptr) {
      std::size_t s = CV_ELEM_SIZE(type);
      for (int i = dims - 1; i >= 0; --i) {
        step[i] = s;
        s *= sizes[i];
      }
    }
    cv::UMatData* u = new cv::UMatData(this);
    u->data = u->origdata = static_cast<uchar*>(p);
    u->size = total;
    return u;
  }
  bool allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const override {
    return u != nullptr;
  }
  void deallocate(cv::UMatData* u) const override {
    if (u == nullptr) return;
    CV_Assert(u->urefcount == 0 && u->refcount == 0);
    UnmapHugePages(u->origdata, Mapped(u->size));
    delete u;
  }
};

}  // namespace

void* MapHugePages(std::size_t bytes) {
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE,
                 MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p == MAP_FAILED) return nullptr;
#ifdef MADV_HUGEPAGE
  madvise(p, bytes, MADV_HUGEPAGE);
#endif
  return p;
}

void UnmapHugePages(void* p, std::size_t bytes) {
  if (p != nullptr) munmap(p, bytes);
}

cv::MatAllocator* HugePageAllocator() {
  static HugePages* const allocator = new HugePages;  // never destroyed: Mats may outlive statics
  return allocator;
}

}  // namespace aerofit
