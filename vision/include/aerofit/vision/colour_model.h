// The object's colour, when the user knows it (`--colour`): candidates that
// match it score higher.
//
//   "hsv:H1-H2,S1-S2,V1-V2"  OpenCV HSV ranges (H 0-179, S and V 0-255); a hue
//                            range with H1 > H2 wraps around red
//   "rgb:R,G,B[,TOL]"        a colour and its tolerance (Euclidean, default 60)
//   "#RRGGBB[,TOL]"          the same in hex
#ifndef AEROFIT_VISION_COLOUR_MODEL_H_
#define AEROFIT_VISION_COLOUR_MODEL_H_

#include <opencv2/core.hpp>
#include <string>

namespace aerofit {

class ColourModel {
 public:
  // Throws InputError naming the option for a malformed spec.
  static ColourModel Parse(const std::string& spec);

  // The fraction in [0, 1] of "matching" for one BGR colour: 1 inside an HSV
  // range (falling off as exp(-units outside / 5)), or exp(-d^2 / 2 tol^2) for an
  // RGB target.
  double Score(const cv::Vec3f& bgr) const;
  const std::string& spec() const { return spec_; }

 private:
  enum class Kind { kHsv, kRgb };
  Kind kind_ = Kind::kRgb;
  std::string spec_;
  int h_lo_ = 0, h_hi_ = 179, s_lo_ = 0, s_hi_ = 255, v_lo_ = 0, v_hi_ = 255;
  cv::Vec3f bgr_ = cv::Vec3f(0, 0, 0);
  double tolerance_ = 60.0;
};

}  // namespace aerofit

#endif  // AEROFIT_VISION_COLOUR_MODEL_H_
