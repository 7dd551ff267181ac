#include "aerofit/vision/tracker.h"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>

#include "aerofit/core/error.h"
#include "aerofit/vision/arcs.h"
#include "aerofit/vision/background_model.h"
#include "aerofit/vision/track_noise.h"
#include "huge_pages.h"

namespace aerofit {
namespace {

// Measurement noise used by the filter: the candidate's own sigma, at least
// this (compression and model error the centroid noise does not know).
constexpr double kMinFilterSigmaPx = 0.25;
// For gating only: this much variance [px^2] is added, so that a very
// confident filter still accepts the next detection of a tracked object.
constexpr double kGateFloorVar = 1.0;
// A new track's measurement standard deviation, as a fraction of its radius,
// until its innovations say better.
constexpr double kInitialJitter = 0.1;
// Candidates that may start a track: solid enough (BlobCandidate::Quality).
constexpr double kMinStartQuality = 0.25;
// Seven detections make a window of the free-flight test.
constexpr int kFlightWindow = 7;

// Whether a candidate is within reach of a track's prediction at all: a few
// object sizes, however uncertain the filter has become.
bool WithinReach(const Eigen::Vector2d& predicted, const BlobCandidate& c, double radius) {
  return (c.uv - predicted).norm() <= 3.0 * (2.0 * std::max(radius, c.radius_px) + 5.0);
}

// The RMS residual [px] of a least-squares parabola in time through the
// positions of observations [begin, end).
template <typename It>
double ParabolaResidual(It begin, It end) {
  const double t0 = begin->t;
  Eigen::MatrixXd A(end - begin, 3);
  Eigen::MatrixXd b(end - begin, 2);
  int i = 0;
  for (It o = begin; o != end; ++o, ++i) {
    const double t = o->t - t0;
    A.row(i) << 1.0, t, t * t;
    b.row(i) = o->candidate.uv.transpose();
  }
  const Eigen::MatrixXd x = A.colPivHouseholderQr().solve(b);
  return std::sqrt((A * x - b).squaredNorm() / i);
}

double SizeCost(double ratio) {
  const double l = std::log(ratio);
  return 4.0 * l * l;
}

bool SizeCompatible(double ratio) { return ratio > 1.0 / 3.0 && ratio < 3.0; }

// Variance [px^2] of a blob's moment ellipse along the unit direction u
// minus across it: (L^2 / 12 for a motion-blur streak of length L of a round
// object; plus the shape's own elongation for others.
double StreakVariance(const BlobCandidate& c, const Eigen::Vector2d& u) {
  const double l1 = 0.25 * c.major_px * c.major_px, l2 = 0.25 * c.minor_px * c.minor_px;
  const double ca = std::cos(c.angle), sa = std::sin(c.angle);
  const double along = u.x() * ca + u.y() * sa;
  const double c2 = along * along;
  return (l1 - l2) * (2.0 * c2 - 1.0);
}

// Extra standard deviation [px] per detection of a chain for motion that
// started or stopped within the exposure (a launch, a bounce, a catch,
// the end of a rendered flight): the centroid is the time average of the
// object's position over the exposure, which is the position at
// mid-exposure only when it moved all the time. The streak then is shorter
// than its neighbours' (interpolated from the detections before and after,
// extrapolated at the ends): a shortfall dL in length puts the centroid
// off by up to about dL / 4 (exactly that for an object at rest during the
// first half of the exposure). Shortfalls within max(1 px, 15%) of the
// streak are measurement noise (and a frisbee's changing attitude).
template <typename Obs>
std::vector<double> BlurShortfallSigma(const std::vector<Obs>& obs) {
  const int n = static_cast<int>(obs.size());
  std::vector<double> extra(n, 0.0);
  if (n < 3) return extra;
  auto consecutive = [&](int a, int b) { return obs[b].frame - obs[a].frame == b - a; };
  for (int i = 0; i < n; ++i) {
    // The direction of motion from the neighbours.
    const int lo = std::max(0, i - 1), hi = std::min(n - 1, i + 1);
    Eigen::Vector2d u = obs[hi].candidate.uv - obs[lo].candidate.uv;
    if (u.norm() < 1e-9) continue;
    u.normalize();
    double expected;
    if (i > 0 && i + 1 < n && consecutive(i - 1, i + 1)) {
      expected =
          0.5 * (StreakVariance(obs[i - 1].candidate, u) + StreakVariance(obs[i + 1].candidate, u));
    } else if (i + 2 < n && consecutive(i, i + 2)) {
      expected =
          2.0 * StreakVariance(obs[i + 1].candidate, u) - StreakVariance(obs[i + 2].candidate, u);
    } else if (i >= 2 && consecutive(i - 2, i)) {
      expected =
          2.0 * StreakVariance(obs[i - 1].candidate, u) - StreakVariance(obs[i - 2].candidate, u);
    } else {
      continue;
    }
    const double L_expected = std::sqrt(12.0 * std::max(expected, 0.0));
    const double L = std::sqrt(12.0 * std::max(StreakVariance(obs[i].candidate, u), 0.0));
    const double shortfall = L_expected - L - std::max(1.0, 0.15 * L_expected);
    if (shortfall > 0) extra[i] = 0.25 * shortfall;
  }
  return extra;
}

}  // namespace

Tracker::Tracker(const TrackerOptions& options, cv::Size frame_size)
    : options_(options), size_(frame_size) {
  const double h = frame_size.height;
  q_ = options.jerk_psd > 0 ? options.jerk_psd : 2e8 * (h / 720.0) * (h / 720.0);
  max_speed_ = options.max_speed_px_s > 0 ? options.max_speed_px_s : 2.5 * h;
  sigma_a0_ = options.initial_acceleration_sigma > 0 ? options.initial_acceleration_sigma : 4.0 * h;
  if (options_.detector.max_radius_px <= 0) {
    options_.detector.max_radius_px = 0.12 * std::min(frame_size.width, frame_size.height);
  }
}

int Tracker::confirmed_tracks() const {
  int n = 0;
  for (const Hypothesis& h : active_) n += h.confirmed;
  for (const Hypothesis& h : finished_) n += h.confirmed;
  return n;
}

ConstantAccelerationFilter Tracker::StartFilter(const Observation& a, const Observation& b) const {
  const double dt = b.t - a.t;
  const Eigen::Vector2d v = (b.candidate.uv - a.candidate.uv) / dt;
  const double sp = std::max(b.candidate.sigma_px, 0.5);
  const double sv = std::hypot(std::sqrt(2.0) * sp / std::abs(dt), 0.5 * sigma_a0_ * std::abs(dt));
  return ConstantAccelerationFilter(q_, b.t, b.candidate.uv, v, Eigen::Vector2d::Zero(),
                                    Eigen::Vector3d(sp, sv, sigma_a0_));
}

ConstantAccelerationFilter Tracker::FilterOver(const std::vector<Observation>& obs,
                                               bool backwards) const {
  std::vector<const Observation*> o;
  for (const Observation& x : obs) o.push_back(&x);
  if (backwards) std::reverse(o.begin(), o.end());
  CV_Assert(o.size() >= 2);
  ConstantAccelerationFilter f = StartFilter(*o[0], *o[1]);
  for (std::size_t i = 2; i < o.size(); ++i) {
    f.Predict(o[i]->t);
    f.Update(o[i]->candidate.uv, std::max(o[i]->candidate.sigma_px, kMinFilterSigmaPx));
  }
  return f;
}

void Tracker::Step(int frame, double t, const std::vector<BlobCandidate>& candidates,
                   const Redetector& redetect) {
  frames_.push_back({frame, t});
  for (Hypothesis& h : active_) {
    if (h.obs.size() >= 2) h.filter.Predict(t);
  }
  struct Pair {
    int tier;
    double cost;
    int h, c;
  };
  std::vector<Pair> pairs;
  for (int hi = 0; hi < static_cast<int>(active_.size()); ++hi) {
    const Hypothesis& h = active_[hi];
    const Observation& last = h.obs.back();
    const double dt = t - last.t;
    for (int ci = 0; ci < static_cast<int>(candidates.size()); ++ci) {
      const BlobCandidate& c = candidates[ci];
      if (c.touches_border) continue;
      const double ratio = c.area_px / h.area;
      if (!SizeCompatible(ratio)) continue;
      double cost = SizeCost(ratio) - 2.0 * std::log(c.Quality());
      if (h.obs.size() >= 2) {
        const double var = std::max(h.meas_var, c.sigma_px * c.sigma_px) + kGateFloorVar;
        const double d2 = h.filter.Distance2(c.uv, std::sqrt(var));
        if (d2 > options_.gate_chi2) continue;
        if (!WithinReach(h.filter.position(), c, last.candidate.radius_px)) continue;
        cost += d2;
      } else {
        const double reach = max_speed_ * dt + 2.0 * last.candidate.radius_px + 3.0;
        const double d = (c.uv - last.candidate.uv).norm();
        if (d > reach) continue;
        cost += 4.0 * (d / reach) * (d / reach) + 2.0;
      }
      pairs.push_back({h.confirmed ? 0 : 1, cost, hi, ci});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.tier != b.tier ? a.tier < b.tier : a.cost < b.cost;
  });
  std::vector<int> claimed_by(candidates.size(), -1);
  std::vector<bool> updated(active_.size(), false);
  auto absorb = [&](Hypothesis& h, const BlobCandidate& c) {
    Observation o{frame, t, c};
    if (h.obs.size() == 1) {
      h.filter = StartFilter(h.obs.back(), o);
    } else {
      // Learn the measurement variance from the innovation: E[nu^2] = P + R.
      const Eigen::Vector2d nu = c.uv - h.filter.position();
      const double e = 0.5 * (nu.squaredNorm() - h.filter.PositionVariance().sum());
      const double lo = c.sigma_px * c.sigma_px;
      const double hi = std::max(lo, 0.25 * c.radius_px * c.radius_px);
      h.meas_var = 0.7 * h.meas_var + 0.3 * std::clamp(e, lo, hi);
      h.filter.Update(c.uv, std::sqrt(std::max(h.meas_var, kMinFilterSigmaPx * kMinFilterSigmaPx)));
    }
    h.obs.push_back(o);
    h.area = 0.5 * (h.area + c.area_px);
    h.colour = 0.7f * h.colour + 0.3f * c.colour;
    h.misses = 0;
    if (static_cast<int>(h.obs.size()) >= options_.confirm_hits) {
      if (!h.confirmed && h.seeded) seed_found_ = true;
      h.confirmed = true;
    }
  };
  for (const Pair& p : pairs) {
    if (updated[p.h] || claimed_by[p.c] >= 0) continue;
    updated[p.h] = true;
    claimed_by[p.c] = p.h;
    absorb(active_[p.h], candidates[p.c]);
  }
  // Confirmed tracks without a candidate: look again where they should be
  // (the object may have merged with something it passes).
  if (redetect) {
    for (std::size_t i = 0; i < active_.size(); ++i) {
      Hypothesis& h = active_[i];
      if (updated[i] || !h.confirmed) continue;
      const double radius = std::sqrt(h.area / std::numbers::pi);
      BlobCandidate c;
      if (!redetect(h.filter.position(), radius, h.colour, &c)) continue;
      if (!SizeCompatible(c.area_px / h.area)) continue;
      const double var = std::max(h.meas_var, c.sigma_px * c.sigma_px) + kGateFloorVar;
      if (h.filter.Distance2(c.uv, std::sqrt(var)) > options_.gate_chi2) continue;
      updated[i] = true;
      absorb(h, c);
    }
  }
  // Misses: tentative tracks end at once, confirmed ones after max_missed.
  std::vector<Hypothesis> still;
  for (std::size_t i = 0; i < active_.size(); ++i) {
    Hypothesis& h = active_[i];
    if (!updated[i]) {
      if (!h.confirmed) continue;
      if (++h.misses > options_.max_missed) {
        finished_.push_back(std::move(h));
        continue;
      }
    }
    still.push_back(std::move(h));
  }
  active_ = std::move(still);
  // New tracks from unclaimed candidates, best first.
  std::vector<int> fresh;
  for (int ci = 0; ci < static_cast<int>(candidates.size()); ++ci) {
    const BlobCandidate& c = candidates[ci];
    if (claimed_by[ci] >= 0 || c.touches_border || c.Quality() < kMinStartQuality) continue;
    if (c.radius_px > options_.detector.max_radius_px) continue;
    const bool in_seed = options_.seed && options_.seed->contains(cv::Point2d(c.uv.x(), c.uv.y()));
    if (options_.seed && !seed_found_ && !in_seed) continue;
    fresh.push_back(ci);
  }
  std::sort(fresh.begin(), fresh.end(),
            [&](int a, int b) { return candidates[a].Quality() > candidates[b].Quality(); });
  for (int ci : fresh) {
    if (static_cast<int>(active_.size()) >= options_.max_hypotheses) break;
    const BlobCandidate& c = candidates[ci];
    Hypothesis h;
    h.id = next_id_++;
    h.obs.push_back({frame, t, c});
    h.area = c.area_px;
    h.colour = c.colour;
    h.meas_var = std::max(c.sigma_px * c.sigma_px, std::pow(kInitialJitter * c.radius_px, 2));
    h.seeded =
        options_.seed && !seed_found_ && options_.seed->contains(cv::Point2d(c.uv.x(), c.uv.y()));
    active_.push_back(std::move(h));
  }
}

bool Tracker::Established(const Hypothesis& h) const {
  const int n = static_cast<int>(h.obs.size());
  if (!h.confirmed || h.misses > 0 || n < kFlightWindow) return false;
  const auto begin = h.obs.end() - kFlightWindow;
  double r = 0.0;
  for (auto o = begin; o != h.obs.end(); ++o) r += o->candidate.radius_px / kFlightWindow;
  const int frames = FramePosition(h.obs.back().frame) - FramePosition(begin->frame);
  const double moved = (h.obs.back().candidate.uv - begin->candidate.uv).norm();
  return moved >= frames * (0.5 * r + 1.0) &&
         ParabolaResidual(begin, h.obs.end()) <= std::max(0.75, 0.08 * r);
}

bool Tracker::SearchWindows(double t, std::vector<cv::Rect>* windows) {
  windows->clear();
  const int next = static_cast<int>(frames_.size());
  auto whole = [&] {
    windows->clear();
    last_full_scan_ = next;
    return false;
  };
  if (!options_.window || last_full_scan_ < 0 ||
      next - last_full_scan_ >= options_.full_scan_interval) {
    return whole();
  }
  if (options_.seed && !seed_found_) return whole();
  if (std::none_of(active_.begin(), active_.end(),
                   [&](const Hypothesis& h) { return Established(h); })) {
    return whole();
  }
  const int s =
      options_.detector.scale > 0 ? options_.detector.scale : AutoDetectionScale(size_.width);
  const cv::Rect image(0, 0, size_.width, size_.height);
  double area = 0.0;
  for (const Hypothesis& h : active_) {
    const BlobCandidate& last = h.obs.back().candidate;
    const double r = std::sqrt(h.area / std::numbers::pi);
    Eigen::Vector2d p;
    double search;
    if (h.obs.size() >= 2) {
      ConstantAccelerationFilter f = h.filter;
      f.Predict(t);
      p = f.position();
      // Step's gate along the filter's least certain axis, and its reach
      // for a candidate up to 3x the track's area.
      const double var =
          f.PositionVariance().maxCoeff() + std::max(h.meas_var, 1.0) + kGateFloorVar;
      search = std::min(std::sqrt(options_.gate_chi2 * var),
                        3.0 * (2.0 * std::sqrt(3.0) * std::max(r, last.radius_px) + 5.0));
    } else {
      p = last.uv;
      search = max_speed_ * (t - h.obs.back().t) + 2.0 * last.radius_px + 3.0;
    }
    // The blob around its centroid, and the margin its fine region and
    // dilation take (blob_detector.cc).
    const double half = search + 1.8 * std::max({last.major_px, last.radius_px, r}) + 4.0 + 2.0 * s;
    if (!std::isfinite(half) || !p.allFinite()) return whole();
    const cv::Rect w = cv::Rect(static_cast<int>(std::floor(p.x() - half)),
                                static_cast<int>(std::floor(p.y() - half)),
                                static_cast<int>(std::ceil(2.0 * half)) + 1,
                                static_cast<int>(std::ceil(2.0 * half)) + 1) &
                       image;
    if (w.area() == 0) continue;
    area += w.area();
    windows->push_back(w);
  }
  // Windows over half the frame: the whole frame costs little more.
  if (windows->empty() || area > 0.5 * image.area()) return whole();
  ++windowed_frames_;
  return true;
}

double Tracker::Score(const Hypothesis& h) const {
  double q = 0.0, r = 0.0;
  Eigen::Vector2d lo = h.obs[0].candidate.uv, hi = lo;
  for (std::size_t i = 0; i < h.obs.size(); ++i) {
    const Observation& o = h.obs[i];
    q += o.candidate.Quality();
    r += o.candidate.radius_px;
    lo = lo.cwiseMin(o.candidate.uv);
    hi = hi.cwiseMax(o.candidate.uv);
  }
  r /= h.obs.size();
  // A thrown object moves by about its radius or more per frame, over a good
  // part of the image; drifting clouds, a person's head and noise do not.
  const double extent = (hi - lo).norm();
  const int frames =
      std::max(1, FramePosition(h.obs.back().frame) - FramePosition(h.obs.front().frame));
  const double fast = std::clamp(extent / frames / (0.5 * r + 1.0), 0.02, 1.0);
  const double far = std::clamp(extent / (0.1 * size_.height), 0.02, 1.0);
  // Size: inside the expected range if one was given; otherwise blobs under
  // 1% of the image height in radius are mostly noise.
  double big = 1.0;
  if (options_.expected_radius_px) {
    const auto [r_lo, r_hi] = *options_.expected_radius_px;
    big = r < r_lo ? std::clamp(r / r_lo, 0.05, 1.0)
                   : (r > r_hi ? std::clamp(r_hi / r, 0.05, 1.0) : 1.0);
  } else {
    big = std::clamp(r / (0.01 * size_.height), 0.1, 1.0);
  }
  // And it flies: the fraction of seven-detection windows a parabola fits
  // to within max(0.75 px, 8% of the radius). Bouncing, jittery tracks fit
  // worse.
  const int n = static_cast<int>(h.obs.size());
  const int w = std::min(n, kFlightWindow);
  int windows = 0, smooth = 0;
  for (int i = 0; i + w <= n; ++i) {
    ++windows;
    smooth +=
        ParabolaResidual(h.obs.begin() + i, h.obs.begin() + i + w) <= std::max(0.75, 0.08 * r);
  }
  const double flight = windows > 0 ? static_cast<double>(smooth) / windows : 0.0;
  return q * fast * far * big * (0.2 + 0.8 * flight);
}

std::vector<const Tracker::Hypothesis*> Tracker::Chain() const {
  std::vector<const Hypothesis*> pool;
  for (const Hypothesis& h : finished_) {
    if (h.confirmed) pool.push_back(&h);
  }
  for (const Hypothesis& h : active_) {
    if (h.confirmed) pool.push_back(&h);
  }
  const Hypothesis* best = nullptr;
  double best_score = 0.0;
  for (const Hypothesis* h : pool) {
    if (options_.seed && !h->seeded) continue;
    const double s = Score(*h);
    if (s > best_score) {
      best_score = s;
      best = h;
    }
  }
  if (!best) return {};
  // Tracks that continue the object's, before and after it: their first two
  // detections within the gate of its filter, after a gap of at most
  // max_missed frames, while the prediction is still sharp; or, after a
  // bounce, starting again where it was.
  std::deque<const Hypothesis*> chain{best};
  std::vector<Observation> obs = best->obs;
  const double gate = 2.0 * options_.gate_chi2;
  for (bool forward : {true, false}) {
    for (;;) {
      const ConstantAccelerationFilter base = FilterOver(obs, !forward);
      const Observation& edge = forward ? obs.back() : obs.front();
      const Hypothesis* next = nullptr;
      double next_cost = std::numeric_limits<double>::infinity();
      for (const Hypothesis* h : pool) {
        if (std::find(chain.begin(), chain.end(), h) != chain.end()) continue;
        const Observation& first = forward ? h->obs.front() : h->obs.back();
        const Observation& second = forward ? h->obs[1] : h->obs[h->obs.size() - 2];
        const int gap = forward ? FramePosition(first.frame) - FramePosition(edge.frame)
                                : FramePosition(edge.frame) - FramePosition(first.frame);
        if (gap < 1 || gap > options_.max_missed + 1) continue;
        const double ratio = first.candidate.area_px / edge.candidate.area_px;
        if (!SizeCompatible(ratio)) continue;
        // Continuing the motion: within the gate of the filter.
        ConstantAccelerationFilter f = base;
        f.Predict(first.t);
        double d1 = std::numeric_limits<double>::infinity(), d2 = d1;
        const double blur = 2.0 * edge.candidate.radius_px + 5.0;
        if (f.PositionVariance().maxCoeff() <= blur * blur) {
          const double var = std::max(h->meas_var, 1.0) + kGateFloorVar;
          d1 = f.Distance2(first.candidate.uv, std::sqrt(var));
          f.Update(first.candidate.uv, std::sqrt(var));
          f.Predict(second.t);
          d2 = f.Distance2(second.candidate.uv, std::sqrt(var));
        }
        if (d1 > gate || d2 > gate) {
          // Or a bounce: the velocity turns but the object, the same size
          // and colour, starts again where it was, within three frames.
          const double step = base.velocity().norm() * std::abs(first.t - edge.t);
          const double jump = (first.candidate.uv - edge.candidate.uv).norm();
          const cv::Vec3f dc = first.candidate.colour - edge.candidate.colour;
          const bool bounce = gap <= 3 && ratio > 0.6 && ratio < 1.0 / 0.6 &&
                              jump <= 1.5 * step + 2.0 * edge.candidate.radius_px &&
                              std::sqrt(dc.dot(dc)) < 40.0;
          if (!bounce) continue;
          d1 = d2 = gate;  // after any continuation of the motion
        }
        if (d1 + d2 < next_cost) {
          next_cost = d1 + d2;
          next = h;
        }
      }
      if (!next) break;
      if (forward) {
        chain.push_back(next);
        obs.insert(obs.end(), next->obs.begin(), next->obs.end());
      } else {
        chain.push_front(next);
        obs.insert(obs.begin(), next->obs.begin(), next->obs.end());
      }
    }
  }
  return std::vector<const Hypothesis*>(chain.begin(), chain.end());
}

int Tracker::FramePosition(int frame) const {
  // Frames are stepped in increasing order.
  auto it = std::lower_bound(frames_.begin(), frames_.end(), frame,
                             [](const FrameTime& a, int f) { return a.frame < f; });
  return static_cast<int>(it - frames_.begin());
}

Track Tracker::Result(const std::string& video, double fps) const {
  Track track;
  track.video = video;
  track.fps = fps;
  track.width = size_.width;
  track.height = size_.height;
  for (const FrameTime& f : frames_) {
    TrackFrame tf;
    tf.frame = f.frame;
    tf.t = f.t;
    track.frames.push_back(tf);
  }
  std::vector<Observation> chain;
  double meas_var = 0.0;
  for (const Hypothesis* h : Chain()) {
    chain.insert(chain.end(), h->obs.begin(), h->obs.end());
    meas_var = std::max(meas_var, h->meas_var);
  }
  const double sigma_filter = std::sqrt(std::max(meas_var, kMinFilterSigmaPx * kMinFilterSigmaPx));
  const std::vector<double> blur_sigma = BlurShortfallSigma(chain);
  // Detected frames, and the filter's prediction across short gaps (inside
  // the image).
  ConstantAccelerationFilter f;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const Observation& o = chain[i];
    const int pos = FramePosition(o.frame);
    TrackFrame& tf = track.frames[pos];
    tf.status = TrackStatus::kDetected;
    tf.uv = o.candidate.uv;
    tf.sigma_px = std::hypot(o.candidate.sigma_px, blur_sigma[i]);
    // The edge fit the detector left to the track (defer_edge_fit).
    BlobCandidate fitted = o.candidate;
    FitDeferredEdge(&fitted);
    if (fitted.edge_radius_px > 0) {
      tf.radius_px = fitted.edge_radius_px;
      tf.sigma_radius_px = fitted.sigma_edge_radius_px;
      tf.radius_axis_deg = fitted.edge_axis * 180.0 / std::numbers::pi;
    } else {
      // No edge fit (a blob found again near its prediction): the area's
      // radius, with an uncertainty that says so.
      tf.radius_px = o.candidate.radius_px;
      tf.sigma_radius_px = 0.5 + 0.1 * o.candidate.radius_px;
      tf.radius_axis_deg = 0.0;
    }
    if (i == 1) f = StartFilter(chain[0], chain[1]);
    if (i >= 2) {
      f.Predict(o.t);
      f.Update(o.candidate.uv, sigma_filter);
    }
    if (i == 0 || i + 1 >= chain.size()) continue;
    const int next_pos = FramePosition(chain[i + 1].frame);
    if (next_pos - pos - 1 > options_.max_missed) continue;
    ConstantAccelerationFilter g = f;
    for (int p = pos + 1; p < next_pos; ++p) {
      g.Predict(frames_[p].t);
      const Eigen::Vector2d uv = g.position();
      if (uv.x() < 0 || uv.y() < 0 || uv.x() > size_.width - 1 || uv.y() > size_.height - 1) {
        continue;
      }
      TrackFrame& gap = track.frames[p];
      gap.status = TrackStatus::kPredicted;
      gap.uv = uv;
      gap.sigma_px = std::sqrt(g.PositionVariance().maxCoeff() + meas_var);
    }
  }
  return track;
}

std::vector<TrackSummary> Tracker::Summaries() const {
  const std::vector<const Hypothesis*> chain = Chain();
  std::vector<TrackSummary> out;
  for (const std::vector<Hypothesis>* list : {&finished_, &active_}) {
    for (const Hypothesis& h : *list) {
      if (!h.confirmed) continue;
      TrackSummary s;
      s.id = h.id;
      s.first_frame = h.obs.front().frame;
      s.last_frame = h.obs.back().frame;
      s.detections = static_cast<int>(h.obs.size());
      s.score = Score(h);
      Eigen::Vector2d lo = h.obs[0].candidate.uv, hi = lo;
      for (const Observation& o : h.obs) {
        s.mean_quality += o.candidate.Quality() / h.obs.size();
        s.mean_radius_px += o.candidate.radius_px / h.obs.size();
        lo = lo.cwiseMin(o.candidate.uv);
        hi = hi.cwiseMax(o.candidate.uv);
      }
      s.extent_px = (hi - lo).norm();
      s.seeded = h.seeded;
      s.chosen = std::find(chain.begin(), chain.end(), &h) != chain.end();
      out.push_back(s);
    }
  }
  std::sort(out.begin(), out.end(),
            [](const TrackSummary& a, const TrackSummary& b) { return a.score > b.score; });
  return out;
}

namespace {

// The frames of a source from its first, decoded on a thread of their own
// into a queue of at most `capacity` frames, while the caller's thread
// takes them (Next) to detect and track: the decoding and the tracking of
// a video overlap. An exception of the source (InputError) is thrown by
// Next after the frames before it, where Read would have thrown it.
class DecodingThread {
 public:
  // From frame `first` on (the frames before it decoded, not converted:
  // VideoSource::Skip).
  DecodingThread(VideoSource* source, std::size_t capacity, int first = 0) : capacity_(capacity) {
    thread_ = std::thread([this, source, first] { Run(source, first); });
  }
  ~DecodingThread() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }
  DecodingThread(const DecodingThread&) = delete;
  DecodingThread& operator=(const DecodingThread&) = delete;

  // The next frame; false after the last one.
  bool Next(VideoFrame* frame) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return !queue_.empty() || done_; });
    if (queue_.empty()) {
      if (error_) std::rethrow_exception(error_);
      return false;
    }
    // The image of the frame before, whose buffer the decoding reuses.
    if (!frame->image.empty()) spare_.push_back(std::move(frame->image));
    *frame = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    changed_.notify_all();
    return true;
  }

 private:
  void Run(VideoSource* source, int first) {
    try {
      source->Rewind();
      VideoFrame frame;
      for (int i = 0; i < first && !stop_; ++i) {
        if (!source->Skip(&frame)) break;
      }
      while (source->Read(&frame)) {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return queue_.size() < capacity_ || stop_; });
        if (stop_) break;
        queue_.push_back(std::move(frame));
        frame = VideoFrame{};
        if (!spare_.empty()) {
          frame.image = std::move(spare_.back());
          spare_.pop_back();
        }
        lock.unlock();
        changed_.notify_all();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    changed_.notify_all();
  }

  const std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<VideoFrame> queue_;
  std::vector<cv::Mat> spare_;  // images the caller is done with
  bool done_ = false;
  std::atomic<bool> stop_ = false;  // also read while skipping, unlocked
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace

namespace {

// The frames kept for the median background, copied into one block of
// memory that asks for transparent huge pages (madvise; the system may
// refuse): a new 1280x720 frame is 675 pages, and their page faults cost
// more than decoding the frame. Slots are reused as samples are dropped.
class SampleStore {
 public:
  explicit SampleStore(std::size_t slots) : used_(slots, false) {}
  ~SampleStore() { Unmap(); }
  SampleStore(const SampleStore&) = delete;
  SampleStore& operator=(const SampleStore&) = delete;

  // A copy of `image` (all of one size and type); a plain clone when no
  // slot is free or the block could not be mapped.
  cv::Mat Copy(const cv::Mat& image) {
    const std::size_t frame_bytes = image.total() * image.elemSize();
    if (base_ == nullptr && !failed_) {
      frame_bytes_ = frame_bytes;
      bytes_ = frame_bytes * used_.size();
      base_ = static_cast<uchar*>(MapHugePages(bytes_));
      failed_ = base_ == nullptr;
    }
    const auto slot = std::find(used_.begin(), used_.end(), false);
    if (base_ == nullptr || frame_bytes != frame_bytes_ || slot == used_.end()) {
      return image.clone();
    }
    *slot = true;
    cv::Mat copy(image.rows, image.cols, image.type(),
                 base_ + (slot - used_.begin()) * frame_bytes_);
    image.copyTo(copy);
    return copy;
  }
  // Frees the block: no sample from Copy is used any more.
  void Unmap() {
    UnmapHugePages(base_, bytes_);
    base_ = nullptr;
    failed_ = true;
  }
  // `sample` (from Copy) is no longer used.
  void Release(const cv::Mat& sample) {
    if (base_ == nullptr || sample.data < base_ || sample.data >= base_ + bytes_) return;
    used_[(sample.data - base_) / frame_bytes_] = false;
  }

 private:
  std::vector<bool> used_;
  uchar* base_ = nullptr;
  std::size_t bytes_ = 0, frame_bytes_ = 0;
  bool failed_ = false;
};

// The video's first frames as pass 1 decodes them, for pass 2 (which then
// need not decode them again), in one block of memory that asks for
// transparent huge pages (as SampleStore) reserved for at most `bytes`;
// frames beyond it are not kept.
class FrameCache {
 public:
  explicit FrameCache(std::size_t bytes) : bytes_(bytes) {}
  ~FrameCache() { UnmapHugePages(base_, bytes_); }
  FrameCache(const FrameCache&) = delete;
  FrameCache& operator=(const FrameCache&) = delete;

  // Keeps a copy of `frame` (the next one of the video); false, and from
  // then on nothing is kept, when it does not fit.
  bool Add(const VideoFrame& frame) {
    if (full_) return false;
    const cv::Mat& image = frame.image;
    const std::size_t frame_bytes = image.total() * image.elemSize();
    if (base_ == nullptr && bytes_ >= frame_bytes) {
      base_ = static_cast<uchar*>(MapHugePages(bytes_));
    }
    if (base_ == nullptr || !image.isContinuous() || used_ + frame_bytes > bytes_ ||
        (!frames_.empty() &&
         (image.size() != frames_[0].image.size() || image.type() != frames_[0].image.type()))) {
      full_ = true;
      return false;
    }
    VideoFrame copy{frame.index, frame.t,
                    cv::Mat(image.rows, image.cols, image.type(), base_ + used_)};
    image.copyTo(copy.image);
    used_ += frame_bytes;
    frames_.push_back(std::move(copy));
    return true;
  }
  int size() const { return static_cast<int>(frames_.size()); }
  // Frame i (< size()): its image refers to the cache.
  const VideoFrame& operator[](int i) const { return frames_[i]; }

 private:
  std::size_t bytes_, used_ = 0;
  uchar* base_ = nullptr;
  bool full_ = false;
  std::vector<VideoFrame> frames_;
};

}  // namespace

Track TrackVideo(VideoSource* source, const TrackerOptions& options,
                 const std::function<void(int, int)>& progress,
                 std::vector<TrackSummary>* summaries, TrackNoise* noise) {
  // Pass 1: frames spread over the whole video for the median background;
  // the others only counted and timed (decoded, not converted: Skip).
  const int wanted = std::max(3, options.background_samples);
  std::vector<cv::Mat> samples;
  int step = std::max(1, source->frame_count_hint() / wanted);
  int n_frames = 0;
  VideoFrame frame;
  std::vector<double> times;
  SampleStore store(2 * wanted);
  FrameCache cache(static_cast<std::size_t>(std::max(0.0, options.frame_cache_mb)) << 20);
  bool caching = options.frame_cache_mb > 0;
  for (;;) {
    const bool sample = n_frames % step == 0;
    if (!(caching || sample ? source->Read(&frame) : source->Skip(&frame))) break;
    caching = caching && cache.Add(frame);
    times.push_back(frame.t);
    if (sample)
      samples.push_back(caching ? cache[cache.size() - 1].image : store.Copy(frame.image));
    if (static_cast<int>(samples.size()) >= 2 * wanted) {
      // More frames than the container said: keep every other one.
      std::vector<cv::Mat> half;
      for (std::size_t i = 0; i < samples.size(); i += 2) half.push_back(samples[i]);
      for (std::size_t i = 1; i < samples.size(); i += 2) store.Release(samples[i]);
      samples = std::move(half);
      step *= 2;
    }
    ++n_frames;
    if (progress) progress(n_frames, 2 * std::max(n_frames, source->frame_count_hint()));
  }
  if (n_frames == 0) throw InputError(source->path() + ": the video has no frames");
  if (options.frames && (options.frames->first >= n_frames || options.frames->second >= n_frames)) {
    throw InputError("--frames " + std::to_string(options.frames->first) + "-" +
                     std::to_string(options.frames->second) + ": " + source->path() + " has " +
                     std::to_string(n_frames) + " frames (0-" + std::to_string(n_frames - 1) + ")");
  }
  // What was decoded against what the container declares.
  TrackDecode decode;
  decode.declared_frames = source->frame_count_hint();
  decode.decoded_frames = n_frames;
  std::vector<std::string> warnings;
  {
    std::vector<double> dt;
    for (std::size_t i = 1; i < times.size(); ++i) dt.push_back(times[i] - times[i - 1]);
    if (!dt.empty()) {
      std::vector<double> sorted = dt;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      const double median = sorted[sorted.size() / 2];
      double largest = 0.0;
      for (double x : dt) {
        if (x > 1.75 * median) ++decode.timestamp_gaps;
        largest = std::max(largest, x);
      }
      if (decode.timestamp_gaps > 0) {
        std::ostringstream w;
        w << source->path() << ": " << decode.timestamp_gaps
          << " gap(s) in the frame timestamps (the largest " << largest * 1e3
          << " ms against a median interval of " << median * 1e3
          << " ms): frames are missing or were dropped";
        warnings.push_back(w.str());
      }
    }
    const int missing = decode.declared_frames - decode.decoded_frames;
    if (missing > std::max(1, decode.declared_frames / 100)) {
      warnings.push_back(source->path() + ": the container declares " +
                         std::to_string(decode.declared_frames) + " frames but only " +
                         std::to_string(decode.decoded_frames) +
                         " could be decoded: the file is damaged or truncated, and nothing is "
                         "known of the other " +
                         std::to_string(missing));
    }
  }
  // Pass 2: detect and track, the frames pass 1 kept, then the others
  // decoded on another thread (which starts while the median is computed).
  std::optional<DecodingThread> decoded;
  if (cache.size() < n_frames) decoded.emplace(source, 4, cache.size());
  const cv::Mat background = MedianImage(samples);
  samples.clear();
  store.Unmap();
  // Only the track's candidates need their edge radius (Tracker::Result).
  BlobDetectorOptions detector_options = options.detector;
  detector_options.defer_edge_fit = true;
  BlobDetector detector(detector_options, background);
  Tracker tracker(options, background.size());
  int k = 0;
  frame = VideoFrame{};
  for (;;) {
    if (k < cache.size()) {
      frame = cache[k];
    } else {
      if (k == cache.size()) frame = VideoFrame{};  // not an image of the cache
      if (!decoded || !decoded->Next(&frame)) break;
    }
    if (options.frames &&
        (frame.index < options.frames->first || frame.index > options.frames->second)) {
      ++k;
      continue;
    }
    DetectAndTrack(&detector, &tracker, frame.image, frame.index, frame.t);
    ++k;
    if (progress) progress(n_frames + k, 2 * n_frames);
  }
  Track track = tracker.Result(source->path(), source->fps());
  if (summaries) *summaries = tracker.Summaries();
  track.time_source = source->time_source();
  track.frames_range = options.frames;
  track.decode = decode;
  track.warnings = warnings;
  SplitArcs(&track);
  const TrackNoise measured = AddScatterToSigmas(&track, options.scatter_sigmas);
  if (noise) *noise = measured;
  if (track.CountStatus(TrackStatus::kDetected) == 0) {
    std::ostringstream msg;
    msg << source->path() << ": no moving object found in " << k << " frames";
    if (options.seed) msg << " (none started in the seed region)";
    msg << "; " << tracker.confirmed_tracks() << " candidate track(s) were too short or static";
    throw WorkError(msg.str());
  }
  return track;
}

void DetectAndTrack(BlobDetector* detector, Tracker* tracker, const cv::Mat& image, int frame,
                    double t) {
  std::vector<cv::Rect> windows;
  const std::vector<BlobCandidate> candidates = tracker->SearchWindows(t, &windows)
                                                    ? detector->Detect(image, windows)
                                                    : detector->Detect(image);
  tracker->Step(frame, t, candidates,
                [&](const Eigen::Vector2d& uv, double r, const cv::Vec3f& bgr, BlobCandidate* c) {
                  return detector->DetectNear(image, uv, r, bgr, c);
                });
}

cv::Rect2d ParseSeedRegion(const std::string& text) {
  std::stringstream in(text);
  double v[4];
  char comma;
  bool ok = static_cast<bool>(in >> v[0]);
  for (int i = 1; ok && i < 4; ++i) ok = (in >> comma) && comma == ',' && (in >> v[i]);
  std::string rest;
  if (!ok || (in >> rest) || !(v[2] > 0) || !(v[3] > 0) || !std::isfinite(v[0]) ||
      !std::isfinite(v[1]) || !std::isfinite(v[2]) || !std::isfinite(v[3])) {
    throw InputError("--seed '" + text + "': expected x,y,w,h in pixels (w, h > 0)");
  }
  return cv::Rect2d(v[0], v[1], v[2], v[3]);
}

}  // namespace aerofit
