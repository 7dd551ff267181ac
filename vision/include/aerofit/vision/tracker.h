// Following one object through a video: blob candidates (blob_detector.h)
// associated over frames by constant-acceleration Kalman filters
// (kalman_filter.h).
//
// Every candidate that no track claims starts a tentative track; a track is
// confirmed after `confirm_hits` consecutive detections (the second one is
// searched within max_speed, the third within the filter's gate) and ends
// after `max_missed` consecutive frames without one. Each frame, confirmed
// tracks claim candidates first, cheapest first; the cost of a pair is
//
//   d^2 (Mahalanobis, gated at gate_chi2) + 4 ln^2(area ratio)
//     - 2 ln(candidate quality),
//
// and a candidate whose area differs from the track's by more than 3x
// (merged with a hand, a person, the border) is not a measurement. A
// confirmed track left without a candidate looks again near its prediction
// for something of its colour and size (BlobDetector::DetectNear: the object
// split from what it passes); failing that the frame is "predicted". Each
// track learns its measurement noise from its innovations (real blobs jitter
// more than their centroid noise). Other moving things (a person, a bird)
// get tracks of their own.
//
// At the end the object's track is the confirmed one with the highest score:
// its summed candidate quality (shape, colour) times factors for moving fast
// (about a radius per frame), far (a tenth of the image height), its size
// (in the expected range, or at least 1% of the image height in radius), and
// flying (a parabola fits its windows of seven detections); when a seed
// region is given, one that started in it. Tracks that ended
// or began near it and continue it within the gate (or after a bounce start
// again where it was, with its size and colour) are chained to it. Frames
// of the object's track: "detected" where measured (sigma_px: the blob's,
// blob_detector.h, combined with dL / 4 where the motion-blur streak is
// shorter by dL than its neighbours' say: the object started or stopped
// moving within the exposure, a launch or a bounce, and the centroid is off
// the mid-exposure position by up to that much), "predicted" (the
// filter's extrapolation) across gaps of at most max_missed frames, "lost"
// elsewhere.
//
// Search windows (TrackerOptions::window): once a track is established
// (confirmed, detected in the last frame, and over its last seven
// detections moving by at least half a radius per frame along a parabola:
// the object in flight), a frame is searched only in a window around every
// live track's prediction (BlobDetector::Detect with windows): the gate
// (gate_chi2 of the prediction's variance and the measurement's) or the
// reach of a second detection for a track of one, capped by WithinReach,
// plus the object's size (its moment ellipse, 1.8x for the growth the size
// test allows) and a margin. Every full_scan_interval frames, and whenever
// no track is established (the object lost, or missed in the last frame, or
// not yet found; or a seed region not yet found), or the windows would cover
// half the image, the whole frame is searched: new objects start tracks
// there, at most full_scan_interval - 1 frames late. Outside the windows the
// background follows the scene only at those frames (background_model.h).
#ifndef AEROFIT_VISION_TRACKER_H_
#define AEROFIT_VISION_TRACKER_H_

#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "aerofit/camera/track.h"
#include "aerofit/vision/blob_detector.h"
#include "aerofit/vision/kalman_filter.h"
#include "aerofit/vision/track_noise.h"
#include "aerofit/vision/video_source.h"

namespace aerofit {

struct TrackerOptions {
  BlobDetectorOptions detector;
  // The first detection of the object lies in this rectangle (px).
  std::optional<cv::Rect2d> seed;
  // The object's image radius range (px), when known; without it the
  // object is expected to be at least 1% of the image height in radius.
  std::optional<std::pair<double, double>> expected_radius_px;
  // Jerk spectral density q [px^2/s^5]; 0: 2e8 (h / 720)^2.
  double jerk_psd = 0.0;
  double gate_chi2 = 16.0;
  int confirm_hits = 3;
  int max_missed = 6;
  // The fastest image motion for a second detection [px/s]; 0: 2.5 image
  // heights per second.
  double max_speed_px_s = 0.0;
  // Standard deviation of the unknown image acceleration when a track starts
  // [px/s^2]; 0: 4 image heights per second squared.
  double initial_acceleration_sigma = 0.0;
  int max_hypotheses = 40;
  // Frames sampled over the video for the median background.
  int background_samples = 25;
  // Only these video frames (inclusive) are tracked (the background still
  // comes from the whole video); a range outside the video is an InputError
  // naming --frames.
  std::optional<std::pair<int, int>> frames;
  // Add the scatter the track shows about its own smooth path to the
  // detector's sigmas where they fall short of it (track_noise.h).
  bool scatter_sigmas = true;
  // Search only windows around the tracks' predictions once a track is
  // established (see above); false: every frame whole (--window off).
  bool window = true;
  // With `window`, the whole frame every this many frames.
  int full_scan_interval = 16;
  // TrackVideo keeps up to this much of the video's first frames (MiB) as
  // its first pass decodes them, so that its second pass need not decode
  // them again; 0: none (every frame decoded twice).
  double frame_cache_mb = 1024;
};

// One track the tracker followed (the object's or a distractor's), for
// reports.
struct TrackSummary {
  int id = 0;
  int first_frame = 0, last_frame = 0;
  int detections = 0;
  double score = 0.0;         // summed quality x motion, size and flight factors
  double mean_quality = 0.0;  // BlobCandidate::Quality
  double mean_radius_px = 0.0;
  double extent_px = 0.0;  // size of the box of its positions
  bool seeded = false;
  bool chosen = false;  // part of the object's track
};

class Tracker {
 public:
  Tracker(const TrackerOptions& options, cv::Size frame_size);

  // Looks for a tracked object near its predicted position when no candidate
  // matched it (BlobDetector::DetectNear): position, radius, colour.
  using Redetector = std::function<bool(const Eigen::Vector2d& uv, double radius_px,
                                        const cv::Vec3f& bgr, BlobCandidate* out)>;

  // Where to look in the next frame (time t; call once per frame, before
  // its Step): false for the whole frame, else `windows` (full resolution,
  // inside the image) around every live track's prediction.
  bool SearchWindows(double t, std::vector<cv::Rect>* windows);
  // Frames searched in windows so far.
  int windowed_frames() const { return windowed_frames_; }

  // Adds one frame's candidates. Confirmed tracks left without one ask
  // `redetect`, if given.
  void Step(int frame, double t, const std::vector<BlobCandidate>& candidates,
            const Redetector& redetect = {});

  // The object's track (all frames stepped so far). `video` and `fps` fill
  // the header.
  Track Result(const std::string& video, double fps) const;

  int frames() const { return static_cast<int>(frames_.size()); }
  // Tracks confirmed so far (the object's and the distractors').
  int confirmed_tracks() const;
  // Every confirmed track, best score first; `chosen` marks those Result()
  // made the object's track of.
  std::vector<TrackSummary> Summaries() const;

 private:
  struct Observation {
    int frame = 0;
    double t = 0.0;
    BlobCandidate candidate;
  };
  struct Hypothesis {
    int id = 0;
    std::vector<Observation> obs;
    ConstantAccelerationFilter filter;
    int misses = 0;
    bool confirmed = false;
    bool seeded = false;
    double area = 0.0;
    // Measurement variance [px^2] learnt from the innovations: real blobs
    // jitter by more than their centroid noise.
    double meas_var = 0.0;
    cv::Vec3f colour = cv::Vec3f(0, 0, 0);  // running mean of the core colour
  };
  struct FrameTime {
    int frame;
    double t;
  };

  double Score(const Hypothesis& h) const;
  // Confirmed, detected in the last frame and flying (see SearchWindows).
  bool Established(const Hypothesis& h) const;
  // The hypotheses that make the object's track, in time order.
  std::vector<const Hypothesis*> Chain() const;
  int FramePosition(int frame) const;  // index in frames_
  ConstantAccelerationFilter FilterOver(const std::vector<Observation>& obs, bool backwards) const;
  ConstantAccelerationFilter StartFilter(const Observation& a, const Observation& b) const;

  TrackerOptions options_;
  cv::Size size_;
  double q_ = 0.0, max_speed_ = 0.0, sigma_a0_ = 0.0;
  std::vector<FrameTime> frames_;
  std::vector<Hypothesis> active_, finished_;
  int next_id_ = 0;
  bool seed_found_ = false;
  int last_full_scan_ = -1;  // index in frames_ of the last whole-frame search
  int windowed_frames_ = 0;
};

// One frame of TrackVideo's second pass: the candidates (in the tracker's
// search windows when it gives some) and their association (Step, with
// BlobDetector::DetectNear to look again).
void DetectAndTrack(BlobDetector* detector, Tracker* tracker, const cv::Mat& image, int frame,
                    double t);

// Tracks the object through a whole video: a first pass samples frames for
// the median background, a second detects and tracks; then the track is
// split into arcs (arcs.h) and its sigmas made to cover its scatter
// (track_noise.h, unless options.scatter_sigmas is false). Throws InputError for a bad video and
// WorkError when no moving object was found. `summaries`, if given, receives Tracker::Summaries().
//
// A damaged video decodes fewer frames than its container declares, or
// with holes in its timestamps: Track::decode says what was decoded and
// Track::warnings says so in words (when fewer than the declared frames,
// by more than one and 1%, were decoded, or when a frame interval exceeds
// 1.75 times the median one).
// `noise`, if given, receives what the scatter term measured and added.
Track TrackVideo(VideoSource* source, const TrackerOptions& options,
                 const std::function<void(int, int)>& progress = {},
                 std::vector<TrackSummary>* summaries = nullptr, TrackNoise* noise = nullptr);

// Parses "x,y,w,h" (pixels) for --seed; throws InputError.
cv::Rect2d ParseSeedRegion(const std::string& text);

}  // namespace aerofit

#endif  // AEROFIT_VISION_TRACKER_H_
