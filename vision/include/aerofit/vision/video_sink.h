// Writing frames to a video file with a codec OpenCV's FFmpeg backend encodes
// on Debian, chosen by the extension:
//
//   .avi   MJPG (Motion JPEG, quality 95): every frame a JPEG; the default for
//          clips meant to be tracked again
//   .mp4, .m4v, .mov   mp4v (MPEG-4 part 2)
//   .mkv   FFV1 (lossless)
//
// Every one of them reads back with VideoSource (tests/vision check it).
#ifndef AEROFIT_VISION_VIDEO_SINK_H_
#define AEROFIT_VISION_VIDEO_SINK_H_

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

namespace aerofit {

class VideoSink {
 public:
  // Opens `path` for writing; `extension_of` names the file whose extension
  // picks the codec (the final name when `path` is a temporary). Throws
  // InputError for an unknown extension or a file that cannot be created.
  VideoSink(const std::string& path, double fps, cv::Size size,
            const std::string& extension_of = "");
  ~VideoSink();
  VideoSink(const VideoSink&) = delete;
  VideoSink& operator=(const VideoSink&) = delete;

  // Writes one 8-bit BGR frame of the sink's size.
  void Write(const cv::Mat& frame);
  // Finishes the file; the destructor does it too.
  void Close();

  static bool IsVideoExtension(const std::string& path);

 private:
  std::string path_;
  cv::Size size_;
  cv::VideoWriter writer_;
};

}  // namespace aerofit

#endif  // AEROFIT_VISION_VIDEO_SINK_H_
