// The static scene behind the object, for a fixed camera.
//
// Initialised as the per-pixel median of frames sampled across the whole
// video (the object, moving, is at any pixel in only a few of them), then
// followed by a running average that skips foreground pixels:
//   B <- (1 - a) B + a I   where the pixel is not foreground,
// every other frame at the detection scale and every `full_interval` frames at
// full resolution (a = 1 - (1 - a)^interval there), so that slow drift and
// lighting changes are absorbed. When detection works only in windows
// (tracker.h), those updates are made in the windows only, and the rest of
// the image catches up at the next whole-frame update with one update at
// each scale (the same rate): outside the windows the background follows
// the scene more slowly (one update per whole-frame scan instead of one per
// 2 and per `full_interval` frames). The sensor noise per channel is estimated
// once, robustly, from the first frame's difference to the median.
#ifndef AEROFIT_VISION_BACKGROUND_MODEL_H_
#define AEROFIT_VISION_BACKGROUND_MODEL_H_

#include <opencv2/core.hpp>
#include <vector>

namespace aerofit {

// The per-pixel median of 8-bit images of one size and type.
cv::Mat MedianImage(const std::vector<cv::Mat>& images);

// A frame at the detection scale: 2x2 area averages for scale 2 (OpenCV's
// fast path), bilinear samples for other scales (area averaging by 3 is
// eight times slower and detection does not need it).
void Downsample(const cv::Mat& full, int scale, cv::Mat* small);

class BackgroundModel {
 public:
  // `scale`: detection images are `scale` times smaller (1, 2, 4).
  BackgroundModel(const cv::Mat& initial_bgr, int scale, double rate = 0.02, int full_interval = 8);

  int scale() const { return scale_; }
  const cv::Mat& full() const { return full_; }    // CV_8UC3, full resolution
  const cv::Mat& small() const { return small_; }  // CV_8UC3, detection scale
  // Robust per-channel noise sigma of a frame against the background (grey
  // levels); 0 until EstimateNoise was called.
  double noise_sigma() const { return noise_sigma_; }
  void EstimateNoise(const cv::Mat& frame_bgr);

  // Absorbs a frame: `small_bgr` at detection scale, `foreground_small` its
  // foreground mask (non-zero = do not update).
  void Update(const cv::Mat& frame_bgr, const cv::Mat& small_bgr, const cv::Mat& foreground_small);
  // The same in `windows_small` only (rectangles at detection scale, inside
  // the image; `small_bgr` and `foreground_small` need be valid only there).
  void Update(const cv::Mat& frame_bgr, const cv::Mat& small_bgr, const cv::Mat& foreground_small,
              const std::vector<cv::Rect>& windows_small);

 private:
  int scale_;
  double rate_;
  int full_interval_;
  int frames_ = 0;
  // An update at this scale was made in windows only since the last
  // whole-frame update.
  bool small_owed_ = false, full_owed_ = false;
  cv::Mat full_, full_f_, small_, small_f_;
  double noise_sigma_ = 0.0;
};

}  // namespace aerofit

#endif  // AEROFIT_VISION_BACKGROUND_MODEL_H_
