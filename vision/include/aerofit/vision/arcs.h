// Splitting a track into free-flight arcs at impacts and contacts (a bounce,
// a rim, a hand), labelling each frame with its arc and flagging the
// detections that straddle a contact (track.h: TrackFrame::arc, contact;
// Track::arcs).
//
// An arc grows one detection at a time: a parabola in time fitted to its
// last `window` detections predicts the next one, which joins when within
//   max(break_sigmas x sigma_pred, min_break_px, min_break_radii x radius),
// sigma_pred the larger of the detection's sigma_px and the window's own
// residual RMS (real compressed footage scatters more than its sigmas say),
// grown by the extrapolation's leverage. A detection outside that while the
// next one is inside again is a single outlier (no arc). Otherwise the arc
// ends there. A new arc starts at the first five detections a parabola fits
// (so false detections after a contact start none); arcs of fewer than
// `min_detections` are dropped (their frames belong to no arc).
//
// How an arc ends: "impact" when the next arc starts with the next
// detection and the two parabolas meet between them (the position is
// continuous and the velocity jumps: a bounce); "contact" for any other
// break (the path leaves the parabola: a rim, a hand, a false detection);
// "clip" when the detections end or pause for more than max_gap_frames.
// At an impact the detection nearest the time the parabolas meet is
// flagged a contact (its exposure may hold the impact), and at every
// break each boundary detection its own arc's parabola (fitted without it)
// does not predict within 3 sigma_pred (with the arc's median sigma for the
// detection's), or whose sigma_px is over 3 times the arc's median (the
// tracker's blur-shortfall term: the motion changed within the exposure).
// A release or a catch (a hand's push, which the arc may grow across):
// while the acceleration of a parabola through six detections at an end of
// the arc differs from that of the arc's middle by more than 4 sigma and by
// more than twice its size, that end moves inwards (at most a quarter of the
// arc, ten detections); the detections left are flagged contacts. A throwing
// hand pushes with several g; drag changes a ball's acceleration along an
// arc by less than its size; a gentle toss is not told from drag.
#ifndef AEROFIT_VISION_ARCS_H_
#define AEROFIT_VISION_ARCS_H_

#include "aerofit/camera/track.h"

namespace aerofit {

struct ArcOptions {
  int window = 10;
  double break_sigmas = 6.0;
  double min_break_px = 1.5;
  double min_break_radii = 0.1;
  int min_detections = 5;
  int max_gap_frames = 6;
};

// Sets track->arcs and every frame's arc and contact (previous values are
// replaced).
void SplitArcs(Track* track, const ArcOptions& options = {});

}  // namespace aerofit

#endif  // AEROFIT_VISION_ARCS_H_
