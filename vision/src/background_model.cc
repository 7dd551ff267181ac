#include "aerofit/vision/background_model.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace aerofit {

cv::Mat MedianImage(const std::vector<cv::Mat>& images) {
  CV_Assert(!images.empty());
  const cv::Mat& first = images[0];
  CV_Assert(first.depth() == CV_8U);
  for (const cv::Mat& m : images) {
    CV_Assert(m.size() == first.size() && m.type() == first.type() && m.isContinuous());
  }
  cv::Mat out(first.size(), first.type());
  const std::size_t n = images.size();
  const std::size_t total = first.total() * first.channels();
  std::vector<const uchar*> src(n);
  for (std::size_t i = 0; i < n; ++i) src[i] = images[i].ptr<uchar>();
  uchar* dst = out.ptr<uchar>();
  std::vector<uchar> values(n);
  for (std::size_t p = 0; p < total; ++p) {
    for (std::size_t i = 0; i < n; ++i) values[i] = src[i][p];
    std::nth_element(values.begin(), values.begin() + n / 2, values.end());
    dst[p] = values[n / 2];
  }
  return out;
}

void Downsample(const cv::Mat& full, int scale, cv::Mat* small) {
  if (scale == 1) {
    *small = full;
    return;
  }
  const cv::Size size(full.cols / scale, full.rows / scale);
  cv::resize(full, *small, size, 0, 0, scale == 2 ? cv::INTER_AREA : cv::INTER_LINEAR);
}

BackgroundModel::BackgroundModel(const cv::Mat& initial_bgr, int scale, double rate,
                                 int full_interval)
    : scale_(scale), rate_(rate), full_interval_(full_interval) {
  CV_Assert(initial_bgr.type() == CV_8UC3 && scale >= 1);
  full_ = initial_bgr.clone();
  full_.convertTo(full_f_, CV_32FC3);
  Downsample(full_, scale_, &small_);
  if (scale_ == 1) small_ = small_.clone();
  small_.convertTo(small_f_, CV_32FC3);
}

void BackgroundModel::EstimateNoise(const cv::Mat& frame_bgr) {
  // Median absolute difference on a sparse grid, per channel, pooled:
  // sigma = 1.4826 MAD for Gaussian noise. Pixels far off (the object,
  // anything moving) do not move a median.
  std::vector<float> diffs;
  diffs.reserve(frame_bgr.total() / 9 * 3 + 3);
  for (int y = 1; y < frame_bgr.rows; y += 3) {
    const cv::Vec3b* a = frame_bgr.ptr<cv::Vec3b>(y);
    const cv::Vec3b* b = full_.ptr<cv::Vec3b>(y);
    for (int x = 1; x < frame_bgr.cols; x += 3) {
      for (int c = 0; c < 3; ++c) {
        diffs.push_back(std::abs(static_cast<float>(a[x][c]) - b[x][c]));
      }
    }
  }
  if (diffs.empty()) return;
  std::nth_element(diffs.begin(), diffs.begin() + diffs.size() / 2, diffs.end());
  // Rounding to integers makes the MAD of small noise coarse: at least 0.5.
  noise_sigma_ = 1.4826 * std::max(0.5f, diffs[diffs.size() / 2]);
}

void BackgroundModel::Update(const cv::Mat& frame_bgr, const cv::Mat& small_bgr,
                             const cv::Mat& foreground_small) {
  ++frames_;
  cv::Mat keep;
  cv::bitwise_not(foreground_small, keep);
  // Every other frame at twice the rate: the same time constant, half the cost.
  if (frames_ % 2 == 0) {
    cv::accumulateWeighted(small_bgr, small_f_, 1.0 - (1.0 - rate_) * (1.0 - rate_), keep);
    small_f_.convertTo(small_, CV_8UC3);
  }
  if (full_interval_ > 0 && frames_ % full_interval_ == 0) {
    cv::Mat keep_full;
    if (scale_ == 1) {
      keep_full = keep;
    } else {
      cv::resize(keep, keep_full, full_.size(), 0, 0, cv::INTER_NEAREST);
    }
    const double a = 1.0 - std::pow(1.0 - rate_, full_interval_);
    cv::accumulateWeighted(frame_bgr, full_f_, a, keep_full);
    full_f_.convertTo(full_, CV_8UC3);
  }
}

}  // namespace aerofit
