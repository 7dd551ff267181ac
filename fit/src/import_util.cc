#include "import_util.h"

#include <Eigen/Dense>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "aerofit/core/error.h"

namespace aerofit::import {

int TextTable::Column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  throw InputError(file + ": the header has no column '" + name + "'");
}

namespace {

std::vector<std::string> SplitFields(const std::string& line, char delimiter) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (delimiter == ',' && c == '"') {
      if (quoted && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else {
        quoted = !quoted;
      }
    } else if (c == delimiter && !quoted) {
      out.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  out.push_back(field);
  return out;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

}  // namespace

TextTable ReadTable(const std::string& file, char delimiter, bool has_header) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot read the file");
  TextTable t;
  t.file = file;
  std::string line;
  int number = 0;
  bool header_done = !has_header;
  while (std::getline(in, line)) {
    ++number;
    if (line.find('\0') != std::string::npos) {
      throw InputError(file + ":" + std::to_string(number) + ": binary data in a text table");
    }
    if (Trim(line).empty()) continue;
    std::vector<std::string> fields = SplitFields(line, delimiter);
    for (std::string& f : fields) f = Trim(f);
    if (!header_done) {
      t.header = fields;
      header_done = true;
      continue;
    }
    t.rows.push_back(std::move(fields));
    t.lines.push_back(number);
  }
  if (t.rows.empty()) throw InputError(file + ": the table has no data rows");
  return t;
}

bool TryParseNumber(const std::string& field, double* value) {
  if (field.empty()) return false;
  const char* b = field.data();
  const char* e = b + field.size();
  if (*b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, *value);
  return ec == std::errc() && ptr == e && std::isfinite(*value);
}

double ParseNumber(const TextTable& table, std::size_t row, int column) {
  const std::vector<std::string>& r = table.rows[row];
  const std::string where =
      table.file + ":" + std::to_string(table.lines[row]) + ": column " +
      (column < static_cast<int>(table.header.size()) ? "'" + table.header[column] + "'"
                                                      : std::to_string(column + 1));
  if (column >= static_cast<int>(r.size())) {
    throw InputError(where + ": missing (the row has " + std::to_string(r.size()) + " fields)");
  }
  double v = 0.0;
  if (!TryParseNumber(r[column], &v)) {
    throw InputError(where + ": expected a finite number, got '" + r[column] + "'");
  }
  return v;
}

KinematicState QuadraticState(const std::vector<TimedPoint>& points, double t_ref, int n) {
  n = std::min<int>(n, static_cast<int>(points.size()));
  KinematicState s;
  if (n == 0) return s;
  if (n < 3) {
    s.p = points.front().p;
    if (n == 2 && points[1].t > points[0].t) {
      s.v = (points[1].p - points[0].p) / (points[1].t - points[0].t);
    }
    return s;
  }
  Eigen::MatrixXd A(n, 3);
  Eigen::MatrixXd b(n, 3);
  for (int i = 0; i < n; ++i) {
    const double dt = points[i].t - t_ref;
    A(i, 0) = 1.0;
    A(i, 1) = dt;
    A(i, 2) = 0.5 * dt * dt;
    b.row(i) = points[i].p.transpose();
  }
  const Eigen::MatrixXd x = A.colPivHouseholderQr().solve(b);
  s.p = x.row(0).transpose();
  s.v = x.row(1).transpose();
  return s;
}

double LocalNoise(const std::vector<std::vector<TimedPoint>>& segments, int window,
                  Eigen::Vector3d* per_axis) {
  Eigen::Vector3d ss = Eigen::Vector3d::Zero();
  double dof = 0.0;
  for (const std::vector<TimedPoint>& seg : segments) {
    // Non-overlapping windows, so that the residuals are independent.
    for (std::size_t s = 0; s + window <= seg.size(); s += window) {
      const double t_mid = seg[s + window / 2].t;
      Eigen::MatrixXd A(window, 3);
      Eigen::MatrixXd b(window, 3);
      for (int i = 0; i < window; ++i) {
        const double dt = seg[s + i].t - t_mid;
        A(i, 0) = 1.0;
        A(i, 1) = dt;
        A(i, 2) = dt * dt;
        b.row(i) = seg[s + i].p.transpose();
      }
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
      if (qr.rank() < 3) continue;
      const Eigen::MatrixXd r = b - A * qr.solve(b);
      ss += r.colwise().squaredNorm().transpose();
      dof += window - 3;
    }
  }
  if (dof <= 0) {
    if (per_axis) per_axis->setConstant(std::nan(""));
    return std::nan("");
  }
  const Eigen::Vector3d axis = (ss / dof).cwiseSqrt();
  if (per_axis) *per_axis = axis;
  return std::sqrt(ss.sum() / (3.0 * dof));
}

nlohmann::json SphereScenario(const std::string& name, double mass, double radius,
                              double inertia_factor, const BallImportOptions& ball, double cd,
                              double cm, const KinematicState& state, const Eigen::Vector3d& spin,
                              double t_end) {
  const double speed = state.v.norm();
  const double pitch = speed > 0 ? std::asin(std::clamp(state.v.z() / speed, -1.0, 1.0)) : 0.0;
  const double heading = std::atan2(state.v.y(), state.v.x());
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  const double inertia = inertia_factor * mass * radius * radius;
  return {
      {"format", "aerofit.scenario/1"},
      {"name", name},
      {"body",
       {{"kind", "sphere"},
        {"radius", radius},
        {"mass", mass},
        {"inertia", {inertia, inertia, inertia}},
        {"n_lat", ball.n_lat},
        {"n_lon", ball.n_lon}}},
      {"coefficients",
       {{"cd", cd}, {"cl", 0.0}, {"cm", cm}, {"magnus_law", MagnusLawName(ball.magnus_law)}}},
      {"launch",
       {{"speed", speed},
        {"pitch_deg", pitch * kDeg},
        {"heading_deg", heading * kDeg},
        {"aoa_deg", 0.0},
        {"height", state.p.z()},
        {"x0", state.p.x()},
        {"y0", state.p.y()},
        {"spin", {spin.x(), spin.y(), spin.z()}},
        {"spin_frame", "world"}}},
      {"air", {{"rho", ball.rho}}},
      {"event", {{"kind", "none"}, {"max_time", t_end + 0.05}}},
  };
}

nlohmann::json SpinPriorJson(const Eigen::Vector3d& w, const SpinError& e) {
  return {{"value", {w.x(), w.y(), w.z()}},
          {"relative_sigma", e.relative_sigma},
          {"angle_sigma_deg", e.angle_sigma_deg},
          {"gyro_sigma_deg", e.gyro_sigma_deg}};
}

std::string DescribeSpinError(const SpinError& e) {
  return "relative sigma " + Fmt(e.relative_sigma, 3) + " on |w|, axis sigma " +
         Fmt(e.angle_sigma_deg, 3) + " deg, gyro (towards the flight) sigma " +
         Fmt(e.gyro_sigma_deg, 3) + " deg";
}

nlohmann::json PointsJson(const std::vector<TimedPoint>& points, double t0, double sigma) {
  nlohmann::json a = nlohmann::json::array();
  for (const TimedPoint& p : points) {
    a.push_back({{"t", p.t - t0}, {"position", {p.p.x(), p.p.y(), p.p.z()}}, {"sigma", sigma}});
  }
  return a;
}

nlohmann::json ObservationsJson(const nlohmann::json& flights,
                                const std::vector<std::string>& notes) {
  return {{"format", "aerofit.observations/1"}, {"notes", notes}, {"flights", flights}};
}

}  // namespace aerofit::import

namespace aerofit {

void CheckSpinError(const SpinError& e) {
  if (!(e.relative_sigma > 0.0) || !std::isfinite(e.relative_sigma)) {
    throw InputError("--spin-relative-sigma " + import::Fmt(e.relative_sigma) +
                     ": expected a relative sigma > 0");
  }
  auto angle = [](double a, const char* flag) {
    if (!(a > 0.0 && a <= 180.0)) {
      throw InputError(std::string(flag) + " " + import::Fmt(a) +
                       ": expected an angle in (0, 180] degrees");
    }
  };
  angle(e.angle_sigma_deg, "--spin-angle-sigma-deg");
  angle(e.gyro_sigma_deg, "--gyro-sigma-deg");
}

}  // namespace aerofit
