// The camera as a fit varies it: nine numbers a person can read, and the
// projection written on them (any scalar type, so that Jets flow through the
// camera as through the flight).
//
// Camera block (kCameraBlockSize entries; angles in radians inside, degrees
// in reports):
//   0 focal    fx [px]; fy = aspect fx with the aspect ratio of the camera's
//              K kept, and K's skew kept
//   1 cx, 2 cy the principal point [px]
//   3 distance the camera centre's signed distance from the flight plane
//              y_W = 0 [m]: the centre is at y_W = -distance (a camera on the
//              right of a throw along +x has distance > 0)
//   4 yaw      the optical axis turned about the vertical from +y_W towards
//              +x_W (downrange)
//   5 pitch    the optical axis above the horizontal
//   6 roll     about the optical axis, turning the camera's right towards its
//              down (the image content turns anticlockwise)
//   7 x        the camera centre's downrange position x_W [m]
//   8 height   the camera centre's height z_W [m]
//   9 size_bias_px  not the camera's geometry but what its tracker adds to
//              every apparent size [px] (measured = image + bias: an edge
//              estimate on compressed video is off by a constant of order
//              0.1 px, which 50 frames would otherwise read as a 1% scale);
//              0 in CameraBlockOf, ignored by CameraWithBlock
// With yaw = pitch = roll = 0 the camera looks along +y_W, square on to the
// flight plane, with downrange to the right of the image and up at its top.
//
// In terms of the camera frame C (x_C right, y_C down, z_C forward) and
// W (frames in core/scalar.h): forward f = (sin(yaw) cos(pitch),
// cos(yaw) cos(pitch), sin(pitch)), r0 = (cos(yaw), -sin(yaw), 0),
// d0 = f x r0; right r = cos(roll) r0 + sin(roll) d0, down
// d = -sin(roll) r0 + cos(roll) d0; the rows of R_CW are r, d, f, and
// t = -R_CW p_WC with p_WC = (x, -distance, height). The angles are singular
// only for a camera looking straight up or down (pitch = +-90 degrees), where
// yaw and roll are the same rotation.
//
// Distortion (k1 k2 p1 p2 k3) is the camera's, held fixed.
#ifndef AEROFIT_CAMERA_CAMERA_PARAMETERS_H_
#define AEROFIT_CAMERA_CAMERA_PARAMETERS_H_

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "aerofit/camera/camera_model.h"
#include "aerofit/core/scalar.h"

namespace aerofit {

constexpr int kCameraBlockSize = 10;
// The entries that are the camera's geometry (all but the size bias).
constexpr int kCameraGeometrySize = 9;
enum CameraIndex {
  kFocal = 0,
  kPrincipalU,
  kPrincipalV,
  kDistance,
  kYaw,
  kCameraPitch,
  kRoll,
  kCameraX,
  kCameraHeight,
  kSizeBias
};

// "focal", "cx", "cy", "distance", "yaw_deg", "pitch_deg", "roll_deg", "x",
// "height", "size_bias_px".
const char* CameraIndexName(int index);
// Index of a name, or -1.
int CameraIndexOf(const std::string& name);
// Factor from block units to report units (degrees for angles).
double CameraReportScale(int index);

// R_CW of the angles (above).
template <typename T>
Mat3<T> CameraRotation(const T& yaw, const T& pitch, const T& roll) {
  using std::cos;
  using std::sin;
  const T cy = cos(yaw), sy = sin(yaw), cp = cos(pitch), sp = sin(pitch);
  const T cr = cos(roll), sr = sin(roll);
  const Vec3<T> f(sy * cp, cy * cp, sp);
  const Vec3<T> r0(cy, -sy, T(0));
  const Vec3<T> d0 = f.cross(r0);
  const Vec3<T> r = cr * r0 + sr * d0;
  const Vec3<T> d = -sr * r0 + cr * d0;
  Mat3<T> R;
  R.row(0) = r.transpose();
  R.row(1) = d.transpose();
  R.row(2) = f.transpose();
  return R;
}

// The block of a camera (its pose and intrinsics read back into the angles
// and positions above), and the camera of a block (distortion, aspect, skew
// and image size from `base`). CameraWithBlock(c, CameraBlockOf(c)) is c to
// rounding.
std::array<double, kCameraBlockSize> CameraBlockOf(const CameraModel& camera);
CameraModel CameraWithBlock(const CameraModel& base, const double* block);

// The camera-frame position of a world point under the block's pose.
template <typename T>
Vec3<T> CameraFramePoint(const T* block, const Vec3<T>& p_W) {
  const Mat3<T> R = CameraRotation(block[kYaw], block[kCameraPitch], block[kRoll]);
  const Vec3<T> c(block[kCameraX], -block[kDistance], block[kCameraHeight]);
  return R * (p_W - c);
}

// Normalised image coordinates -> pixels through the base camera's
// distortion and the block's intrinsics.
template <typename T>
Eigen::Matrix<T, 2, 1> DistortToPixel(const CameraModel& base, const T* block, const T& x,
                                      const T& y) {
  T x_d, y_d;
  Distort(base.dist, x, y, &x_d, &y_d);
  const double aspect = base.K(1, 1) / base.K(0, 0), skew = base.K(0, 1) / base.K(0, 0);
  const T& f = block[kFocal];
  return Eigen::Matrix<T, 2, 1>(f * (x_d + skew * y_d) + block[kPrincipalU],
                                f * aspect * y_d + block[kPrincipalV]);
}

// The direction, in the camera frame C, of the ray through pixel `uv` under
// the block's intrinsics and the base camera's distortion (DistortToPixel
// undone): (x, y, 1) with (x, y) the undistorted normalised coordinates.
template <typename T>
Vec3<T> PixelRay(const CameraModel& base, const T* block, const Eigen::Vector2d& uv) {
  const double aspect = base.K(1, 1) / base.K(0, 0), skew = base.K(0, 1) / base.K(0, 0);
  const T& f = block[kFocal];
  const T y_d = (T(uv[1]) - block[kPrincipalV]) / (f * aspect);
  const T x_d = (T(uv[0]) - block[kPrincipalU]) / f - skew * y_d;
  T x, y;
  Undistort(base.dist, x_d, y_d, &x, &y);
  return Vec3<T>(x, y, T(1.0));
}

// The world's up (+z_W) in the camera frame of the block's pose.
template <typename T>
Vec3<T> CameraFrameUp(const T* block) {
  return CameraRotation(block[kYaw], block[kCameraPitch], block[kRoll]).col(2);
}

// ProjectPoint (camera_model.h) with the camera of the block. False when the
// point is not in front of the camera.
template <typename T>
bool ProjectWithBlock(const CameraModel& base, const T* block, const Vec3<T>& p_W,
                      Eigen::Matrix<T, 2, 1>* uv) {
  const Vec3<T> p_C = CameraFramePoint(block, p_W);
  if (!(ValueOf(p_C[2]) > kMinCameraDepth)) return false;
  *uv = DistortToPixel(base, block, p_C[0] / p_C[2], p_C[1] / p_C[2]);
  return true;
}

// The image of a sphere of radius `radius` centred at p_W: not a circle of
// radius f R / Z at the projected centre, but the conic where the cone from
// the camera centre touching the sphere meets the image plane. In normalised
// coordinates, with X the centre in C and k = |X|^2 - R^2, the conic is
//   x^T (X X^T - k I) x = 0,   x = (x, y, 1),
// an ellipse elongated away from the principal point, whose centre
//   c = (X_x, X_y) Z / (Z^2 - R^2)
// lies beyond the projected centre (X_x, X_y) / Z by R^2 / (Z^2 - R^2) of its
// distance from the axis (0.4 px for a ball 3% of its distance wide, 400 px
// from the image centre). Written (p - c)^T A (p - c) = 1, A = B / s with B
// the conic's 2x2 block and s = b^T B^-1 b - M_33.
//
// What a tracker measures across the image direction `axis` (a unit 2-vector
// in pixels) is the image's extent along it: `half_width` is the ellipse's
// support half-width along `axis`, sqrt(m^T A^-1 m) in pixels with m the
// axis pulled back to normalised coordinates, reached at the two points
// c +- A^-1 m / sqrt(m^T A^-1 m) (not the chord through the centre, which
// is shorter off the ellipse's axes). `centre_uv` is the image's centre:
// across `axis` the distorted conic centre, along it the midpoint of the two
// extreme points, each distorted (exact without distortion; with it, first
// order in the sphere's angular size). False when the sphere is not wholly
// in front of the camera.
template <typename T>
bool SphereImage(const CameraModel& base, const T* block, const Vec3<T>& p_W, double radius,
                 const Eigen::Vector2d& axis, Eigen::Matrix<T, 2, 1>* centre_uv, T* half_width) {
  using std::sqrt;
  const Vec3<T> X = CameraFramePoint(block, p_W);
  const T& Z = X[2];
  const T R2 = T(radius * radius);
  if (!(ValueOf(Z) > kMinCameraDepth) || !(ValueOf(Z * Z - R2) > 0.0)) return false;
  const T k = X.dot(X) - R2;
  // B = X2 X2^T - k I (negative definite), b = Z X2, M_33 = Z^2 - k.
  const T B00 = X[0] * X[0] - k, B01 = X[0] * X[1], B11 = X[1] * X[1] - k;
  const T det = B00 * B11 - B01 * B01;
  if (!(ValueOf(det) > 0.0)) return false;
  const T Bi00 = B11 / det, Bi01 = -B01 / det, Bi11 = B00 / det;
  const T b0 = Z * X[0], b1 = Z * X[1];
  const T xc = -(Bi00 * b0 + Bi01 * b1), yc = -(Bi01 * b0 + Bi11 * b1);
  const T s = -(b0 * xc + b1 * yc) - (Z * Z - k);
  if (!(ValueOf(s) < 0.0)) return false;
  // m = K2^T axis with K2 = [1 skew; 0 aspect] (the focal length cancels in
  // the extreme points); w = A^-1 m = s B^-1 m.
  const double aspect = base.K(1, 1) / base.K(0, 0), skew = base.K(0, 1) / base.K(0, 0);
  const Eigen::Vector2d dir = axis.normalized();
  const double m0 = dir[0], m1 = skew * dir[0] + aspect * dir[1];
  const T w0 = s * (Bi00 * m0 + Bi01 * m1), w1 = s * (Bi01 * m0 + Bi11 * m1);
  const T h2 = w0 * m0 + w1 * m1;
  if (!(ValueOf(h2) > 0.0)) return false;
  const T h = sqrt(h2);
  const Eigen::Matrix<T, 2, 1> centre = DistortToPixel(base, block, xc, yc);
  const Eigen::Matrix<T, 2, 1> e_plus = DistortToPixel(base, block, xc + w0 / h, yc + w1 / h);
  const Eigen::Matrix<T, 2, 1> e_minus = DistortToPixel(base, block, xc - w0 / h, yc - w1 / h);
  const Eigen::Matrix<T, 2, 1> d = e_plus - e_minus;
  *half_width = T(0.5) * (T(dir[0]) * d[0] + T(dir[1]) * d[1]);
  const Eigen::Matrix<T, 2, 1> mid = T(0.5) * (e_plus + e_minus);
  const T along = T(dir[0]) * (mid[0] - centre[0]) + T(dir[1]) * (mid[1] - centre[1]);
  (*centre_uv)[0] = centre[0] + along * dir[0];
  (*centre_uv)[1] = centre[1] + along * dir[1];
  return true;
}

}  // namespace aerofit

#endif  // AEROFIT_CAMERA_CAMERA_PARAMETERS_H_
