// The true image position of a rendered object in every frame
// (`aerofit.truth/1`), written by `aerofit render --truth`.
//
//   {"format": "aerofit.truth/1", "video": "clip.avi", "fps": 27,
//    "image_size": [1280, 720], "exposure": 0.0185, "noise_sigma": 2,
//    "frames": [{"frame": 0, "t": 0.0, "uv": [u, v], "uv_mid": [u, v],
//                "visible": true, "radius_px": 11.6, "position": [x, y, z]}]}
//
// `uv` is the projected centre of the object averaged over the exposure (the
// centroid of its motion-blurred image, the tracker's target); `uv_mid` the
// projection at the frame time t (mid-exposure); `position` the centre in
// the world at t. `visible`: the whole object is in front of the camera and
// inside the image.
#ifndef AEROFIT_VISION_GROUND_TRUTH_H_
#define AEROFIT_VISION_GROUND_TRUTH_H_

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace aerofit {

struct TruthFrame {
  int frame = 0;
  double t = 0.0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  Eigen::Vector2d uv_mid = Eigen::Vector2d::Zero();
  bool visible = false;
  double radius_px = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

struct GroundTruth {
  std::string video;
  double fps = 0.0;
  int width = 0, height = 0;
  double exposure = 0.0;     // s
  double noise_sigma = 0.0;  // grey levels
  std::vector<TruthFrame> frames;
};

nlohmann::json GroundTruthJson(const GroundTruth& truth);
// Strict reading; throws InputError.
GroundTruth ParseGroundTruth(const nlohmann::json& json, const std::string& file);
GroundTruth LoadGroundTruth(const std::string& file);

}  // namespace aerofit

#endif  // AEROFIT_VISION_GROUND_TRUTH_H_
