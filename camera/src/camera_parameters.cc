#include "aerofit/camera/camera_parameters.h"

#include <algorithm>
#include <numbers>

namespace aerofit {

const char* CameraIndexName(int index) {
  static const char* names[kCameraBlockSize] = {"focal",   "cx",          "cy",       "distance",
                                                "yaw_deg", "pitch_deg",   "roll_deg", "x",
                                                "height",  "size_bias_px"};
  return names[index];
}

int CameraIndexOf(const std::string& name) {
  for (int i = 0; i < kCameraBlockSize; ++i) {
    if (name == CameraIndexName(i)) return i;
  }
  return -1;
}

double CameraReportScale(int index) {
  return (index == kYaw || index == kCameraPitch || index == kRoll) ? 180.0 / std::numbers::pi
                                                                    : 1.0;
}

std::array<double, kCameraBlockSize> CameraBlockOf(const CameraModel& camera) {
  const Eigen::Matrix3d& R = camera.R;  // R_CW: rows right, down, forward
  const Eigen::Vector3d f = R.row(2).transpose(), r = R.row(0).transpose();
  const double yaw = std::atan2(f[0], f[1]);
  const double pitch = std::asin(std::clamp(f[2], -1.0, 1.0));
  const Eigen::Vector3d r0(std::cos(yaw), -std::sin(yaw), 0.0);
  const Eigen::Vector3d d0 = f.cross(r0);
  const double roll = std::atan2(r.dot(d0), r.dot(r0));
  const Eigen::Vector3d c = -R.transpose() * camera.t;  // p_WC
  return {camera.K(0, 0), camera.K(0, 2), camera.K(1, 2), -c[1], yaw, pitch, roll, c[0], c[2], 0.0};
}

CameraModel CameraWithBlock(const CameraModel& base, const double* block) {
  CameraModel c = base;
  const double aspect = base.K(1, 1) / base.K(0, 0), skew = base.K(0, 1) / base.K(0, 0);
  c.K << block[kFocal], skew * block[kFocal], block[kPrincipalU], 0.0, aspect * block[kFocal],
      block[kPrincipalV], 0.0, 0.0, 1.0;
  c.R = CameraRotation(block[kYaw], block[kCameraPitch], block[kRoll]);
  const Eigen::Vector3d p_WC(block[kCameraX], -block[kDistance], block[kCameraHeight]);
  c.t = -c.R * p_WC;
  return c;
}

}  // namespace aerofit
