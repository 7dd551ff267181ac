#include "aerofit/vision/ground_truth.h"

#include "aerofit/core/error.h"
#include "aerofit/core/json_input.h"

namespace aerofit {
namespace {

constexpr char kTruthFormat[] = "aerofit.truth/1";

Eigen::Vector2d ReadUv(JsonReader& r, const std::string& key) {
  const std::vector<double> uv = r.NumberArray(key);
  if (uv.size() != 2) r.FailValue(key, "[u, v] in pixels");
  return Eigen::Vector2d(uv[0], uv[1]);
}

}  // namespace

nlohmann::json GroundTruthJson(const GroundTruth& truth) {
  nlohmann::json j;
  j["format"] = kTruthFormat;
  j["video"] = truth.video;
  j["fps"] = truth.fps;
  j["image_size"] = {truth.width, truth.height};
  j["exposure"] = truth.exposure;
  j["noise_sigma"] = truth.noise_sigma;
  nlohmann::json frames = nlohmann::json::array();
  for (const TruthFrame& f : truth.frames) {
    frames.push_back({{"frame", f.frame},
                      {"t", f.t},
                      {"uv", {f.uv[0], f.uv[1]}},
                      {"uv_mid", {f.uv_mid[0], f.uv_mid[1]}},
                      {"visible", f.visible},
                      {"radius_px", f.radius_px},
                      {"position", {f.p_W[0], f.p_W[1], f.p_W[2]}}});
  }
  j["frames"] = std::move(frames);
  return j;
}

GroundTruth ParseGroundTruth(const nlohmann::json& json, const std::string& file) {
  JsonReader r(json, file, "");
  if (r.String("format") != kTruthFormat) {
    r.FailValue("format", std::string("\"") + kTruthFormat + "\"");
  }
  GroundTruth truth;
  truth.video = r.String("video");
  truth.fps = r.PositiveNumber("fps");
  const std::vector<double> size = r.NumberArray("image_size");
  if (size.size() != 2 || size[0] < 1 || size[1] < 1) {
    r.FailValue("image_size", "[width, height]");
  }
  truth.width = static_cast<int>(size[0]);
  truth.height = static_cast<int>(size[1]);
  truth.exposure = r.NonNegativeNumber("exposure");
  truth.noise_sigma = r.NonNegativeNumber("noise_sigma");
  const nlohmann::json& frames = r.Value("frames");
  if (!frames.is_array()) r.FailValue("frames", "an array");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    JsonReader fr(frames[i], file, "frames[" + std::to_string(i) + "]");
    TruthFrame f;
    f.frame = fr.Integer("frame", 0, 1 << 30);
    f.t = fr.Number("t");
    f.uv = ReadUv(fr, "uv");
    f.uv_mid = ReadUv(fr, "uv_mid");
    f.visible = fr.Boolean("visible");
    f.radius_px = fr.NonNegativeNumber("radius_px");
    f.p_W = fr.Vector3("position");
    fr.Finish();
    truth.frames.push_back(f);
  }
  r.Finish();
  return truth;
}

GroundTruth LoadGroundTruth(const std::string& file) {
  return ParseGroundTruth(LoadJsonFile(file), file);
}

}  // namespace aerofit
