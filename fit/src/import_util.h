// Shared pieces of the measurement readers (measurement_import.h): text
// tables with errors that name file, line and column; kinematic guesses from
// the first samples; a model-free estimate of the measurement noise; the
// inline sphere scenario of one measured flight.
#ifndef AEROFIT_FIT_IMPORT_UTIL_H_
#define AEROFIT_FIT_IMPORT_UTIL_H_

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aerofit/fit/measurement_import.h"
#include "report_format.h"

namespace aerofit::import {

struct TimedPoint {
  double t = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

// A text table: rows of fields, with the line number of each row.
struct TextTable {
  std::string file;
  std::vector<std::string> header;  // empty if the table has none
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;
  // Index of a header column; InputError naming the file if absent.
  int Column(const std::string& name) const;
};

// Reads a delimited text file. `delimiter` ',' honours double quotes (CSV);
// '\t' and ';' split plainly. Blank lines are skipped. InputError if the file
// cannot be read or is empty.
TextTable ReadTable(const std::string& file, char delimiter, bool has_header);

// A finite number from a field; InputError "FILE:LINE: column C: ...".
double ParseNumber(const TextTable& table, std::size_t row, int column);
// As ParseNumber, but returns false for an empty or non-numeric field.
bool TryParseNumber(const std::string& field, double* value);

// Position and velocity at time t_ref from a least-squares quadratic through
// the first `n` points (per coordinate).
struct KinematicState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
};
KinematicState QuadraticState(const std::vector<TimedPoint>& points, double t_ref, int n);

// The measurement noise per coordinate, without a flight model: residuals of
// quadratics fitted to sliding windows of `window` samples, pooled over all
// segments with their degrees of freedom (a quadratic is exact for free
// flight to O(window^3 dt^3 jerk), far below millimetres here). Returns the
// RMS over the three coordinates; `per_axis` gets each.
double LocalNoise(const std::vector<std::vector<TimedPoint>>& segments, int window,
                  Eigen::Vector3d* per_axis);

// The inline scenario of a measured flight of a sphere, launched at `state`
// (time 0 = the flight's first sample), spin in the world frame, flying
// until `t_end` (event "none").
nlohmann::json SphereScenario(const std::string& name, double mass, double radius,
                              double inertia_factor, const BallImportOptions& ball, double cd,
                              double cm, const KinematicState& state, const Eigen::Vector3d& spin,
                              double t_end);

// Points as observation JSON, times shifted by -t0.
// A flight's `spin_prior` at the measured spin `w` (world frame) with `e`.
nlohmann::json SpinPriorJson(const Eigen::Vector3d& w, const SpinError& e);
// "relative sigma R, axis A deg, gyro G deg", for the notes.
std::string DescribeSpinError(const SpinError& e);

nlohmann::json PointsJson(const std::vector<TimedPoint>& points, double t0, double sigma);

// The observations document around `flights`.
nlohmann::json ObservationsJson(const nlohmann::json& flights,
                                const std::vector<std::string>& notes);

using report::Fmt;

}  // namespace aerofit::import

#endif  // AEROFIT_FIT_IMPORT_UTIL_H_
