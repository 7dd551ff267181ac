// MedianImage against its definition: per pixel and channel, the value
// std::nth_element puts at n / 2 of the n images' values. The model's
// images and noise estimate (whose buffers of 256 KiB and more are mapped
// in huge pages, vision/src/huge_pages.h) against the same made with
// OpenCV's own buffers.
#include "aerofit/vision/background_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace aerofit {
namespace {

cv::Mat NthElementMedian(const std::vector<cv::Mat>& images) {
  cv::Mat out(images[0].size(), images[0].type());
  const std::size_t total = out.total() * out.channels();
  std::vector<uchar> values(images.size());
  for (std::size_t p = 0; p < total; ++p) {
    for (std::size_t i = 0; i < images.size(); ++i) values[i] = images[i].ptr<uchar>()[p];
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    out.ptr<uchar>()[p] = values[values.size() / 2];
  }
  return out;
}

TEST(MedianImageTest, IsTheNthElementOfEveryPixel) {
  cv::RNG rng(17);
  // Odd and even counts, one image, and more than 255 (the wider counters);
  // a size that is no multiple of the chunks; values spread over the whole
  // range, and clustered (ties).
  // The last case is larger than one stripe (65536 values).
  for (int n : {1, 2, 3, 4, 25, 26, 49, 50, 300, 7}) {
    const cv::Size size = n == 7 ? cv::Size(211, 150) : cv::Size(71, 37);
    std::vector<cv::Mat> images;
    for (int i = 0; i < n; ++i) {
      cv::Mat m(size, CV_8UC3);
      rng.fill(m, cv::RNG::UNIFORM, 0, 256);
      if (i % 3 == 0) m(cv::Rect(0, 0, 20, 10)).setTo(cv::Scalar(0, 128, 255));
      images.push_back(m);
    }
    const cv::Mat expected = NthElementMedian(images);
    const cv::Mat got = MedianImage(images);
    EXPECT_EQ(cv::norm(got, expected, cv::NORM_INF), 0.0) << n << " images";
  }
}

TEST(MedianImageTest, AFullSizeImageIsTheNthElementToo) {
  cv::RNG rng(5);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 5; ++i) {
    cv::Mat m(720, 1280, CV_8UC3);  // 2.7 MB: the median's own buffer is mapped
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
    images.push_back(m);
  }
  cv::Mat got = MedianImage(images);
  EXPECT_EQ(cv::norm(got, NthElementMedian(images), cv::NORM_INF), 0.0);
  got.release();  // unmapped; a second one is mapped afresh
  EXPECT_EQ(cv::norm(MedianImage(images), NthElementMedian(images), cv::NORM_INF), 0.0);
}

// The noise estimate as it was computed into a std::vector.
double VectorNoiseSigma(const cv::Mat& frame, const cv::Mat& background) {
  std::vector<float> diffs;
  for (int y = 1; y < frame.rows; y += 3) {
    for (int x = 1; x < frame.cols; x += 3) {
      for (int c = 0; c < 3; ++c) {
        diffs.push_back(std::abs(static_cast<float>(frame.at<cv::Vec3b>(y, x)[c]) -
                                 background.at<cv::Vec3b>(y, x)[c]));
      }
    }
  }
  if (diffs.empty()) return -1.0;
  std::nth_element(diffs.begin(), diffs.begin() + diffs.size() / 2, diffs.end());
  return 1.4826 * std::max(0.5f, diffs[diffs.size() / 2]);
}

TEST(BackgroundModelTest, ImagesAndNoiseAreThoseOfPlainBuffers) {
  cv::RNG rng(11);
  // Full size at every detection scale (mapped buffers), and sizes whose
  // rows and columns leave 0, 1 or 2 beyond the noise grid's last line.
  for (const cv::Size size :
       {cv::Size(1280, 720), cv::Size(1, 1), cv::Size(2, 5), cv::Size(4, 7), cv::Size(33, 20)}) {
    for (int scale : {1, 2, 3}) {
      if (size.width < scale || size.height < scale) continue;
      cv::Mat initial(size, CV_8UC3), frame(size, CV_8UC3);
      rng.fill(initial, cv::RNG::UNIFORM, 0, 256);
      initial.copyTo(frame);
      cv::Mat noise(size, CV_8UC3);
      rng.fill(noise, cv::RNG::UNIFORM, 0, 6);
      frame += noise;
      cv::Mat small;
      Downsample(initial, scale, &small);
      const std::string what = std::to_string(size.width) + "x" + std::to_string(size.height) +
                               " at scale " + std::to_string(scale);
      std::optional<BackgroundModel> model;
      model.emplace(initial, scale);
      const BackgroundModel copy = *model;  // shares the images
      model.reset();
      EXPECT_EQ(cv::norm(copy.full(), initial, cv::NORM_INF), 0.0) << what;
      EXPECT_EQ(cv::norm(copy.small(), small, cv::NORM_INF), 0.0) << what;
      BackgroundModel estimated(initial, scale);
      const double before = estimated.noise_sigma();
      estimated.EstimateNoise(frame);
      const double expected = VectorNoiseSigma(frame, initial);
      EXPECT_EQ(estimated.noise_sigma(), expected < 0 ? before : expected) << what;
      // Differences over the whole range 0..255.
      cv::Mat unrelated(size, CV_8UC3);
      rng.fill(unrelated, cv::RNG::UNIFORM, 0, 256);
      estimated.EstimateNoise(unrelated);
      const double spread = VectorNoiseSigma(unrelated, initial);
      EXPECT_EQ(estimated.noise_sigma(), spread < 0 ? before : spread) << what;
    }
  }
}

}  // namespace
}  // namespace aerofit
