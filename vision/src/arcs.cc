#include "aerofit/vision/arcs.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace aerofit {
namespace {

constexpr int kStartDetections = 5;
constexpr double kStraddleSigmas = 3.0;
constexpr double kBlurShortfallRatio = 3.0;
constexpr int kMaxRelease = 10;
constexpr int kLocalDetections = 6;
constexpr double kReleaseSigmas = 4.0;
constexpr double kReleaseFraction = 2.0;

// A parabola in time per image axis, fitted to detections, about time t0.
struct Parabola {
  double t0 = 0.0;
  Eigen::Matrix<double, 3, 2> c = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Matrix3d inv_normal = Eigen::Matrix3d::Identity();  // (A^T A)^-1
  double rms = 0.0;  // residual per axis, 0 without degrees of freedom

  Eigen::Vector2d At(double t) const {
    const double x = t - t0;
    return (Eigen::RowVector3d(1.0, x, x * x) * c).transpose();
  }
  // x^T (A^T A)^-1 x: the variance of the prediction at t in units of the
  // residual variance.
  double Leverage(double t) const {
    const double x = t - t0;
    const Eigen::Vector3d a(1.0, x, x * x);
    return a.dot(inv_normal * a);
  }
};

struct Detection {
  int pos;  // index in track->frames
  double t;
  Eigen::Vector2d uv;
  double sigma;
  double radius;
};

// Fits detections [begin, end) of `d`, leaving out `skip` (or -1).
Parabola Fit(const std::vector<Detection>& d, int begin, int end, int skip = -1) {
  Parabola p;
  p.t0 = d[end - 1].t;
  const int m = end - begin - (skip >= begin && skip < end ? 1 : 0);
  Eigen::MatrixXd A(m, 3), b(m, 2);
  int r = 0;
  for (int i = begin; i < end; ++i) {
    if (i == skip) continue;
    const double x = d[i].t - p.t0;
    A.row(r) << 1.0, x, x * x;
    b.row(r) = d[i].uv.transpose();
    ++r;
  }
  const Eigen::Matrix3d normal = A.transpose() * A;
  p.inv_normal = normal.inverse();
  p.c = p.inv_normal * (A.transpose() * b);
  if (m > 3) p.rms = std::sqrt((A * p.c - b).squaredNorm() / (2.0 * (m - 3)));
  return p;
}

// The standard deviation per axis of detection j against parabola p.
double PredictionSigma(const Parabola& p, const Detection& j) {
  const double s = std::max(j.sigma, p.rms);
  return s * std::sqrt(1.0 + p.Leverage(j.t));
}

struct Arc {
  int first = 0, last = 0;  // indices into the detections, inclusive
  bool broken = false;      // ended at a detection off its parabola
  int grown_from = 0;       // `first` before a release was trimmed off
  int grown_to = 0;         // `last` before a catch was trimmed off
};

}  // namespace

void SplitArcs(Track* track, const ArcOptions& o) {
  track->arcs.clear();
  std::vector<Detection> d;
  for (int i = 0; i < static_cast<int>(track->frames.size()); ++i) {
    TrackFrame& f = track->frames[i];
    f.arc = -1;
    f.contact = false;
    if (f.status != TrackStatus::kDetected) continue;
    d.push_back({i, f.t, f.uv, f.sigma_px, f.radius_px});
  }
  const int n = static_cast<int>(d.size());
  auto frame_of = [&](int i) { return track->frames[d[i].pos].frame; };
  auto gap_ok = [&](int a, int b) { return frame_of(b) - frame_of(a) <= o.max_gap_frames + 1; };
  auto tolerance = [&](const Parabola& p, const Detection& j, double sigmas) {
    return std::max({sigmas * PredictionSigma(p, j), o.min_break_px, o.min_break_radii * j.radius});
  };
  // The residual of detection j against the parabola through window w.
  auto off = [&](const Parabola& p, int j) { return (d[j].uv - p.At(d[j].t)).norm(); };

  std::vector<Arc> arcs;
  int i = 0;
  while (i + kStartDetections <= n) {
    // A start: five detections without long gaps a parabola fits.
    bool smooth = true;
    for (int k = i + 1; k < i + kStartDetections && smooth; ++k) smooth = gap_ok(k - 1, k);
    if (smooth) {
      const Parabola p = Fit(d, i, i + kStartDetections);
      for (int k = i; k < i + kStartDetections && smooth; ++k) {
        const double tol = std::max(
            {3.0 * std::max(d[k].sigma, 0.0), o.min_break_px, o.min_break_radii * d[k].radius});
        smooth = off(p, k) <= tol;
      }
    }
    if (!smooth) {
      ++i;
      continue;
    }
    Arc arc{i, i + kStartDetections - 1, false, i, 0};
    std::vector<int> outliers;
    int j = arc.last + 1;
    while (j < n) {
      if (!gap_ok(j - 1, j)) break;
      // The window: the arc's last detections, outliers left out.
      std::vector<Detection> w;
      for (int k = arc.last; k >= arc.first && static_cast<int>(w.size()) < o.window; --k) {
        if (std::find(outliers.begin(), outliers.end(), k) == outliers.end()) w.push_back(d[k]);
      }
      std::reverse(w.begin(), w.end());
      const Parabola p = Fit(w, 0, static_cast<int>(w.size()));
      if (off(p, j) <= tolerance(p, d[j], o.break_sigmas)) {
        arc.last = j++;
        continue;
      }
      // A single outlier, when the next detection continues the parabola.
      if (j + 1 < n && gap_ok(j, j + 1) &&
          off(p, j + 1) <= tolerance(p, d[j + 1], o.break_sigmas)) {
        outliers.push_back(j);
        arc.last = j + 1;
        j += 2;
        continue;
      }
      arc.broken = true;
      break;
    }
    // Outliers inside the arc belong to none of it.
    for (int k : outliers) d[k].pos = -1 - d[k].pos;
    arc.grown_to = arc.last;
    arcs.push_back(arc);
    i = arc.last + 1;
  }
  // A release and a catch: the hand pushes the ball smoothly up to the
  // moment it lets go (and takes it back as smoothly), so the arc may grow
  // across it. What tells the push from the flight is the acceleration: a
  // parabola through kLocalDetections detections at the arc's end, against
  // the arc's own parabola fitted to its middle (all but a quarter, at most
  // kMaxRelease detections, at either end). While they differ by more than
  // kReleaseSigmas of the difference's sigma and by more than
  // kReleaseFraction times the arc's acceleration, the end moves one
  // detection inwards; the detections it leaves are the hand's (contacts,
  // outside the arc). A hand that throws pushes with several g beyond
  // gravity; drag changes a ball's acceleration along one arc by at most
  // about its own size (a table-tennis ball slowing from 15 to 10 m/s: from
  // 3 g of drag to 1.2 g, against a mean of 1.6 g); a gentle toss, whose hand
  // moves with the ball at about g, cannot be told from drag and is not cut.
  std::vector<int> released;
  for (Arc& arc : arcs) {
    std::vector<Detection> members;
    std::vector<int> index;
    for (int k = arc.first; k <= arc.last; ++k) {
      if (d[k].pos < 0) continue;
      members.push_back(d[k]);
      index.push_back(k);
    }
    const int m = static_cast<int>(members.size());
    const int probe = std::min(kMaxRelease, m / 4);
    if (probe <= 0 || m - 2 * probe < kLocalDetections + 3) continue;
    std::vector<double> sigmas;
    for (const Detection& x : members) sigmas.push_back(x.sigma);
    std::nth_element(sigmas.begin(), sigmas.begin() + sigmas.size() / 2, sigmas.end());
    const double typical = sigmas[sigmas.size() / 2];
    const Parabola middle = Fit(members, probe, m - probe);
    // The acceleration is 2 c(2); its sigma per axis 2 sqrt(inv_normal(2, 2)) s.
    auto acceleration_sigma = [&](const Parabola& p) {
      return 2.0 * std::sqrt(p.inv_normal(2, 2)) * std::max(typical, p.rms);
    };
    const Eigen::Vector2d a_middle = 2.0 * middle.c.row(2).transpose();
    auto pushed = [&](int begin) {
      const Parabola local = Fit(members, begin, begin + kLocalDetections);
      const double diff = (2.0 * local.c.row(2).transpose() - a_middle).norm();
      const double sigma = std::hypot(acceleration_sigma(local), acceleration_sigma(middle));
      return diff > kReleaseSigmas * sigma && diff > kReleaseFraction * a_middle.norm();
    };
    int first = 0, last = m - 1;
    while (first < probe && pushed(first)) ++first;
    while (m - 1 - last < probe && pushed(last - kLocalDetections + 1)) --last;
    for (int k = 0; k < first; ++k) released.push_back(index[k]);
    for (int k = last + 1; k < m; ++k) released.push_back(index[k]);
    arc.first = index[first];
    arc.last = index[last];
    if (last < m - 1) arc.broken = true;  // a catch: the arc ends at a contact
  }
  // Arcs too short to be one are dropped.
  std::vector<Arc> kept;
  for (const Arc& a : arcs) {
    int m = 0;
    for (int k = a.first; k <= a.last; ++k) m += d[k].pos >= 0;
    if (m >= o.min_detections) kept.push_back(a);
  }
  auto pos_of = [&](int k) { return d[k].pos >= 0 ? d[k].pos : -1 - d[k].pos; };
  for (std::size_t a = 0; a < kept.size(); ++a) {
    const Arc& arc = kept[a];
    TrackArc ta;
    ta.index = static_cast<int>(a);
    ta.first_frame = frame_of(arc.first);
    ta.last_frame = frame_of(arc.last);
    ta.kind = "free";
    ta.ends = arc.broken ? "contact" : "clip";
    // Every frame from the first detection to the last, outliers excepted.
    for (int p = pos_of(arc.first); p <= pos_of(arc.last); ++p) track->frames[p].arc = ta.index;
    for (int k = arc.first; k <= arc.last; ++k) {
      if (d[k].pos < 0) track->frames[pos_of(k)].arc = -1;
    }
    track->arcs.push_back(ta);
  }
  for (Detection& x : d) x.pos = pos_of(static_cast<int>(&x - d.data()));
  for (int k : released) track->frames[d[k].pos].contact = true;
  // Contacts: the boundary detections of each break.
  auto window_fit = [&](const Arc& arc, bool at_end, int skip) {
    const int m = std::min(o.window + 1, arc.last - arc.first + 1);
    return at_end ? Fit(d, arc.last - m + 1, arc.last + 1, skip)
                  : Fit(d, arc.first, arc.first + m, skip);
  };
  // A boundary detection straddles the break when its arc's parabola,
  // fitted without it, does not predict it, or when the tracker gave it a
  // sigma several times its arc's (the blur-shortfall term, tracker.h: the
  // object started or stopped moving within the exposure).
  auto straddles = [&](const Arc& arc, bool at_end) {
    const int k = at_end ? arc.last : arc.first;
    std::vector<double> sigmas;
    for (int i = arc.first; i <= arc.last; ++i) sigmas.push_back(d[i].sigma);
    std::nth_element(sigmas.begin(), sigmas.begin() + sigmas.size() / 2, sigmas.end());
    const double typical = sigmas[sigmas.size() / 2];
    if (d[k].sigma > kBlurShortfallRatio * typical) return true;
    const Parabola p = window_fit(arc, at_end, k);
    Detection as_typical = d[k];
    as_typical.sigma = typical;
    return off(p, k) > tolerance(p, as_typical, kStraddleSigmas);
  };
  for (std::size_t a = 0; a < kept.size(); ++a) {
    const Arc& arc = kept[a];
    if (!arc.broken) continue;
    if (straddles(arc, true)) track->frames[d[arc.last].pos].contact = true;
    if (a + 1 >= kept.size() || kept[a + 1].grown_from != arc.grown_to + 1) continue;
    const Arc& next = kept[a + 1];
    if (straddles(next, false)) track->frames[d[next.first].pos].contact = true;
    // An impact: the two parabolas meet between the boundary detections.
    const Parabola pa = window_fit(arc, true, -1), pb = window_fit(next, false, -1);
    const double ta = d[arc.last].t, tb = d[next.first].t;
    double best = std::numeric_limits<double>::infinity(), t_meet = ta;
    for (int s = 0; s <= 40; ++s) {
      const double t = ta + (tb - ta) * s / 40.0;
      const double e = (pa.At(t) - pb.At(t)).norm();
      if (e < best) {
        best = e;
        t_meet = t;
      }
    }
    const double reach =
        std::max({0.5 * d[arc.last].radius, 4.0 * std::max(pa.rms, pb.rms), 2.0 * o.min_break_px});
    if (best <= reach) {
      track->arcs[a].ends = "impact";
      const int nearest = t_meet - ta <= tb - t_meet ? arc.last : next.first;
      track->frames[d[nearest].pos].contact = true;
    }
  }
}

}  // namespace aerofit
