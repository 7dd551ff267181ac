// Candidate objects in one frame: what differs from the background, cleaned
// up, cut into blobs, each measured to sub-pixel accuracy.
//
// 1. Coarse: at the detection scale (2x smaller for frames 1280 px wide,
//    3x from 1800 px), the luma of |I - B| per channel, thresholded at
//    max(min_threshold, 6 x the noise sigma / scale), dilated once (joins the faint
//    parts of a blur streak) and split into 8-connected components.
// 2. Fine, at full resolution around each component: the coverage
//    alpha(p) in [0, 1] of every pixel, from the compositing model
//    I = alpha O + (1 - alpha) B:
//      alpha = (I - B) . (O - B) / |O - B|^2,
//    where O is the object's own colour at the nearest "core" pixel (one
//    that differs from B by at least 80% of the blob's 90th percentile; a
//    core pixel has alpha = 1). The centroid is the alpha-weighted mean
//    position: the object's area centroid, unbiased by a textured
//    background, and for a motion-blur streak (alpha = the fraction of the
//    exposure a pixel was covered) the position at mid-exposure.
//    The object's chroma is unmixed from the background's first (the core
//    of a thin or blurred object is rarely fully covered): every pixel's
//    difference lies in the plane of the object's chroma and its background.
// 3. Its uncertainty per axis (sigma_px):
//      sigma^2 = 9 var_noise + (0.25 px / minor_px)^2 + sigma_floor_px^2,
//    var_noise the noise propagated through the coverage and the centroid,
//    at the noise level the object's own pixels show (compression errors
//    concentrate there), times 9 for compression errors that are correlated
//    over about 3x3 px; the second term for coverage errors at the rim,
//    which weigh more the thinner the blob; the floor for perspective (an
//    image centroid is not the image of the centre). Calibrated on rendered
//    clips (.avi, .mp4) so that error / sigma has an RMS near 1 (0.9-1.3).
//    The tracker adds a term for motion that starts or stops within the
//    exposure (tracker.h).
// 4. Shape: the alpha-weighted second moments give the ellipse of the blob;
//    `fill` = area / moment-ellipse area of the pixels at least half covered
//    (of the alpha map for blobs under 20 such pixels) is ~1 for a ball, a
//    disc or a motion-blur streak of either, lower for people, other
//    non-convex shapes and noise.
#ifndef AEROFIT_VISION_BLOB_DETECTOR_H_
#define AEROFIT_VISION_BLOB_DETECTOR_H_

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "aerofit/vision/background_model.h"
#include "aerofit/vision/colour_model.h"
#include "aerofit/vision/edge_radius.h"

namespace aerofit {

// What the edge-radius fit of a candidate needs when it is deferred
// (BlobDetectorOptions::defer_edge_fit): the binned profile, the first
// radius and the axis.
struct DeferredEdgeFit {
  EdgeProfile profile;
  double guess_px = 0.0;  // the moment ellipse's minor semi-axis
  double axis = 0.0;      // as BlobCandidate::edge_axis
};

struct BlobCandidate {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // px, full resolution
  double sigma_px = 1.0;                         // per axis
  double area_px = 0.0;                          // sum of alpha
  double radius_px = 0.0;                        // sqrt(area / pi), for association
  // The radius from the edge of the profile across the minor axis (across
  // the motion; edge_radius.h), its sigma, and that axis [rad from +u, in
  // (-pi/2, pi/2]]; 0 when the fit failed.
  double edge_radius_px = 0.0, sigma_edge_radius_px = 0.0, edge_axis = 0.0;
  // With BlobDetectorOptions::defer_edge_fit, the fit still to be made
  // (FitDeferredEdge), the three above 0 until then; null otherwise.
  std::shared_ptr<const DeferredEdgeFit> deferred_edge;
  double major_px = 0.0, minor_px = 0.0;  // semi-axes of the moment ellipse
  double angle = 0.0;                     // of the major axis [rad]
  double fill = 0.0;                      // area / moment-ellipse area
  double colour_score = 1.0;              // ColourModel::Score of the core, 1 without one
  double contrast = 0.0;                  // median |O - B| of the core (grey levels)
  cv::Vec3f colour = cv::Vec3f(0, 0, 0);  // mean BGR of the core
  cv::Rect box;                           // full resolution
  bool touches_border = false;

  // In (0, 1]: how much this blob looks like a compact sports object
  // (solid, not too elongated, the right colour).
  double Quality() const;
};

struct BlobDetectorOptions {
  int scale = 0;                 // detection scale; 0: 3 from 1800 px wide, 2 from 1280 px, else 1
  double min_threshold = 12.0;   // grey levels
  double min_radius_px = 1.5;    // smaller blobs are noise
  double max_radius_px = 0.0;    // 0: 12% of the smaller image side
  int max_candidates = 48;       // per frame, the largest first
  double sigma_floor_px = 0.03;  // perspective and the rest (see 3. above)
  double background_rate = 0.02;
  std::optional<ColourModel> colour;
  // Bin each candidate's edge profile but leave the fit of its radius to
  // FitDeferredEdge (BlobCandidate::deferred_edge): the tracker fits only
  // its track's candidates (TrackVideo), which gives the same doubles.
  bool defer_edge_fit = false;
};

// Makes the edge-radius fit a candidate's detector deferred: sets
// edge_radius_px, sigma_edge_radius_px and edge_axis as Detect does without
// defer_edge_fit, and clears deferred_edge. Nothing to do without one.
void FitDeferredEdge(BlobCandidate* candidate);

class BlobDetector {
 public:
  BlobDetector(const BlobDetectorOptions& options, const cv::Mat& background_bgr);

  // The candidates of one 8-bit BGR frame; updates the background.
  std::vector<BlobCandidate> Detect(const cv::Mat& frame_bgr);
  // The same looking only in `windows` (full resolution; the tracker's
  // search windows, tracker.h): the foreground, its components and the
  // background's update are made there only (BackgroundModel::Update). A
  // component that reaches a window's edge inside the image may be cut:
  // it is marked touches_border (not a measurement). Inside the windows the
  // candidates are those Detect finds, but for the background outside them.
  std::vector<BlobCandidate> Detect(const cv::Mat& frame_bgr, const std::vector<cv::Rect>& windows);

  // Looks again near `uv` (the track's prediction, after Detect on the same
  // frame) for an object of colour `bgr` and about `radius_px`, among pixels
  // that differ from the background: the object split from a blob it merged
  // with (passing in front of a person). Its pixels are those at least half
  // covered: by the colour-line coverage where the object is over the
  // background, by chroma (within 10 degrees) and brightness (0.5 to 1.6
  // times) where it is over something else. Their centroid is the
  // measurement, with a sigma of max(0.5 px, 5% of the radius): what lies
  // behind the rim is unknown. Returns false if nothing of that colour and
  // size is there.
  bool DetectNear(const cv::Mat& frame_bgr, const Eigen::Vector2d& uv, double radius_px,
                  const cv::Vec3f& bgr, BlobCandidate* out) const;

  const BackgroundModel& background() const { return background_; }
  double threshold() const { return threshold_; }
  int scale() const { return background_.scale(); }

 private:
  void EstimateNoiseOnce(const cv::Mat& frame_bgr);
  // Components of mask_ within `bound` into candidates (`windows_small`:
  // where the mask is valid, at detection scale, inside `bound`; empty for
  // the whole frame).
  std::vector<BlobCandidate> Candidates(const cv::Mat& frame_bgr,
                                        const std::vector<cv::Rect>& windows_small,
                                        const cv::Rect& bound);
  bool Refine(const cv::Mat& frame_bgr, const cv::Mat& labels, int label, const cv::Rect& small_box,
              BlobCandidate* out) const;

  BlobDetectorOptions options_;
  BackgroundModel background_;
  double threshold_ = 0.0;       // coarse, luma of |I - B| at detection scale
  double full_threshold_ = 0.0;  // fine, |I - B| at full resolution
  bool noise_known_ = false;
  cv::Mat small_, diff_, gray_diff_, mask_, window_mask_, labels_, stats_;
};

// The detection scale BlobDetectorOptions::scale = 0 picks for a frame width.
int AutoDetectionScale(int width);

}  // namespace aerofit

#endif  // AEROFIT_VISION_BLOB_DETECTOR_H_
