// The plan's model of the tracker's sigma (fit/include/aerofit/fit/
// tracker_sigma.h, which repeats the detector's constants: fit/ links no
// OpenCV) against the blob detector itself, on composited frames of a disc
// of known colour over a uniform background with sensor noise: sharp and
// blurred, small and large. The model predicts the sigma the detector
// quotes (before the tracker's own additions) to 5% for a sharp disc; for a
// blur streak it errs high, by up to 50% (measured: 18-40%), never low.
#include "aerofit/fit/tracker_sigma.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "aerofit/vision/blob_detector.h"

namespace aerofit {
namespace {

// A disc of radius r swept by `blur` during the exposure: each pixel's
// exact coverage on 8 x 8 points per pixel and 32 sub-positions.
cv::Mat Streak(const cv::Mat& background, const cv::Vec3d& object, const Eigen::Vector2d& c,
               double r, const Eigen::Vector2d& blur, double noise, unsigned seed) {
  cv::Mat f;
  background.convertTo(f, CV_64FC3);
  constexpr int S = 8, T = 32;
  const int x0 = static_cast<int>(c.x() - r - std::abs(blur.x()) / 2 - 2);
  const int x1 = static_cast<int>(c.x() + r + std::abs(blur.x()) / 2 + 2);
  const int y0 = static_cast<int>(c.y() - r - std::abs(blur.y()) / 2 - 2);
  const int y1 = static_cast<int>(c.y() + r + std::abs(blur.y()) / 2 + 2);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      int hits = 0;
      for (int t = 0; t < T; ++t) {
        const Eigen::Vector2d p = c + blur * ((t + 0.5) / T - 0.5);
        for (int a = 0; a < S; ++a) {
          for (int b = 0; b < S; ++b) {
            const double px = x - 0.5 + (b + 0.5) / S, py = y - 0.5 + (a + 0.5) / S;
            hits += std::hypot(px - p.x(), py - p.y()) <= r;
          }
        }
      }
      const double alpha = static_cast<double>(hits) / (S * S * T);
      cv::Vec3d& q = f.at<cv::Vec3d>(y, x);
      q = q * (1 - alpha) + object * alpha;
    }
  }
  cv::Mat n(f.size(), CV_64FC3);
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::NORMAL, 0, noise);
  f += n;
  cv::Mat out;
  f.convertTo(out, CV_8UC3);
  return out;
}

TEST(TrackerSigmaModel, PredictsTheDetectorsSigma) {
  const cv::Vec3d B(120, 140, 100), O(30, 200, 250);  // BGR: grey-green, orange
  const cv::Mat background(360, 640, CV_8UC3, cv::Scalar(B[0], B[1], B[2]));
  // The contrast of the colour-line model: the background across the
  // object's colour direction.
  const cv::Vec3d c = O / cv::norm(O);
  const double contrast = cv::norm(B - c * c.dot(B));
  TrackerModel model;
  model.blob_model = true;
  model.noise = 2.0;
  model.contrast = contrast;
  struct Case {
    double r;
    Eigen::Vector2d blur;
  };
  const Case cases[] = {{4, {0, 0}},  {8, {0, 0}},   {12, {0, 0}},
                        {4, {16, 6}}, {8, {24, -8}}, {6, {40, 0}}};
  int k = 0;
  for (const Case& cs : cases) {
    // The detector's sigma varies with the noise drawn: its median over a
    // few frames.
    std::vector<double> sigmas;
    for (int trial = 0; trial < 7; ++trial) {
      const Eigen::Vector2d centre(300.3 + 3 * trial, 170.6);
      const cv::Mat frame = Streak(background, O, centre, cs.r, cs.blur, 2.0, 100 * k + trial);
      BlobDetector detector(BlobDetectorOptions{}, background);
      const std::vector<BlobCandidate> found = detector.Detect(frame);
      ASSERT_FALSE(found.empty()) << "r " << cs.r;
      const BlobCandidate* best = &found[0];
      for (const BlobCandidate& b : found) {
        if ((b.uv - centre).norm() < (best->uv - centre).norm()) best = &b;
      }
      sigmas.push_back(best->sigma_px);
    }
    std::sort(sigmas.begin(), sigmas.end());
    const double detector = sigmas[sigmas.size() / 2];
    const double predicted = BlobCentroidSigma(model, cs.r, cs.r, cs.blur, 1);
    std::printf(
        "[ tracker sigma ] r %4.1f px, blur (%5.1f, %5.1f) px: detector %.4f px, model %.4f px "
        "(ratio %.3f)\n",
        cs.r, cs.blur.x(), cs.blur.y(), detector, predicted, predicted / detector);
    const bool sharp = cs.blur.norm() == 0.0;
    EXPECT_GT(predicted / detector, sharp ? 0.95 : 1.0) << "r " << cs.r;
    EXPECT_LT(predicted / detector, sharp ? 1.05 : 1.5) << "r " << cs.r;
    ++k;
  }
}

}  // namespace
}  // namespace aerofit
