#include "aerofit/fit/design_sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "aerofit/camera/camera_parameters.h"
#include "aerofit/core/error.h"

namespace aerofit {
namespace {

constexpr int kDefaultPoints = 10;

const std::vector<std::string>& SweepQuantities() {
  static const std::vector<std::string> q = {"fps",   "distance",  "exposure", "cameras",
                                             "speed", "pitch_deg", "throws"};
  return q;
}

double ParseNumber(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) {
    throw InputError("--sweep " + what + ": '" + text + "' is not a number");
  }
  return v;
}

}  // namespace

DesignSweep ParseDesignSweep(const std::string& text) {
  const std::size_t eq = text.find('=');
  DesignSweep s;
  s.quantity = text.substr(0, eq);
  const auto& known = SweepQuantities();
  if (std::find(known.begin(), known.end(), s.quantity) == known.end()) {
    throw InputError("--sweep " + text +
                     ": expected QUANTITY=LOW:HIGH[:N] or QUANTITY=A,B,...; QUANTITY one of fps, "
                     "distance, exposure, cameras, speed, pitch_deg, throws");
  }
  const std::string values = eq == std::string::npos ? "" : text.substr(eq + 1);
  if (values.empty()) throw InputError("--sweep " + text + ": a sweep with no points");
  if (values.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream in(values);
    for (std::string p; std::getline(in, p, ':');) parts.push_back(p);
    if (parts.size() < 2 || parts.size() > 3) {
      throw InputError("--sweep " + text + ": expected LOW:HIGH or LOW:HIGH:N");
    }
    const double lo = ParseNumber(parts[0], text), hi = ParseNumber(parts[1], text);
    const double n = parts.size() == 3 ? ParseNumber(parts[2], text) : kDefaultPoints;
    if (n < 1 || n != std::floor(n) || n > 10000) {
      throw InputError("--sweep " + text + ": a sweep with no points (N must be 1 to 10000)");
    }
    if (hi < lo) throw InputError("--sweep " + text + ": a sweep with no points (HIGH < LOW)");
    const int count = lo == hi ? 1 : static_cast<int>(n);
    for (int k = 0; k < count; ++k) {
      s.values.push_back(count == 1 ? lo : lo + (hi - lo) * k / (count - 1));
    }
  } else {
    std::stringstream in(values);
    for (std::string p; std::getline(in, p, ',');) {
      if (!p.empty()) s.values.push_back(ParseNumber(p, text));
    }
  }
  if (s.values.empty()) throw InputError("--sweep " + text + ": a sweep with no points");
  return s;
}

Design SweptDesign(const Design& design, const std::string& quantity, double value) {
  if (design.observations) {
    throw InputError("--sweep " + quantity + ": " + design.file +
                     " is an observations file; sweeps need an aerofit.design/1 file");
  }
  Design d = design;
  char text[64];
  std::snprintf(text, sizeof text, "--sweep %s=%g", quantity.c_str(), value);
  const std::string what = text;
  auto need = [&](bool ok, const std::string& expectation) {
    if (!ok) throw InputError(what + ": expected " + expectation);
  };
  if (quantity == "fps") {
    need(value > 0 && value <= 10000, "a frame rate > 0, up to 10000 fps");
    for (DesignCamera& c : d.cameras) {
      c.fps = value;
      c.exposure = std::min(c.exposure, 1.0 / value);
    }
  } else if (quantity == "exposure") {
    need(value >= 0, "an exposure >= 0 s");
    for (DesignCamera& c : d.cameras) c.exposure = std::min(value, 1.0 / c.fps);
  } else if (quantity == "distance") {
    need(value > 0, "a distance > 0 m");
    for (DesignCamera& c : d.cameras) {
      auto block = CameraBlockOf(c.camera);
      block[kDistance] = std::copysign(value, block[kDistance]);
      const std::string name = c.camera.name;
      c.camera = CameraWithBlock(c.camera, block.data());
      c.camera.name = name;
    }
  } else if (quantity == "cameras") {
    need(value >= 1 && value == std::floor(value) && value <= d.cameras.size(),
         "a number of cameras from 1 to " + std::to_string(d.cameras.size()));
    d.cameras.resize(static_cast<std::size_t>(value));
    for (auto it = d.camera_priors.begin(); it != d.camera_priors.end();) {
      const bool kept = std::any_of(d.cameras.begin(), d.cameras.end(), [&](const DesignCamera& c) {
        return c.camera.name == it->first;
      });
      it = kept ? std::next(it) : d.camera_priors.erase(it);
    }
  } else if (quantity == "speed") {
    need(value > 0, "a launch speed > 0 m/s");
    for (auto& l : d.launches) l.speed = value;
  } else if (quantity == "pitch_deg") {
    for (auto& l : d.launches) l.pitch = value * std::numbers::pi / 180.0;
  } else if (quantity == "throws") {
    need(value >= 1 && value == std::floor(value) && value * d.launches.size() <= 2000,
         "throws from 1 to 2000 flights in all");
    d.throws = static_cast<int>(value);
  } else {
    throw InputError("--sweep " + quantity + ": unknown quantity");
  }
  return d;
}

}  // namespace aerofit
