#include "aerofit/fit/design.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "aerofit/camera/camera_parameters.h"
#include "aerofit/core/error.h"
#include "aerofit/core/json_input.h"
#include "aerofit/fit/launch_parameters.h"

namespace aerofit {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;
// Limits that keep a plan to seconds (use --target for many throws).
constexpr double kMaxFps = 10000.0;
constexpr int kMaxFlights = 2000;
constexpr double kMinRadiusPx = 1.0;

std::string Resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute() || base_dir.empty()) return p;
  return (fs::path(base_dir) / p).string();
}

std::string Index(const std::string& key, std::size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

// The launch quantities a design may set, in report units (degrees), with
// their place in LaunchConditions.
const std::vector<std::string>& LaunchKeys() {
  static const std::vector<std::string> keys = {"speed",  "pitch_deg", "heading_deg", "aoa_deg",
                                                "height", "x0",        "y0",          "spin"};
  return keys;
}

void SetLaunchQuantity(const std::string& key, double value, LaunchConditions<double>* l) {
  if (key == "speed") l->speed = value;
  if (key == "pitch_deg") l->pitch = value * kDeg;
  if (key == "heading_deg") l->heading = value * kDeg;
  if (key == "aoa_deg") l->aoa = value * kDeg;
  if (key == "height") l->height = value;
  if (key == "x0") l->x0 = value;
  if (key == "y0") l->y0 = value;
}

LaunchConditions<double> ReadLaunch(JsonReader& r, const LaunchConditions<double>& nominal) {
  LaunchConditions<double> l = nominal;
  for (const std::string& key : LaunchKeys()) {
    if (!r.Has(key)) continue;
    if (key == "spin") {
      l.spin = r.Vector3("spin");
    } else {
      SetLaunchQuantity(key, r.Number(key), &l);
    }
  }
  if (!(l.speed > 0)) r.FailValue("speed", "a launch speed > 0");
  r.Finish();
  return l;
}

// The radical inverse of k in `base` (Halton's sequence): a spread of
// points in [0, 1) that fills the range evenly for any count.
double Halton(int k, int base) {
  double f = 1.0, x = 0.0;
  for (int i = k; i > 0; i /= base) {
    f /= base;
    x += f * (i % base);
  }
  return x;
}

// {"speed": [18, 22], "pitch_deg": [8, 16], "count": 5}: `count` launches,
// the first ranged quantity evenly spaced from low to high, the others
// spread over their ranges by Halton sequences (bases 2, 3, 5, ...).
std::vector<LaunchConditions<double>> ReadLaunchRange(JsonReader& r,
                                                      const LaunchConditions<double>& nominal) {
  const int count = r.Integer("count", 1, 10000);
  std::vector<LaunchConditions<double>> out(count, nominal);
  static const int kBases[] = {2, 3, 5, 7, 11, 13, 17, 19};
  int ranged = 0;
  for (const std::string& key : LaunchKeys()) {
    if (!r.Has(key)) continue;
    if (key == "spin") {
      const Eigen::Vector3d spin = r.Vector3("spin");
      for (auto& l : out) l.spin = spin;
      continue;
    }
    const nlohmann::json& v = r.Value(key);
    double low = 0, high = 0;
    if (v.is_number()) {
      low = high = r.Number(key);
    } else {
      const std::vector<double> range = r.NumberArray(key);
      if (range.size() != 2 || range[1] < range[0]) {
        r.FailValue(key, "a number or a range [low, high] with low <= high");
      }
      low = range[0];
      high = range[1];
    }
    const bool is_range = high > low;
    for (int k = 0; k < count; ++k) {
      double f = 0.5;
      if (is_range && count > 1) {
        f = ranged == 0 ? static_cast<double>(k) / (count - 1) : Halton(k + 1, kBases[ranged - 1]);
      }
      SetLaunchQuantity(key, low + f * (high - low), &out[k]);
    }
    ranged += is_range;
  }
  for (const auto& l : out) {
    if (!(l.speed > 0)) r.FailValue("speed", "launch speeds > 0");
  }
  r.Finish();
  return out;
}

// Where the first launch's flight is: the middle of its downrange extent,
// for a camera that does not say its x.
double FlightMiddleX(const Scenario& s) {
  FlightOptions o = s.options;
  const FlightResult<double> r = SimulateFlight(s.Model(), s.launch, o);
  return 0.5 * (s.launch.x0 + r.end.state.p_W[0]);
}

DesignCamera ReadCamera(JsonReader& r, const std::string& name, const std::string& base_dir,
                        const Scenario& first_flight) {
  DesignCamera dc;
  CameraModel base;
  std::array<double, kCameraBlockSize> block{};
  bool from_file = false;
  if (r.Has("file")) {
    const std::string path = Resolve(base_dir, r.String("file"));
    if (!fs::exists(path)) r.Fail("file", "camera file '" + path + "' does not exist");
    base = LoadCameraJson(path);
    block = CameraBlockOf(base);
    from_file = true;
  }
  if (r.Has("resolution")) {
    const std::vector<double> res = r.NumberArray("resolution");
    if (res.size() != 2 || !(res[0] >= 1 && res[1] >= 1) || res[0] != std::floor(res[0]) ||
        res[1] != std::floor(res[1])) {
      r.FailValue("resolution", "[width, height] in pixels");
    }
    base.width = static_cast<int>(res[0]);
    base.height = static_cast<int>(res[1]);
  } else if (!from_file) {
    base.width = 1920;
    base.height = 1080;
  }
  if (base.width <= 0 || base.height <= 0) {
    r.Fail("resolution", "the image size (the camera file does not give one)");
  }
  if (!from_file) {
    // A pinhole without distortion, square pixels, the principal point at
    // the image centre, at the first flight's height and middle.
    block[kPrincipalU] = 0.5 * base.width;
    block[kPrincipalV] = 0.5 * base.height;
    block[kCameraX] = FlightMiddleX(first_flight);
    block[kCameraHeight] = first_flight.launch.height;
    if (!r.Has("focal")) r.Fail("focal", "the focal length [px] (or a camera file)");
    if (!r.Has("distance")) r.Fail("distance", "the distance from the flight plane [m]");
  }
  for (int i = 0; i < kCameraBlockSize; ++i) {
    const std::string key = CameraIndexName(i);
    if (r.Has(key)) block[i] = r.Number(key) / CameraReportScale(i);
  }
  if (!(block[kFocal] > 0)) r.FailValue("focal", "a focal length > 0 px");
  if (!from_file)
    base.K << block[kFocal], 0, block[kPrincipalU], 0, block[kFocal], block[kPrincipalV], 0, 0, 1;
  dc.camera = CameraWithBlock(base, block.data());
  dc.camera.name = name;
  dc.fps = r.PositiveNumber("fps");
  if (dc.fps > kMaxFps) r.FailValue("fps", "a frame rate up to 10000 fps");
  if (r.Has("exposure")) dc.exposure = r.NonNegativeNumber("exposure");
  if (dc.exposure * dc.fps > 1.0) r.FailValue("exposure", "an exposure no longer than 1 / fps");
  if (r.Has("t_first")) dc.t_first = r.NonNegativeNumber("t_first");
  r.Finish();
  return dc;
}

TrackerModel ReadTracker(JsonReader& r) {
  TrackerModel m;
  if (r.Has("model")) {
    if (r.String("model") != "blob") r.FailValue("model", "\"blob\" (or give sigma_px)");
    m.blob_model = true;
    if (r.Has("noise")) m.noise = r.NonNegativeNumber("noise");
    if (r.Has("contrast")) m.contrast = r.PositiveNumber("contrast");
    if (r.Has("extra_px")) m.extra_px = r.NonNegativeNumber("extra_px");
    if (r.Has("aspect")) m.aspect = r.PositiveNumber("aspect");
    if (r.Has("floor_px")) m.floor_px = r.NonNegativeNumber("floor_px");
    if (m.aspect > 1.0) r.FailValue("aspect", "minor / major, in (0, 1]");
  } else {
    m.sigma_px = r.PositiveNumber("sigma_px");
  }
  if (r.Has("sigma_radius_px")) m.sigma_radius_px = r.PositiveNumber("sigma_radius_px");
  r.Finish();
  return m;
}

GaussianPrior ReadPriorSigma(JsonReader& r, const std::string& key, double scale) {
  JsonReader p = r.Object(key);
  GaussianPrior g;
  g.sigma = p.PositiveNumber("sigma") / scale;
  p.Finish();
  return g;
}

}  // namespace

Design ParseDesign(const nlohmann::json& json, const std::string& file,
                   const std::string& base_dir) {
  JsonReader root(json, file, "");
  Design d;
  d.file = file;
  if (root.String("format") != "aerofit.design/1") {
    root.FailValue("format", "\"aerofit.design/1\" (or an aerofit.observations/1 file)");
  }
  const nlohmann::json& sj = root.Value("scenario");
  if (sj.is_string()) {
    const std::string sp = Resolve(base_dir, sj.get<std::string>());
    if (!fs::exists(sp)) root.Fail("scenario", "scenario file '" + sp + "' does not exist");
    d.scenario = LoadScenario(sp);
  } else if (sj.is_object()) {
    d.scenario = ParseScenario(sj, file, "scenario", base_dir);
  } else {
    root.FailValue("scenario", "a scenario file name or an inline scenario object");
  }
  if (root.Has("launches")) {
    const nlohmann::json& lj = root.Value("launches");
    if (lj.is_array()) {
      if (lj.empty()) root.FailValue("launches", "at least one launch");
      for (std::size_t i = 0; i < lj.size(); ++i) {
        JsonReader lr(lj[i], file, Index("launches", i));
        d.launches.push_back(ReadLaunch(lr, d.scenario.launch));
      }
    } else if (lj.is_object()) {
      JsonReader lr = root.Object("launches");
      d.launches = ReadLaunchRange(lr, d.scenario.launch);
    } else {
      root.FailValue("launches", "an array of launches or a range {..., \"count\": N}");
    }
  } else {
    d.launches = {d.scenario.launch};
  }
  if (root.Has("throws")) d.throws = root.Integer("throws", 1, kMaxFlights);
  if (d.launches.size() * d.throws > kMaxFlights) {
    root.FailValue(root.Has("throws") ? "throws" : "launches",
                   "at most " + std::to_string(kMaxFlights) +
                       " flights (launches x throws); --target says how many throws a sigma needs");
  }
  if (root.Has("duration")) d.duration = root.PositiveNumber("duration");
  const nlohmann::json& cj = root.Value("cameras");
  if (!cj.is_object() || cj.empty()) root.FailValue("cameras", "an object of named cameras");
  Scenario first = d.scenario;
  first.launch = d.launches.front();
  JsonReader cameras = root.Object("cameras");
  for (auto it = cj.begin(); it != cj.end(); ++it) {
    if (!it.key().empty() && it.key()[0] == '_') continue;
    if (it.key().find('.') != std::string::npos || it.key().find('@') != std::string::npos) {
      cameras.Fail(it.key(), "camera names without '.' or '@' (they separate names in --free)");
    }
    JsonReader cr = cameras.Object(it.key());
    d.cameras.push_back(ReadCamera(cr, it.key(), base_dir, first));
  }
  cameras.Finish();
  if (d.cameras.empty()) root.FailValue("cameras", "at least one camera");
  if (root.Has("tracker")) {
    JsonReader tr = root.Object("tracker");
    d.tracker = ReadTracker(tr);
  }
  if (root.Has("free")) {
    const nlohmann::json& fj = root.Value("free");
    if (!fj.is_array()) root.FailValue("free", "an array of names, as `aerofit fit --free`");
    for (const auto& v : fj) {
      if (!v.is_string()) root.FailValue("free", "an array of names, as `aerofit fit --free`");
      d.free.push_back(v.get<std::string>());
    }
  }
  if (root.Has("priors")) {
    JsonReader pr = root.Object("priors");
    for (auto it = root.Value("priors").begin(); it != root.Value("priors").end(); ++it) {
      if (!it.key().empty() && it.key()[0] == '_') continue;
      const std::vector<int> idx = LaunchIndicesOf(it.key());
      if (idx.size() != 1) {
        pr.Fail(it.key(),
                "a launch quantity (speed, pitch_deg, heading_deg, aoa_deg, height, "
                "x0, y0, spin_x, spin_y, spin_z, t0, g, rho)");
      }
      d.priors[it.key()] = ReadPriorSigma(pr, it.key(), LaunchReportScale(idx[0]));
    }
    pr.Finish();
  }
  if (root.Has("camera_priors")) {
    JsonReader cp = root.Object("camera_priors");
    for (auto it = root.Value("camera_priors").begin(); it != root.Value("camera_priors").end();
         ++it) {
      if (!it.key().empty() && it.key()[0] == '_') continue;
      const bool known =
          std::any_of(d.cameras.begin(), d.cameras.end(),
                      [&](const DesignCamera& c) { return c.camera.name == it.key(); });
      if (!known) cp.Fail(it.key(), "the name of a camera in `cameras`");
      JsonReader one = cp.Object(it.key());
      for (auto e = it.value().begin(); e != it.value().end(); ++e) {
        if (!e.key().empty() && e.key()[0] == '_') continue;
        const int index = CameraIndexOf(e.key());
        if (index < 0) {
          one.Fail(e.key(), "focal, cx, cy, distance, yaw_deg, pitch_deg, roll_deg, x or height");
        }
        d.camera_priors[it.key()][index] = ReadPriorSigma(one, e.key(), CameraReportScale(index));
      }
      one.Finish();
    }
    cp.Finish();
  }
  root.Finish();
  return d;
}

Design LoadDesign(const std::string& path, const OpenCvCameraReader& read_opencv_camera) {
  const nlohmann::json j = LoadJsonFile(path);
  const std::string base_dir = fs::path(path).parent_path().string();
  if (j.is_object() && j.contains("format") && j["format"] == "aerofit.observations/1") {
    Design d;
    d.file = path;
    d.observations = ParseObservations(j, path, base_dir, read_opencv_camera);
    return d;
  }
  return ParseDesign(j, path, base_dir);
}

Observations DesignObservations(const Design& d) {
  if (d.observations) return *d.observations;
  Observations obs;
  obs.file = d.file;
  for (std::size_t c = 0; c < d.cameras.size(); ++c) {
    obs.cameras.push_back(d.cameras[c].camera);
    obs.camera_index[d.cameras[c].camera.name] = static_cast<int>(c);
    const auto priors = d.camera_priors.find(d.cameras[c].camera.name);
    if (priors == d.camera_priors.end()) continue;
    const auto block = CameraBlockOf(d.cameras[c].camera);
    for (const auto& [index, prior] : priors->second) {
      obs.camera_priors[static_cast<int>(c)][index] = {block[index], prior.sigma};
    }
  }
  std::string object = d.scenario.name;
  if (object.empty() || object.find('.') != std::string::npos) object = "object";
  const bool sphere = d.scenario.body.kind == BodyKind::kSphere;
  std::vector<int> seen_by_camera(d.cameras.size(), 0);
  int flight_number = 0;
  for (std::size_t li = 0; li < d.launches.size(); ++li) {
    Scenario s = d.scenario;
    s.launch = d.launches[li];
    // The flight's end (its event), or the filmed duration.
    const FlightResult<double> whole = SimulateFlight(s.Model(), s.launch, s.options);
    double t_end = whole.end.state.t;
    if (d.duration) t_end = std::min(t_end, *d.duration);
    std::vector<double> times;
    std::vector<int> camera_of;
    for (std::size_t c = 0; c < d.cameras.size(); ++c) {
      const DesignCamera& dc = d.cameras[c];
      for (int k = 0;; ++k) {
        const double t = dc.t_first + k / dc.fps;
        if (t > t_end) break;
        times.push_back(t);
        camera_of.push_back(static_cast<int>(c));
      }
    }
    FlightOptions o = s.options;
    const FlightResult<double> r = SimulateFlight(s.Model(), s.launch, o, times);
    std::vector<PixelObservation> pixels;
    for (std::size_t k = 0; k < times.size(); ++k) {
      if (!r.samples[k].valid) continue;
      const DesignCamera& dc = d.cameras[camera_of[k]];
      const CameraModel& cam = dc.camera;
      const Eigen::Vector3d p = r.samples[k].p_W, v = r.samples[k].v_W;
      Eigen::Vector2d uv, a, b;
      if (!ProjectPoint<double>(cam, p, &uv)) continue;
      const double depth = (cam.R * p + cam.t)[2];
      const double r_px = cam.K(0, 0) * s.body.size / depth;
      // Inside the image, the whole object, and large enough for the
      // tracker to find (its blobs are at least 1.5 px in radius, a blur
      // streak's larger than the object).
      if (r_px < kMinRadiusPx || uv[0] < r_px || uv[1] < r_px || uv[0] > cam.width - 1 - r_px ||
          uv[1] > cam.height - 1 - r_px) {
        continue;
      }
      Eigen::Vector2d blur = Eigen::Vector2d::Zero();
      if (dc.exposure > 0 &&
          ProjectPoint<double>(cam, Eigen::Vector3d(p - 0.5 * dc.exposure * v), &a) &&
          ProjectPoint<double>(cam, Eigen::Vector3d(p + 0.5 * dc.exposure * v), &b)) {
        blur = b - a;
      }
      PixelObservation px;
      px.t = times[k];
      px.uv = uv;
      px.camera = camera_of[k];
      px.sigma_px = BlobCentroidSigma(d.tracker, r_px, r_px * d.tracker.aspect, blur,
                                      DetectionScale(cam.width));
      if (sphere && d.tracker.sigma_radius_px > 0) {
        px.radius_px = r_px;
        px.sigma_radius_px = d.tracker.sigma_radius_px;
        // Across the motion, as the tracker measures it.
        if (blur.norm() > 1e-9) px.radius_axis = Eigen::Vector2d(-blur[1], blur[0]).normalized();
      }
      pixels.push_back(px);
      ++seen_by_camera[camera_of[k]];
    }
    if (pixels.empty()) {
      const std::string key = d.launches.size() > 1 ? Index("launches", li) : "cameras";
      throw InputError(
          d.file + ": key '" + key + "': no camera sees the flight (no frame " +
          "has the object in front of a camera, inside its image and at least 1 px in " +
          "radius; check " + "the cameras' distance, yaw_deg, x, height and focal)");
    }
    for (int t = 0; t < d.throws; ++t) {
      FlightObservations f;
      f.name = "throw" + std::to_string(++flight_number);
      f.object = object;
      f.scenario = s;
      f.scenario.name = f.name;
      f.pixels = pixels;
      f.source = d.file + ": " + (d.launches.size() > 1 ? Index("launches", li) : "scenario");
      const auto block = LaunchBlockOf(s);
      for (const auto& [name, prior] : d.priors) {
        f.priors[name] = {block[LaunchIndicesOf(name)[0]], prior.sigma};
      }
      obs.flights.push_back(std::move(f));
    }
  }
  for (std::size_t c = 0; c < d.cameras.size(); ++c) {
    if (seen_by_camera[c] == 0) {
      obs.notes.push_back("camera " + d.cameras[c].camera.name + " never sees the flight");
    }
  }
  return obs;
}

}  // namespace aerofit
