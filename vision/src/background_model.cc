#include "aerofit/vision/background_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "huge_pages.h"

namespace aerofit {

namespace {

// Compiled for AVX-512, AVX2 and baseline x86-64, the CPU's chosen at load
// time (as core/src/target_clones.h does for the element loops).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(AEROFIT_NO_TARGET_CLONES) && !defined(__SANITIZE_ADDRESS__)
#define AEROFIT_MEDIAN_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define AEROFIT_MEDIAN_CLONES
#endif

// The k-th smallest (from 0) of the n < 256 bytes src[i][p] of the kChunk
// positions p from p0: the largest r with #{i : src[i][p] < r} <= k, built
// bit by bit from the top (the count grows with r), which is the value
// std::nth_element puts at k, without sorting anything. Positions are
// independent, so the loops vectorise; the chunk of every image stays in
// the L1 cache for the eight passes.
// GCC's and Clang's vector extension: 64 bytes, which each target splits
// into the vectors it has (AVX-512: one, AVX2: two, SSE2: four); the
// compiler alone did not vectorise these loops.
typedef uchar Bytes __attribute__((vector_size(64)));
constexpr std::size_t kLanes = sizeof(Bytes), kVectors = 4, kChunk = kLanes * kVectors;
AEROFIT_MEDIAN_CLONES
void SelectKth(const uchar* const* src, std::size_t n, std::size_t p0, uchar k, uchar* dst) {
  Bytes r[kVectors] = {};
  for (int bit = 7; bit >= 0; --bit) {
    const uchar b = static_cast<uchar>(1u << bit);
    Bytes t[kVectors], below[kVectors] = {};
    for (std::size_t v = 0; v < kVectors; ++v) t[v] = r[v] | b;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t v = 0; v < kVectors; ++v) {
        Bytes x;
        std::memcpy(&x, src[i] + p0 + v * kLanes, kLanes);
        below[v] -= (x < t[v]);  // a true comparison is all ones: -1
      }
    }
    for (std::size_t v = 0; v < kVectors; ++v) r[v] = below[v] <= k ? t[v] : r[v];
  }
  std::memcpy(dst + p0, r, kChunk);
}

// The same by std::nth_element, for 256 images or more.
void NthElement(const uchar* const* src, std::size_t n, std::size_t begin, std::size_t end,
                uchar* dst) {
  std::vector<uchar> values(n);
  for (std::size_t p = begin; p < end; ++p) {
    for (std::size_t i = 0; i < n; ++i) values[i] = src[i][p];
    std::nth_element(values.begin(), values.begin() + n / 2, values.end());
    dst[p] = values[n / 2];
  }
}

}  // namespace

cv::Mat MedianImage(const std::vector<cv::Mat>& images) {
  CV_Assert(!images.empty());
  const cv::Mat& first = images[0];
  CV_Assert(first.depth() == CV_8U);
  for (const cv::Mat& m : images) {
    CV_Assert(m.size() == first.size() && m.type() == first.type() && m.isContinuous());
  }
  cv::Mat out;
  out.allocator = HugePageAllocator();  // huge_pages.h
  out.create(first.size(), first.type());
  const std::size_t n = images.size();
  const std::size_t total = first.total() * first.channels();
  std::vector<const uchar*> src(n);
  for (std::size_t i = 0; i < n; ++i) src[i] = images[i].ptr<uchar>();
  uchar* dst = out.ptr<uchar>();
  // The upper median (the value at n / 2 of the sorted n), in stripes
  // across OpenCV's threads; the result does not depend on their number.
  constexpr std::size_t kStripe = 1 << 16;
  const int stripes = static_cast<int>((total + kStripe - 1) / kStripe);
  cv::parallel_for_(cv::Range(0, stripes), [&](const cv::Range& range) {
    const std::size_t begin = range.start * kStripe;
    const std::size_t end = std::min(total, range.end * kStripe);
    std::size_t p = begin;
    if (n < 256) {
      for (; p + kChunk <= end; p += kChunk) {
        SelectKth(src.data(), n, p, static_cast<uchar>(n / 2), dst);
      }
    }
    NthElement(src.data(), n, p, end, dst);
  });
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
  // The model's images in huge pages (huge_pages.h): made once, kept all along.
  for (cv::Mat* m : {&full_, &full_f_, &small_, &small_f_}) m->allocator = HugePageAllocator();
  initial_bgr.copyTo(full_);
  full_.convertTo(full_f_, CV_32FC3);
  if (scale_ == 1) {
    full_.copyTo(small_);
  } else {
    Downsample(full_, scale_, &small_);
  }
  small_.convertTo(small_f_, CV_32FC3);
}

void BackgroundModel::EstimateNoise(const cv::Mat& frame_bgr) {
  // Median absolute difference on a sparse grid, per channel, pooled:
  // sigma = 1.4826 MAD for Gaussian noise. Pixels far off (the object,
  // anything moving) do not move a median.
  // The differences are the integers 0..255: the median (the value at n / 2
  // of the sorted n, which std::nth_element gave before) from their counts.
  std::array<std::size_t, 256> counts{};
  std::size_t n = 0;
  for (int y = 1; y < frame_bgr.rows; y += 3) {
    const cv::Vec3b* a = frame_bgr.ptr<cv::Vec3b>(y);
    const cv::Vec3b* b = full_.ptr<cv::Vec3b>(y);
    for (int x = 1; x < frame_bgr.cols; x += 3) {
      for (int c = 0; c < 3; ++c) ++counts[std::abs(int{a[x][c]} - int{b[x][c]})];
      n += 3;
    }
  }
  if (n == 0) return;
  int median = 0;
  for (std::size_t below = 0; below + counts[median] <= n / 2; ++median) below += counts[median];
  // Rounding to integers makes the MAD of small noise coarse: at least 0.5.
  noise_sigma_ = 1.4826 * std::max(0.5f, static_cast<float>(median));
}

void BackgroundModel::Update(const cv::Mat& frame_bgr, const cv::Mat& small_bgr,
                             const cv::Mat& foreground_small) {
  ++frames_;
  cv::Mat keep;
  cv::bitwise_not(foreground_small, keep);
  // Every other frame at twice the rate: the same time constant, half the
  // cost; and whenever the image outside the windows missed an update.
  if (frames_ % 2 == 0 || small_owed_) {
    cv::accumulateWeighted(small_bgr, small_f_, 1.0 - (1.0 - rate_) * (1.0 - rate_), keep);
    small_f_.convertTo(small_, CV_8UC3);
    small_owed_ = false;
  }
  if (full_interval_ > 0 && (frames_ % full_interval_ == 0 || full_owed_)) {
    cv::Mat keep_full;
    if (scale_ == 1) {
      keep_full = keep;
    } else {
      cv::resize(keep, keep_full, full_.size(), 0, 0, cv::INTER_NEAREST);
    }
    const double a = 1.0 - std::pow(1.0 - rate_, full_interval_);
    cv::accumulateWeighted(frame_bgr, full_f_, a, keep_full);
    full_f_.convertTo(full_, CV_8UC3);
    full_owed_ = false;
  }
}

void BackgroundModel::Update(const cv::Mat& frame_bgr, const cv::Mat& small_bgr,
                             const cv::Mat& foreground_small,
                             const std::vector<cv::Rect>& windows_small) {
  ++frames_;
  const bool small_due = frames_ % 2 == 0;
  const bool full_due = full_interval_ > 0 && frames_ % full_interval_ == 0;
  if (!small_due && !full_due) return;
  // Overlapping windows are updated once: each pixel once per frame
  // (`done` over the windows' bounding box).
  const cv::Rect image(0, 0, small_.cols, small_.rows);
  cv::Rect bound;
  for (const cv::Rect& w0 : windows_small) bound |= w0 & image;
  cv::Mat done_box(bound.size(), CV_8U, cv::Scalar(0));
  auto done = [&](const cv::Rect& w) { return done_box(w - bound.tl()); };
  const double a_small = 1.0 - (1.0 - rate_) * (1.0 - rate_);
  const double a_full = 1.0 - std::pow(1.0 - rate_, full_interval_);
  for (const cv::Rect& w0 : windows_small) {
    const cv::Rect w = w0 & image;
    if (w.area() == 0) continue;
    cv::Mat keep = done(w) | foreground_small(w);
    cv::bitwise_not(keep, keep);
    if (small_due) {
      cv::Mat f = small_f_(w), b = small_(w);
      cv::accumulateWeighted(small_bgr(w), f, a_small, keep);
      f.convertTo(b, CV_8UC3);
    }
    if (full_due) {
      const cv::Rect wf(w.x * scale_, w.y * scale_, w.width * scale_, w.height * scale_);
      cv::Mat keep_full;
      if (scale_ == 1) {
        keep_full = keep;
      } else {
        cv::resize(keep, keep_full, wf.size(), 0, 0, cv::INTER_NEAREST);
      }
      cv::Mat f = full_f_(wf), b = full_(wf);
      cv::accumulateWeighted(frame_bgr(wf), f, a_full, keep_full);
      f.convertTo(b, CV_8UC3);
    }
    done(w).setTo(255);
  }
  small_owed_ = small_owed_ || small_due;
  full_owed_ = full_owed_ || full_due;
}

}  // namespace aerofit
