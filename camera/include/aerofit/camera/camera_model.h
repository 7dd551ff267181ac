// The camera: a pinhole with OpenCV's distortion model, and its file
// (FORMATS.md `aerofit.camera/1`). OpenCV's own FileStorage files (YAML/XML)
// are read by the vision library (aerofit/vision/camera_file.h), so that this
// one needs no OpenCV: a fit links it without linking vision.
//
// Measurement model (the same as cv::projectPoints):
//
//   x_C = R p_W + t                          world -> camera (z_C forward)
//   x = x_C / z_C,  y = y_C / z_C,  r2 = x^2 + y^2
//   x_d = x (1 + k1 r2 + k2 r2^2 + k3 r2^3) + 2 p1 x y + p2 (r2 + 2 x^2)
//   y_d = y (1 + k1 r2 + k2 r2^2 + k3 r2^3) + p1 (r2 + 2 y^2) + 2 p2 x y
//   [u, v, 1]^T = K [x_d, y_d, 1]^T
//
// Pixel convention (OpenCV's): the centre of the top-left pixel is (0, 0), u
// grows to the right and v downwards.
//
// ProjectPoint is written once on a scalar type T (double or ceres::Jet) so
// that a fit can carry derivatives through it; this header includes no Ceres
// and no OpenCV.
#ifndef AEROFIT_CAMERA_CAMERA_MODEL_H_
#define AEROFIT_CAMERA_CAMERA_MODEL_H_

#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "aerofit/core/scalar.h"

namespace aerofit {

struct CameraModel {
  std::string name;
  int width = 0, height = 0;  // image size [px]; 0 when a file did not say
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 5, 1> dist = Eigen::Matrix<double, 5, 1>::Zero();  // k1 k2 p1 p2 k3
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();  // world-to-camera: x_c = R p_W + t
};

// Points closer to the camera plane than this (in metres along the optical
// axis), or behind it, have no image.
inline constexpr double kMinCameraDepth = 1e-6;

// OpenCV's distortion of normalised image coordinates (x, y) -> (x_d, y_d),
// with dist = k1 k2 p1 p2 k3 (above).
template <typename T>
void Distort(const Eigen::Matrix<double, 5, 1>& dist, const T& x, const T& y, T* x_d, T* y_d) {
  const double k1 = dist[0], k2 = dist[1], p1 = dist[2], p2 = dist[3], k3 = dist[4];
  const T r2 = x * x + y * y;
  const T radial = T(1.0) + r2 * (k1 + r2 * (k2 + r2 * k3));
  const T xy = x * y;
  *x_d = x * radial + xy * (2.0 * p1) + (r2 + x * x * 2.0) * p2;
  *y_d = y * radial + (r2 + y * y * 2.0) * p1 + xy * (2.0 * p2);
}

// Its inverse by fixed-point iteration (as cv::undistortPoints): exact to
// rounding within a few iterations for phone-like distortion; a fixed count,
// so that Jets flow through it smoothly.
template <typename T>
void Undistort(const Eigen::Matrix<double, 5, 1>& dist, const T& x_d, const T& y_d, T* x, T* y) {
  *x = x_d;
  *y = y_d;
  if (dist.isZero()) return;
  for (int i = 0; i < 20; ++i) {
    T xd, yd;
    Distort(dist, *x, *y, &xd, &yd);
    *x = *x - (xd - x_d);
    *y = *y - (yd - y_d);
  }
}

// Projects a world point; returns false (and leaves *uv alone) when the point
// is behind the camera (z_C <= kMinCameraDepth).
template <typename T>
bool ProjectPoint(const CameraModel& cam, const Eigen::Matrix<T, 3, 1>& p_W,
                  Eigen::Matrix<T, 2, 1>* uv) {
  T p_C[3];
  for (int i = 0; i < 3; ++i) {
    p_C[i] = p_W[0] * cam.R(i, 0) + p_W[1] * cam.R(i, 1) + p_W[2] * cam.R(i, 2) + cam.t[i];
  }
  if (!(ValueOf(p_C[2]) > kMinCameraDepth)) return false;
  T x_d, y_d;
  Distort(cam.dist, T(p_C[0] / p_C[2]), T(p_C[1] / p_C[2]), &x_d, &y_d);
  (*uv)[0] = x_d * cam.K(0, 0) + y_d * cam.K(0, 1) + cam.K(0, 2);
  (*uv)[1] = y_d * cam.K(1, 1) + cam.K(1, 2);
  return true;
}

// Reads a camera object. `path` is its JSON path inside `file` ("" for a
// whole camera file, "cameras.side" for one inline in observations). The
// "format" key is required at the document root and optional inline. Throws
// InputError naming the file, the key and the expectation.
CameraModel ParseCamera(const nlohmann::json& json, const std::string& file,
                        const std::string& path);

// Checks what every camera must satisfy, however it was read: K upper
// triangular with fx, fy > 0 and K(2, 2) = 1, finite distortion, R a
// rotation, t finite, a non-negative image size. `key_prefix` is the JSON path
// of the camera object in `file` ("" for a whole file), for the messages.
// Throws InputError.
void ValidateCamera(const CameraModel& camera, const std::string& file,
                    const std::string& key_prefix);

// What a camera file holds, which decides who can read it.
enum class CameraFileFormat {
  kAerofitJson,        // aerofit.camera/1: LoadCameraJson
  kOpenCvFileStorage,  // OpenCV's YAML, XML, or JSON with `camera_matrix`:
                       // vision's LoadOpenCvCamera (aerofit/vision/camera_file.h)
};

// Tells the format of a camera file from its first bytes (a JSON object is
// OpenCV's when it has `camera_matrix` and no `format`), else from its
// extension (.yml, .yaml, .xml). Throws InputError for a missing, empty or
// unrecognised file, or a JSON file that does not parse.
CameraFileFormat DetectCameraFileFormat(const std::string& file);

// Reads an aerofit.camera/1 JSON file. An OpenCV FileStorage file is refused
// with an InputError that says it needs the vision component. Throws
// InputError naming the file, the key and the expectation.
CameraModel LoadCameraJson(const std::string& file);

// The aerofit.camera/1 object of a camera.
nlohmann::json CameraJson(const CameraModel& camera);

}  // namespace aerofit

#endif  // AEROFIT_CAMERA_CAMERA_MODEL_H_
