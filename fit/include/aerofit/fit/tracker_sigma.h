// The tracker's sigma of one frame before the frame exists: the blob
// detector's own model (vision/include/aerofit/vision/blob_detector.h, step
// 3) evaluated on the image the object will make,
//   sigma^2 = 9 var_noise + (0.25 px / minor_px)^2 + floor^2 + extra^2,
// where var_noise is the noise propagated through the coverage and the
// centroid: the sum over the detector's region of var(alpha) (u - u_c)^2 /
// A^2 (per axis, the larger), var(alpha) = (noise / contrast)^2, A the
// covered area. The region is what differs from the background by the
// coarse threshold (max(12, 6 noise / s) grey levels at detection scale s:
// 1, 2 from 1280 px wide, 3 from 1800), grown by s + 2 px (the detector's
// dilations); every pixel of it carries the noise of its coverage (the
// colour-line estimate, where the object's colour differs in chroma from
// the background's). The coverage alpha of each pixel is computed exactly
// for an ellipse (semi-axes along u and v) swept along the image motion
// during the exposure (the fraction of the exposure a point is covered), on
// 4 x 4 points per pixel. `extra` is the scatter a real track adds
// (vision/include/aerofit/vision/track_noise.h: 0.37 px against 0.16 px on
// the real free throw). The constants are the detector's (9, 0.25 px,
// 0.03 px, 12 grey levels, 2 px); vision/ is not linked here (fit/ needs no
// OpenCV), so they are repeated, and tests/vision/tracker_sigma_test.cc
// holds the two in step.
#ifndef AEROFIT_FIT_TRACKER_SIGMA_H_
#define AEROFIT_FIT_TRACKER_SIGMA_H_

#include <Eigen/Core>
#include <string>

namespace aerofit {

struct TrackerModel {
  bool blob_model = false;  // false: every frame has sigma_px
  double sigma_px = 0.5;    // given, per axis
  // The blob model's inputs: the sensor noise per channel and the
  // object's contrast against the background [grey levels] (the
  // background's colour across the object's: |B_perp| of the detector's
  // colour-line model), the scatter a real track adds,
  // and the object's thinness (minor / major semi-axis of its image: 1 for
  // a ball, about 0.2 for a disc seen from the side).
  double noise = 2.0, contrast = 80.0, extra_px = 0.0, aspect = 1.0;
  double floor_px = 0.03;
  // The apparent size's sigma [px] (spheres; 0: the size is not measured).
  double sigma_radius_px = 0.0;
};

// The blob detector's sigma per axis [px] of an object whose image has
// semi-axes `major_px` (along u) and `minor_px` (along v) and moves by
// `blur_px` (a vector in pixels) during the exposure, at detection scale
// `detection_scale` (DetectionScale).
double BlobCentroidSigma(const TrackerModel& model, double major_px, double minor_px,
                         const Eigen::Vector2d& blur_px, int detection_scale = 1);

// The detector's scale for an image `width` px wide (vision's
// AutoDetectionScale): 3 from 1800 px, 2 from 1280, else 1.
int DetectionScale(int width);

// "sigma_px 0.5 px per frame" or "the blob model: noise 2, contrast 80, ...".
std::string DescribeTracker(const TrackerModel& model);

}  // namespace aerofit

#endif  // AEROFIT_FIT_TRACKER_SIGMA_H_
