#include "aerofit/vision/blob_detector.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "aerofit/vision/edge_radius.h"
#include "huge_pages.h"

namespace aerofit {

namespace {

// How far the fine region reaches beyond the coarse component [px]: the
// faint ends of a motion-blur streak (and the pointed tips of a disc seen
// edge-on) fall below the coarse threshold; cutting them off moves the
// centroid towards the blob's middle by up to a few tenths of a pixel.
constexpr int kRegionGrowPx = 2;
// Coverage estimates are clamped to [0, 1]. Unclamped estimates would be
// unbiased on rendered clips, but on real footage (where the compositing
// model often fails around the object) negative coverage breaks the blob's
// area and shape, and the tracker loses the ball (tests/vision/
// real_footage_test.cc).
constexpr double kMinAlpha = 0.0, kMaxAlpha = 1.0;
// The centroid's standard deviation per axis (BlobCandidate::sigma_px):
//   sigma^2 = kNoiseCorrelation var_noise + (kRimErrorPx / minor)^2 + floor^2.
// var_noise propagates the noise of every pixel through its coverage and
// the centroid (sum of var(alpha) (x - cx)^2 / area^2), with the noise level
// the object's own pixels show (see CoverPixel, CentroidSigma). Compression errors are not
// independent from pixel to pixel (chroma at half resolution, 8x8
// transforms): kNoiseCorrelation, the number of pixels that err together,
// was measured on rendered clips (2 s, 1280x720, noise 2, motion blur;
// MJPG .avi and mp4v .mp4) as the factor that makes the errors against the
// renderer's truth match the sigmas. The rim term is what the coverage
// model gets wrong at the object's edge (shading, a colour mixed with the
// background, perspective): the fewer pixels across the object (`minor`,
// the moment ellipse's semi-minor axis), the more of it is rim; 0.25 px over
// the semi-minor axis matches the frisbee seen edge-on (2-3 px thick:
// ~0.1 px) and the balls (5-12 px: 0.02-0.05 px) on those clips. The floor
// (BlobDetectorOptions::sigma_floor_px) is the rest: the image centroid of
// a sphere or disc is not quite the image of its centre (perspective).
constexpr double kNoiseCorrelation = 9.0;
constexpr double kRimErrorPx = 0.25;

// Compiled for AVX-512, AVX2 and baseline x86-64, the CPU's chosen at load
// time; the file is compiled without contraction into FMAs
// (-ffp-contract=off, vision/CMakeLists.txt), so each target computes the
// same doubles.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(AEROFIT_NO_TARGET_CLONES) && !defined(__SANITIZE_ADDRESS__)
#define AEROFIT_DETECT_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define AEROFIT_DETECT_CLONES
#endif

// GCC's and Clang's vector extension: 8 doubles, which each target splits
// into the vectors it has.
typedef double Lanes __attribute__((vector_size(64)));
constexpr int kLanes = sizeof(Lanes) / sizeof(double);

// The pixels UnmixChroma fits: their backgrounds b and differences D, one
// array per channel, padded with zeros to a multiple of kLanes; `use` is 1
// for a pixel whose background is not of the object's chroma.
struct UnmixPixels {
  int n = 0;
  std::vector<double> b[3], D[3], use;
  // n pixels, their arrays zero.
  void Resize(int pixels) {
    n = pixels;
    const std::size_t padded = (n + kLanes - 1) / kLanes * kLanes;
    for (int k = 0; k < 3; ++k) {
      b[k].assign(padded, 0.0);
      D[k].assign(padded, 0.0);
    }
    use.assign(padded, 0.0);
  }
};

// r[i] = use_i && |c x b_i| > 0 ? D_i . (c x b_i) / |c x b_i| : 0, kLanes
// pixels at a time: the operations of Eigen's Vector3d cross, dot and norm
// (products and differences per component, sums from the first component
// on), in the same order, so the same doubles.
AEROFIT_DETECT_CLONES
void PlaneResiduals(const UnmixPixels& px, const Eigen::Vector3d& c, double* r) {
  const double c0 = c[0], c1 = c[1], c2 = c[2];
  const Lanes zero = {};
  for (int i = 0; i < px.n; i += kLanes) {
    Lanes b0, b1, b2, D0, D1, D2, use;
    std::memcpy(&b0, px.b[0].data() + i, sizeof b0);
    std::memcpy(&b1, px.b[1].data() + i, sizeof b1);
    std::memcpy(&b2, px.b[2].data() + i, sizeof b2);
    std::memcpy(&D0, px.D[0].data() + i, sizeof D0);
    std::memcpy(&D1, px.D[1].data() + i, sizeof D1);
    std::memcpy(&D2, px.D[2].data() + i, sizeof D2);
    std::memcpy(&use, px.use.data() + i, sizeof use);
    const Lanes n0 = c1 * b2 - c2 * b1;
    const Lanes n1 = c2 * b0 - c0 * b2;
    const Lanes n2 = c0 * b1 - c1 * b0;
    const Lanes nn2 = n0 * n0 + n1 * n1 + n2 * n2;
    Lanes nn;
    for (int l = 0; l < kLanes; ++l) nn[l] = std::sqrt(nn2[l]);
    const Lanes q = (D0 * n0 + D1 * n1 + D2 * n2) / nn;
    const Lanes out = (use != zero) & (nn > zero) ? q : zero;
    std::memcpy(r + i, &out, sizeof(double) * std::min(kLanes, px.n - i));
  }
}

// See the call in ObjectChroma. Gauss-Newton over pixels with a clear difference
// (|D| >= min_d) whose background is not of the object's chroma.
void UnmixChroma(const cv::Mat& region, const cv::Mat& B, const cv::Mat& D, const cv::Mat& d,
                 float min_d, double min_perp, cv::Vec3f* chroma) {
  const Eigen::Vector3d c0 = Eigen::Vector3d((*chroma)[0], (*chroma)[1], (*chroma)[2]).normalized();
  const double min_perp2 = min_perp * min_perp;
  // Residuals at c0 + p1 e1 + p2 e2 (normalised); pixels are chosen at c0.
  // Counted first, then stored in place.
  int n = 0;
  for (int y = 0; y < region.rows; ++y) {
    const uchar* r = region.ptr<uchar>(y);
    const float* dp = d.ptr<float>(y);
    for (int x = 0; x < region.cols; ++x) n += r[x] && !(dp[x] < min_d);
  }
  if (n < 8) return;
  UnmixPixels px;
  px.Resize(n);
  int i = 0;
  for (int y = 0; y < region.rows; ++y) {
    const uchar* r = region.ptr<uchar>(y);
    const cv::Vec3b* bp = B.ptr<cv::Vec3b>(y);
    const cv::Vec3f* Dp = D.ptr<cv::Vec3f>(y);
    const float* dp = d.ptr<float>(y);
    for (int x = 0; x < region.cols; ++x) {
      if (!r[x] || dp[x] < min_d) continue;
      const Eigen::Vector3d b(bp[x][0], bp[x][1], bp[x][2]);
      for (int k = 0; k < 3; ++k) {
        px.b[k][i] = b[k];
        px.D[k][i] = Dp[x][k];
      }
      px.use[i] = c0.cross(b).squaredNorm() >= min_perp2 ? 1.0 : 0.0;
      ++i;
    }
  }
  // Two directions normal to c0.
  Eigen::Vector3d e1 = c0.unitOrthogonal();
  Eigen::Vector3d e2 = c0.cross(e1);
  auto residuals = [&](const Eigen::Vector2d& p, Eigen::VectorXd* r) {
    const Eigen::Vector3d c = (c0 + p[0] * e1 + p[1] * e2).normalized();
    r->resize(px.n);
    PlaneResiduals(px, c, r->data());
  };
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  Eigen::VectorXd r0, r1, r2;
  Eigen::MatrixX2d J(px.n, 2);
  constexpr double h = 1e-4;
  for (int iter = 0; iter < 4; ++iter) {
    residuals(p, &r0);
    residuals(p + Eigen::Vector2d(h, 0), &r1);
    residuals(p + Eigen::Vector2d(0, h), &r2);
    J.col(0) = (r1 - r0) / h;
    J.col(1) = (r2 - r0) / h;
    Eigen::Matrix2d JtJ = J.transpose() * J;
    // Damping: steps along a direction the data do not determine (less than
    // 1% of the best determined one) stay small.
    const double mu = 1e-2 * JtJ.trace() + 1e-12;
    JtJ.diagonal().array() += mu;
    const Eigen::Vector2d step = -JtJ.ldlt().solve(J.transpose() * r0 + mu * p);
    p += step;
    if (step.norm() < 1e-4) break;
  }
  const Eigen::Vector3d c = (c0 + p[0] * e1 + p[1] * e2).normalized();
  // Far from the core's colour: not the object's, or not converged.
  if (!(c.dot(c0) > 0.95)) return;
  *chroma = cv::Vec3f(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
}

// The fine region's box at full resolution: the coarse component's box,
// grown by kRegionGrowPx and one coarse pixel, clipped to the image.
cv::Rect FineBox(const cv::Rect& small_box, int s, const cv::Size& image_size) {
  const int margin = kRegionGrowPx + s;
  const cv::Rect image(0, 0, image_size.width, image_size.height);
  return cv::Rect(small_box.x * s - margin, small_box.y * s - margin,
                  small_box.width * s + 2 * margin, small_box.height * s + 2 * margin) &
         image;
}

// The region: this component's pixels (at full resolution), grown by
// kRegionGrowPx but not into other components.
cv::Mat ComponentRegion(const cv::Mat& labels, int label, const cv::Rect& box, int s) {
  cv::Mat region(box.size(), CV_8U), others(box.size(), CV_8U);
  for (int y = 0; y < box.height; ++y) {
    const int ys = std::min((box.y + y) / s, labels.rows - 1);
    const int* lab = labels.ptr<int>(ys);
    uchar* r = region.ptr<uchar>(y);
    uchar* o = others.ptr<uchar>(y);
    for (int x = 0; x < box.width; ++x) {
      const int l = lab[std::min((box.x + x) / s, labels.cols - 1)];
      r[x] = l == label ? 255 : 0;
      o[x] = (l != 0 && l != label) ? 255 : 0;
    }
  }
  cv::dilate(region, region,
             cv::getStructuringElement(cv::MORPH_RECT,
                                       cv::Size(2 * kRegionGrowPx + 1, 2 * kRegionGrowPx + 1)));
  region.setTo(0, others);
  return region;
}

// Per pixel, the difference from the background D = I - B and its norm d.
void BackgroundDifference(const cv::Mat& I, const cv::Mat& B, cv::Mat* D, cv::Mat* d) {
  D->create(I.size(), CV_32FC3);
  d->create(I.size(), CV_32F);
  for (int y = 0; y < I.rows; ++y) {
    const cv::Vec3b* ip = I.ptr<cv::Vec3b>(y);
    const cv::Vec3b* bp = B.ptr<cv::Vec3b>(y);
    cv::Vec3f* Dp = D->ptr<cv::Vec3f>(y);
    float* dp = d->ptr<float>(y);
    for (int x = 0; x < I.cols; ++x) {
      const cv::Vec3f v(static_cast<float>(ip[x][0]) - bp[x][0],
                        static_cast<float>(ip[x][1]) - bp[x][1],
                        static_cast<float>(ip[x][2]) - bp[x][2]);
      Dp[x] = v;
      dp[x] = std::sqrt(v.dot(v));
    }
  }
}

// The difference from which a region pixel is core (alpha = 1): 80% of the
// 90th percentile of the region's clear differences (above `threshold`), at
// least `threshold`. None with fewer than 3 clear pixels.
std::optional<float> CoreLevel(const cv::Mat& region, const cv::Mat& d, double threshold) {
  std::vector<float> strong;
  strong.reserve(region.total());
  for (int y = 0; y < region.rows; ++y) {
    const uchar* r = region.ptr<uchar>(y);
    const float* dp = d.ptr<float>(y);
    for (int x = 0; x < region.cols; ++x) {
      if (r[x] && dp[x] > threshold) strong.push_back(dp[x]);
    }
  }
  if (strong.size() < 3) return std::nullopt;
  const std::size_t k90 = strong.size() * 9 / 10;
  std::nth_element(strong.begin(), strong.begin() + k90, strong.end());
  return std::max(0.8f * strong[k90], static_cast<float>(threshold));
}

// The core pixels and, for every other pixel, the nearest core pixel's
// colour: the object colour O behind it.
struct BlobCore {
  cv::Mat not_core;               // CV_8U: 1 off the core, 0 on it
  cv::Mat nearest;                // label of the nearest core pixel
  std::vector<cv::Vec3f> colour;  // per label: that core pixel's BGR
  cv::Vec3f colour_sum = cv::Vec3f(0, 0, 0);
  std::vector<float> contrast;  // |I - B| of every core pixel
  int n = 0;                    // core pixels
};

// False when the region has no core pixel. The nearest core pixels
// (`nearest`, `colour`) are left to NearestCore: only some regions need them.
bool FindCore(const cv::Mat& region, const cv::Mat& d, const cv::Mat& I, float core_level,
              BlobCore* core) {
  core->not_core.create(region.size(), CV_8U);
  core->n = 0;
  for (int y = 0; y < region.rows; ++y) {
    const uchar* r = region.ptr<uchar>(y);
    const float* dp = d.ptr<float>(y);
    uchar* nc = core->not_core.ptr<uchar>(y);
    for (int x = 0; x < region.cols; ++x) {
      const bool is_core = r[x] && dp[x] >= core_level;
      nc[x] = is_core ? 0 : 1;
      core->n += is_core;
    }
  }
  if (core->n == 0) return false;
  core->colour_sum = cv::Vec3f(0, 0, 0);
  core->contrast.clear();
  core->contrast.reserve(core->n);
  for (int y = 0; y < region.rows; ++y) {
    const uchar* nc = core->not_core.ptr<uchar>(y);
    const cv::Vec3b* ip = I.ptr<cv::Vec3b>(y);
    const float* dp = d.ptr<float>(y);
    for (int x = 0; x < region.cols; ++x) {
      if (nc[x]) continue;
      core->colour_sum += cv::Vec3f(ip[x][0], ip[x][1], ip[x][2]);
      core->contrast.push_back(dp[x]);
    }
  }
  return true;
}

// For every pixel the nearest core pixel (a distance transform) and that
// pixel's colour.
void NearestCore(const cv::Mat& I, BlobCore* core) {
  cv::Mat dist;
  cv::distanceTransform(core->not_core, dist, core->nearest, cv::DIST_L2, cv::DIST_MASK_5,
                        cv::DIST_LABEL_PIXEL);
  double max_label = 0;
  cv::minMaxLoc(core->nearest, nullptr, &max_label);
  core->colour.assign(static_cast<std::size_t>(max_label) + 1, cv::Vec3f(0, 0, 0));
  for (int y = 0; y < core->not_core.rows; ++y) {
    const uchar* nc = core->not_core.ptr<uchar>(y);
    const int* lab = core->nearest.ptr<int>(y);
    const cv::Vec3b* ip = I.ptr<cv::Vec3b>(y);
    for (int x = 0; x < core->not_core.cols; ++x) {
      if (!nc[x]) core->colour[lab[x]] = cv::Vec3f(ip[x][0], ip[x][1], ip[x][2]);
    }
  }
}

// How a pixel's coverage is estimated (see CoverPixel).
struct CoverageModel {
  bool use_chroma = false;
  cv::Vec3f chroma = cv::Vec3f(0, 0, 0);  // the object's, unit; 0 if !use_chroma
  double sigma = 0.0;                     // the background's noise [grey levels]
  double min_perp2 = 0.0;                 // |B_perp|^2 from which the colour line is used
  double threshold = 0.0;                 // a clear difference |D|
};

// The object's chroma: the unit direction of its core colour, unmixed from
// the background's. Usable when the object is not black (and the
// background differs from it in chroma, checked per pixel).
void ObjectChroma(const BlobCore& core, const cv::Mat& region, const cv::Mat& B, const cv::Mat& D,
                  const cv::Mat& d, double min_perp, CoverageModel* model) {
  const double core_norm = std::sqrt(core.colour_sum.dot(core.colour_sum)) / core.n;
  model->use_chroma = core_norm > 20.0;
  model->chroma = model->use_chroma
                      ? core.colour_sum * static_cast<float>(1.0 / (core_norm * core.n))
                      : cv::Vec3f(0, 0, 0);
  // The core of a small or thin, motion-blurred object is rarely fully
  // covered: its mean colour is mixed with the background's, and a chroma
  // off by that mixture biases the coverage of every pixel whose background
  // differs from the average one (by up to 0.5 px for a frisbee seen
  // edge-on against clouds). Unmix it: every pixel's difference
  // D = alpha (s C - B) lies in the plane of C and its background B, so C
  // minimises sum_i (D_i . u_i)^2, u_i the unit normal of the plane of C and
  // B_i (the noise of D normal to it), by Gauss-Newton in the two directions
  // normal to C, damped towards the core's colour: a background of one
  // colour leaves a line of solutions, along which the core's is kept.
  if (model->use_chroma) {
    UnmixChroma(region, B, D, d, static_cast<float>(model->threshold), min_perp, &model->chroma);
  }
}

// One pixel's coverage.
struct PixelCoverage {
  double alpha = 1.0;
  // Before clamping, for the edge fit: clamped noise outside the rim would
  // add to the coverage there and push the edge out.
  double raw = 1.0;
  double var = 0.0;  // of alpha, from the background's noise
  // The noise normal to the plane of C and B, squared and over |B_perp|^2
  // (when `has_residual`).
  bool has_residual = false;
  double residual2 = 0.0;
};

// Whether CoverPixel uses the colour line for a pixel whose background's
// part perpendicular to the object's chroma has this |B_perp|^2 (else, off
// the core, the nearest core pixel's colour).
bool UsesColourLine(const CoverageModel& m, double bperp2) {
  return m.use_chroma && bperp2 >= m.min_perp2;
}

// |B_perp|^2 of a background colour, as CoverPixel computes it.
double PerpNorm2(const CoverageModel& m, const cv::Vec3b& b) {
  const cv::Vec3f Bf(b[0], b[1], b[2]);
  const cv::Vec3f Bperp = Bf - m.chroma * m.chroma.dot(Bf);
  return Bperp.dot(Bperp);
}

PixelCoverage CoverPixel(const CoverageModel& m, const cv::Vec3b& b, const cv::Vec3f& D, float d,
                         bool not_core, const cv::Vec3f& O) {
  PixelCoverage p;
  const double sigma = m.sigma, t = m.threshold;
  // Colour-line estimate: the object adds light along its colour C, so
  // only the loss of background changes the part of the pixel
  // perpendicular to C: alpha = -D . B_perp / |B_perp|^2, whatever the
  // object's shading.
  const cv::Vec3f Bf(b[0], b[1], b[2]);
  const cv::Vec3f Bperp = Bf - m.chroma * m.chroma.dot(Bf);
  const double bperp2 = Bperp.dot(Bperp);
  if (UsesColourLine(m, bperp2)) {
    p.raw = -static_cast<double>(D.dot(Bperp)) / bperp2;
    p.alpha = std::clamp(p.raw, kMinAlpha, kMaxAlpha);
    p.var = sigma * sigma / bperp2;
    if (d >= t) {
      // The part of D normal to the plane of C and B: no object or
      // background colour makes it, only noise (sensor, compression).
      const cv::Vec3f normal = m.chroma.cross(Bf);
      const double r = D.dot(normal);
      p.has_residual = true;
      p.residual2 = r * r / bperp2;
    }
  } else if (not_core) {
    // Object and background of one chroma: the two-colour model with the
    // nearest core pixel's colour as the object's.
    const cv::Vec3f OB(O[0] - b[0], O[1] - b[1], O[2] - b[2]);
    const double n2 = OB.dot(OB);
    if (n2 < 9.0 * t * t) {
      p.alpha = p.raw = d > t ? 1.0 : 0.0;
    } else {
      p.raw = static_cast<double>(D.dot(OB)) / n2;
      p.alpha = std::clamp(p.raw, kMinAlpha, kMaxAlpha);
      p.var = sigma * sigma / n2;
    }
  }
  return p;
}

// Sums over the region's pixels of their coverage.
struct CoverageMoments {
  // Alpha-weighted moments: area, centroid, ellipse.
  double A = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0, Syy = 0;
  // Moments of the pixels at least half covered, for the shape: a motion-blur
  // streak of a convex object is convex there, its alpha-weighted moments are
  // stretched by the blur ramps.
  double H0 = 0, Hx = 0, Hy = 0, Hxx = 0, Hxy = 0, Hyy = 0;
  // Noise of the centroid: sum over fractional pixels of var(alpha) x^2,
  // accumulated as moments about the origin and centred afterwards.
  double N0 = 0, Nx = 0, Ny = 0, Nxx = 0, Nyy = 0;
  // Noise seen on the object's own pixels (CoverPixel).
  double R2 = 0;
  int Rn = 0;
  // Every covered pixel, for the edge radius (edge_radius.h).
  std::vector<CoverageSample> coverage;

  void Add(const PixelCoverage& p, double px, double py) {
    if (p.has_residual) {
      R2 += p.residual2;
      ++Rn;
    }
    if (p.var > 0) {
      N0 += p.var;
      Nx += p.var * px;
      Ny += p.var * py;
      Nxx += p.var * px * px;
      Nyy += p.var * py * py;
    }
    coverage.push_back({Eigen::Vector2d(px, py), std::clamp(p.raw, -0.5, 1.5)});
    const double alpha = p.alpha;
    if (alpha == 0) return;
    if (alpha >= 0.5) {
      H0 += 1;
      Hx += px;
      Hy += py;
      Hxx += px * px;
      Hxy += px * py;
      Hyy += py * py;
    }
    A += alpha;
    Sx += alpha * px;
    Sy += alpha * py;
    Sxx += alpha * px * px;
    Sxy += alpha * px * py;
    Syy += alpha * py * py;
  }
};

// Whether some pixel of the region off the core has a background CoverPixel
// cannot use the colour line for, and so needs the nearest core pixel's colour.
bool NeedsNearestCore(const CoverageModel& model, const BlobCore& core, const cv::Mat& region,
                      const cv::Mat& B) {
  if (!model.use_chroma) return true;
  for (int y = 0; y < region.rows; ++y) {
    const uchar* r = region.ptr<uchar>(y);
    const uchar* nc = core.not_core.ptr<uchar>(y);
    const cv::Vec3b* bp = B.ptr<cv::Vec3b>(y);
    for (int x = 0; x < region.cols; ++x) {
      if (r[x] && nc[x] && !UsesColourLine(model, PerpNorm2(model, bp[x]))) return true;
    }
  }
  return false;
}

// `core.nearest` and `core.colour` are read only when NeedsNearestCore.
CoverageMoments CoverRegion(const CoverageModel& model, const BlobCore& core, const cv::Mat& region,
                            const cv::Mat& B, const cv::Mat& D, const cv::Mat& d,
                            const cv::Point& origin, bool nearest) {
  CoverageMoments m;
  m.coverage.reserve(region.total());
  for (int y = 0; y < region.rows; ++y) {
    const uchar* r = region.ptr<uchar>(y);
    const uchar* nc = core.not_core.ptr<uchar>(y);
    const int* lab = nearest ? core.nearest.ptr<int>(y) : nullptr;
    const cv::Vec3b* bp = B.ptr<cv::Vec3b>(y);
    const cv::Vec3f* Dp = D.ptr<cv::Vec3f>(y);
    const float* dp = d.ptr<float>(y);
    const double py = origin.y + y;
    for (int x = 0; x < region.cols; ++x) {
      if (!r[x]) continue;
      const cv::Vec3f O = nearest ? core.colour[lab[x]] : cv::Vec3f(0, 0, 0);
      m.Add(CoverPixel(model, bp[x], Dp[x], dp[x], nc[x], O), origin.x + x, py);
    }
  }
  return m;
}

// The moment ellipse of the alpha map.
struct MomentEllipse {
  double cx = 0, cy = 0;        // centroid [px]
  double radius = 0;            // sqrt(area / pi)
  double major = 0, minor = 0;  // semi-axes
  double angle = 0;             // of the major axis [rad]
  Eigen::Vector2d across;       // the minor axis, x >= 0 (then y >= 0)
};

MomentEllipse AlphaEllipse(const CoverageMoments& m) {
  MomentEllipse e;
  const double A = m.A;
  e.cx = m.Sx / A;
  e.cy = m.Sy / A;
  e.radius = std::sqrt(A / std::numbers::pi);
  Eigen::Matrix2d cov;
  cov(0, 0) = std::max(m.Sxx / A - e.cx * e.cx, 1.0 / 12.0);
  cov(1, 1) = std::max(m.Syy / A - e.cy * e.cy, 1.0 / 12.0);
  cov(0, 1) = cov(1, 0) = m.Sxy / A - e.cx * e.cy;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d l = eig.eigenvalues().cwiseMax(1.0 / 12.0);
  const Eigen::Vector2d axis = eig.eigenvectors().col(1);
  e.major = 2.0 * std::sqrt(l[1]);
  e.minor = 2.0 * std::sqrt(l[0]);
  e.angle = std::atan2(axis.y(), axis.x());
  e.across = eig.eigenvectors().col(0);
  if (e.across.x() < 0 || (e.across.x() == 0 && e.across.y() < 0)) e.across = -e.across;
  return e;
}

// `fill` from the pixels at least half covered: area over their moment
// ellipse's area (with a pixel's own variance, 1/12).
double HalfCoveredFill(const CoverageMoments& m) {
  const double H0 = m.H0;
  const double hx = m.Hx / H0, hy = m.Hy / H0;
  Eigen::Matrix2d hc;
  hc(0, 0) = m.Hxx / H0 - hx * hx + 1.0 / 12.0;
  hc(1, 1) = m.Hyy / H0 - hy * hy + 1.0 / 12.0;
  hc(0, 1) = hc(1, 0) = m.Hxy / H0 - hx * hy;
  const Eigen::Vector2d hl =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(hc).eigenvalues().cwiseMax(1.0 / 12.0);
  return H0 / (std::numbers::pi * 4.0 * std::sqrt(hl[0] * hl[1]));
}

// The centroid's sigma per axis (see kNoiseCorrelation). The noise: the
// background's sensor noise, or what the object's pixels show if that is
// more (compression errors concentrate on moving edges: 2-3 times the
// sensor noise for mp4v, about 1.3 times for MJPG).
double CentroidSigma(const CoverageMoments& m, const MomentEllipse& e, double sigma,
                     double sigma_floor_px) {
  const double A = m.A, cx = e.cx, cy = e.cy;
  const double noise_scale2 = m.Rn >= 10 ? std::max(1.0, m.R2 / m.Rn / (sigma * sigma)) : 1.0;
  const double var_u = noise_scale2 * (m.Nxx - 2 * cx * m.Nx + cx * cx * m.N0) / (A * A);
  const double var_v = noise_scale2 * (m.Nyy - 2 * cy * m.Ny + cy * cy * m.N0) / (A * A);
  const double rim = kRimErrorPx / std::max(e.minor, 0.5);
  return std::sqrt(kNoiseCorrelation * std::max({var_u, var_v, 0.0}) + rim * rim +
                   sigma_floor_px * sigma_floor_px);
}

// The median of `values` (reordered).
float Median(std::vector<float>* values) {
  std::nth_element(values->begin(), values->begin() + values->size() / 2, values->end());
  return (*values)[values->size() / 2];
}

// Whether `box` lies inside one of `windows` without reaching its edge
// where that edge is not the image's.
bool InsideAWindow(const cv::Rect& box, const std::vector<cv::Rect>& windows, cv::Size image) {
  for (const cv::Rect& w : windows) {
    const int x0 = w.x > 0 ? w.x + 1 : 0, y0 = w.y > 0 ? w.y + 1 : 0;
    const int x1 = w.x + w.width < image.width ? w.x + w.width - 1 : image.width;
    const int y1 = w.y + w.height < image.height ? w.y + w.height - 1 : image.height;
    if (box.x >= x0 && box.y >= y0 && box.x + box.width <= x1 && box.y + box.height <= y1) {
      return true;
    }
  }
  return false;
}

// The 8-connected components of `mask` (Grana's algorithm) into `labels`,
// and each one's box and area (rows from 1, as connectedComponentsWithStats
// gives them; row 0, the background, zero); returns their number with the
// background. connectedComponentsWithStats labels the same way, but it
// updates the background's statistics at every pixel of it too: five times
// this whole function's time on the detector's masks.
int Components(const cv::Mat& mask, cv::Mat* labels, cv::Mat* stats) {
  const int n = cv::connectedComponents(mask, *labels, 8, CV_32S, cv::CCL_GRANA);
  stats->create(n, cv::CC_STAT_MAX, CV_32S);
  stats->setTo(0);
  std::vector<int> x0(n, mask.cols), y0(n, mask.rows), x1(n, -1), y1(n, -1), area(n, 0);
  for (int y = 0; y < mask.rows; ++y) {
    const uchar* m = mask.ptr<uchar>(y);
    const int* l = labels->ptr<int>(y);
    int x = 0;
    while (x < mask.cols) {
      // Eight background pixels at a time.
      std::uint64_t word;
      if (x + 8 <= mask.cols && (std::memcpy(&word, m + x, 8), word == 0)) {
        x += 8;
        continue;
      }
      if (m[x]) {
        const int k = l[x];
        x0[k] = std::min(x0[k], x);
        x1[k] = std::max(x1[k], x);
        y0[k] = std::min(y0[k], y);
        y1[k] = y;
        ++area[k];
      }
      ++x;
    }
  }
  for (int k = 1; k < n; ++k) {
    int* st = stats->ptr<int>(k);
    st[cv::CC_STAT_LEFT] = x0[k];
    st[cv::CC_STAT_TOP] = y0[k];
    st[cv::CC_STAT_WIDTH] = x1[k] - x0[k] + 1;
    st[cv::CC_STAT_HEIGHT] = y1[k] - y0[k] + 1;
    st[cv::CC_STAT_AREA] = area[k];
  }
  return n;
}

}  // namespace

void FitDeferredEdge(BlobCandidate* c) {
  if (!c->deferred_edge) return;
  const EdgeRadius edge = FitEdgeProfile(c->deferred_edge->profile, c->deferred_edge->guess_px);
  if (edge.ok) {
    c->edge_radius_px = edge.radius_px;
    c->sigma_edge_radius_px = edge.sigma_px;
    c->edge_axis = c->deferred_edge->axis;
  }
  c->deferred_edge.reset();
}

int AutoDetectionScale(int width) { return width >= 1800 ? 3 : (width >= 1280 ? 2 : 1); }

double BlobCandidate::Quality() const {
  const double q_fill = std::clamp((fill - 0.45) / 0.4, 0.05, 1.0);
  const double elongation = minor_px > 0 ? major_px / minor_px : 100.0;
  // A frisbee seen edge-on is ten times longer than thick; edges of a
  // drifting scene are longer still.
  const double q_elong = elongation <= 15.0 ? 1.0 : std::exp(-(elongation - 15.0) / 5.0);
  return std::max(1e-3, q_fill * q_elong * colour_score);
}

BlobDetector::BlobDetector(const BlobDetectorOptions& options, const cv::Mat& background_bgr)
    : options_(options),
      background_(background_bgr,
                  options.scale > 0 ? options.scale : AutoDetectionScale(background_bgr.cols),
                  options.background_rate) {
  if (options_.max_radius_px <= 0) {
    options_.max_radius_px = 0.12 * std::min(background_bgr.cols, background_bgr.rows);
  }
  // The whole-image buffers of every frame in huge pages (huge_pages.h).
  for (cv::Mat* m : {&small_, &diff_, &gray_diff_, &mask_, &window_mask_, &labels_}) {
    m->allocator = HugePageAllocator();
  }
}

void BlobDetector::EstimateNoiseOnce(const cv::Mat& frame) {
  if (noise_known_) return;
  const int s = background_.scale();
  background_.EstimateNoise(frame);
  const double sigma = background_.noise_sigma();
  threshold_ = std::max(options_.min_threshold, 6.0 * sigma / s);
  full_threshold_ = std::max(0.6 * options_.min_threshold, 4.0 * sigma);
  noise_known_ = true;
}

std::vector<BlobCandidate> BlobDetector::Detect(const cv::Mat& frame) {
  CV_Assert(frame.type() == CV_8UC3 && frame.size() == background_.full().size());
  const int s = background_.scale();
  EstimateNoiseOnce(frame);
  Downsample(frame, s, &small_);
  cv::absdiff(small_, background_.small(), diff_);
  cv::cvtColor(diff_, gray_diff_, cv::COLOR_BGR2GRAY);
  cv::threshold(gray_diff_, mask_, threshold_, 255, cv::THRESH_BINARY);
  cv::dilate(mask_, mask_, cv::Mat());
  std::vector<BlobCandidate> out = Candidates(frame, {}, cv::Rect(0, 0, mask_.cols, mask_.rows));
  background_.Update(frame, small_, mask_);
  return out;
}

std::vector<BlobCandidate> BlobDetector::Detect(const cv::Mat& frame,
                                                const std::vector<cv::Rect>& windows) {
  CV_Assert(frame.type() == CV_8UC3 && frame.size() == background_.full().size());
  const int s = background_.scale();
  EstimateNoiseOnce(frame);
  const cv::Size small_size = background_.small().size();
  const cv::Rect small_image(0, 0, small_size.width, small_size.height);
  // The windows at detection scale (outward to whole detection pixels).
  std::vector<cv::Rect> small_windows;
  for (const cv::Rect& w : windows) {
    const int x0 = std::max(0, w.x / s), y0 = std::max(0, w.y / s);
    const int x1 = (w.x + w.width + s - 1) / s, y1 = (w.y + w.height + s - 1) / s;
    const cv::Rect r = cv::Rect(x0, y0, x1 - x0, y1 - y0) & small_image;
    if (r.area() > 0) small_windows.push_back(r);
  }
  // At scale 1 the frame itself (as Downsample does); otherwise a buffer of
  // the detector's own.
  if (s == 1) {
    small_ = frame;
  } else {
    small_.create(small_size, CV_8UC3);
  }
  diff_.create(small_size, CV_8UC3);
  gray_diff_.create(small_size, CV_8U);
  mask_.create(small_size, CV_8U);
  if (small_windows.empty()) return Detect(frame);
  // Everything below within the windows' bounding box.
  cv::Rect bound = small_windows[0];
  for (const cv::Rect& r : small_windows) bound |= r;
  // Each window as Detect makes it: a detection pixel depends only on its
  // own full-resolution block (area averages for scale 2, samples on the
  // block's pixels for scale 3), so a window's pixels are those of the
  // whole frame's (for a frame whose size is a multiple of the scale).
  window_mask_.create(bound.size(), CV_8U);
  window_mask_.setTo(0);
  for (const cv::Rect& r : small_windows) {
    cv::Mat small = small_(r);
    if (s > 1) {
      const cv::Rect full(r.x * s, r.y * s, r.width * s, r.height * s);
      cv::resize(frame(full), small, r.size(), 0, 0, s == 2 ? cv::INTER_AREA : cv::INTER_LINEAR);
    }
    cv::Mat diff = diff_(r), gray = gray_diff_(r), thr = window_mask_(r - bound.tl());
    cv::absdiff(small, background_.small()(r), diff);
    cv::cvtColor(diff, gray, cv::COLOR_BGR2GRAY);
    cv::threshold(gray, thr, threshold_, 255, cv::THRESH_BINARY);
  }
  // Dilated as a whole (outside the windows the mask is empty), then kept
  // to the windows: what a window's edge pixels would take from outside
  // is not known.
  cv::dilate(window_mask_, window_mask_, cv::Mat());
  mask_(bound).setTo(0);
  for (const cv::Rect& r : small_windows) window_mask_(r - bound.tl()).copyTo(mask_(r));
  std::vector<BlobCandidate> out = Candidates(frame, small_windows, bound);
  background_.Update(frame, small_, mask_, small_windows);
  return out;
}

std::vector<BlobCandidate> BlobDetector::Candidates(const cv::Mat& frame,
                                                    const std::vector<cv::Rect>& windows_small,
                                                    const cv::Rect& bound) {
  const int s = background_.scale();
  int n = 0;
  if (bound.size() == mask_.size()) {
    // Grana's algorithm: three times faster here than the default one.
    n = Components(mask_, &labels_, &stats_);
  } else {
    // In `bound` only, into the whole image's labels: zero for 4 pixels
    // around it (Refine reads the labels up to kRegionGrowPx + s full-
    // resolution pixels beyond a component), older labels further out.
    labels_.create(mask_.size(), CV_32S);
    const cv::Rect ring = cv::Rect(bound.x - 4, bound.y - 4, bound.width + 8, bound.height + 8) &
                          cv::Rect(0, 0, mask_.cols, mask_.rows);
    labels_(ring).setTo(0);
    cv::Mat labels = labels_(bound);
    n = Components(mask_(bound), &labels, &stats_);
    CV_Assert(labels.data == labels_(bound).data);
    for (int i = 1; i < n; ++i) {
      stats_.at<int>(i, cv::CC_STAT_LEFT) += bound.x;
      stats_.at<int>(i, cv::CC_STAT_TOP) += bound.y;
    }
  }
  // The largest components that could be an object, largest first.
  std::vector<int> order;
  const double max_extent = 2.5 * options_.max_radius_px / s;
  for (int i = 1; i < n; ++i) {
    const int w = stats_.at<int>(i, cv::CC_STAT_WIDTH);
    const int h = stats_.at<int>(i, cv::CC_STAT_HEIGHT);
    if (w > max_extent || h > max_extent) continue;
    order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return stats_.at<int>(a, cv::CC_STAT_AREA) > stats_.at<int>(b, cv::CC_STAT_AREA);
  });
  if (static_cast<int>(order.size()) > options_.max_candidates) {
    order.resize(options_.max_candidates);
  }
  // Each component refined on its own (Refine reads only), across
  // OpenCV's threads; the candidates in the same order whatever their number.
  std::vector<BlobCandidate> refined(order.size());
  std::vector<char> found(order.size(), 0);
  cv::parallel_for_(cv::Range(0, static_cast<int>(order.size())), [&](const cv::Range& range) {
    for (int j = range.start; j < range.end; ++j) {
      const int i = order[j];
      const cv::Rect box(stats_.at<int>(i, cv::CC_STAT_LEFT), stats_.at<int>(i, cv::CC_STAT_TOP),
                         stats_.at<int>(i, cv::CC_STAT_WIDTH),
                         stats_.at<int>(i, cv::CC_STAT_HEIGHT));
      found[j] = Refine(frame, labels_, i, box, &refined[j]) ? 1 : 0;
    }
  });
  std::vector<BlobCandidate> out;
  out.reserve(order.size());
  for (std::size_t j = 0; j < order.size(); ++j) {
    if (!found[j]) continue;
    out.push_back(refined[j]);
    // A component that reaches a window's edge (inside the image) may go on
    // beyond it: not all of it was seen.
    if (!windows_small.empty()) {
      const int i = order[j];
      const cv::Rect box(stats_.at<int>(i, cv::CC_STAT_LEFT), stats_.at<int>(i, cv::CC_STAT_TOP),
                         stats_.at<int>(i, cv::CC_STAT_WIDTH),
                         stats_.at<int>(i, cv::CC_STAT_HEIGHT));
      if (!InsideAWindow(box, windows_small, mask_.size())) out.back().touches_border = true;
    }
  }
  return out;
}

bool BlobDetector::DetectNear(const cv::Mat& frame, const Eigen::Vector2d& uv, double radius_px,
                              const cv::Vec3f& bgr, BlobCandidate* out) const {
  const double norm_c = std::sqrt(bgr.dot(bgr));
  if (!(norm_c > 20.0) || !(radius_px > 0)) return false;
  const cv::Vec3f chroma = bgr * static_cast<float>(1.0 / norm_c);
  const int reach = static_cast<int>(std::ceil(2.0 * radius_px + 6.0));
  const cv::Rect box =
      cv::Rect(static_cast<int>(std::floor(uv.x())) - reach,
               static_cast<int>(std::floor(uv.y())) - reach, 2 * reach + 1, 2 * reach + 1) &
      cv::Rect(0, 0, frame.cols, frame.rows);
  if (box.area() == 0) return false;
  const cv::Mat I = frame(box), B = background_.full()(box);
  const double cos_max = std::cos(10.0 * std::numbers::pi / 180.0);
  const double cos_rim = std::cos(15.0 * std::numbers::pi / 180.0);
  const double min_perp = std::max(8.0 * background_.noise_sigma(), 20.0);
  // A pixel is the object's when it is at least half covered: by the
  // colour-line coverage where the object is over the background, or by
  // chroma and brightness where it is over something else.
  cv::Mat mask(box.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < box.height; ++y) {
    const cv::Vec3b* ip = I.ptr<cv::Vec3b>(y);
    const cv::Vec3b* bp = B.ptr<cv::Vec3b>(y);
    uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < box.width; ++x) {
      const cv::Vec3f i(ip[x][0], ip[x][1], ip[x][2]);
      const cv::Vec3f Bf(bp[x][0], bp[x][1], bp[x][2]);
      const cv::Vec3f d = i - Bf;
      if (d.dot(d) < full_threshold_ * full_threshold_) continue;
      const double n = std::sqrt(i.dot(i));
      const bool looks_like =
          n >= 0.5 * norm_c && n <= 1.6 * norm_c && i.dot(chroma) >= cos_max * n;
      const cv::Vec3f Bperp = Bf - chroma * chroma.dot(Bf);
      const double b2 = Bperp.dot(Bperp);
      bool half_covered = false;
      if (b2 >= min_perp * min_perp) {
        const double alpha = -d.dot(Bperp) / b2;
        if (alpha >= 0.5 && alpha <= 1.3) {
          // What the object adds, alpha s C, must lie along its colour.
          const cv::Vec3f v = i - Bf * static_cast<float>(1.0 - std::min(alpha, 1.0));
          const double nv = std::sqrt(v.dot(v));
          half_covered = nv >= 0.3 * alpha * norm_c && v.dot(chroma) >= cos_rim * nv;
        }
      }
      if (looks_like || half_covered) m[x] = 255;
    }
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = -1;
  double best_d = 1e300;
  for (int i = 1; i < n; ++i) {
    const double d = std::hypot(centroids.at<double>(i, 0) + box.x - uv.x(),
                                centroids.at<double>(i, 1) + box.y - uv.y());
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  if (best < 0) return false;
  const double A = stats.at<int>(best, cv::CC_STAT_AREA);
  const double expected = std::numbers::pi * radius_px * radius_px;
  if (A < 0.4 * expected || A > 2.5 * expected || best_d > radius_px + 3.0) return false;
  double Sx = 0, Sy = 0, Sxx = 0, Syy = 0, Sxy = 0;
  for (int y = 0; y < box.height; ++y) {
    const int* lab = labels.ptr<int>(y);
    for (int x = 0; x < box.width; ++x) {
      if (lab[x] != best) continue;
      const double px = box.x + x, py = box.y + y;
      Sx += px;
      Sy += py;
      Sxx += px * px;
      Syy += py * py;
      Sxy += px * py;
    }
  }
  BlobCandidate& c = *out;
  c = BlobCandidate();
  c.uv = Eigen::Vector2d(Sx / A, Sy / A);
  c.area_px = A;
  c.radius_px = std::sqrt(A / std::numbers::pi);
  Eigen::Matrix2d cov;
  cov(0, 0) = std::max(Sxx / A - c.uv.x() * c.uv.x(), 1.0 / 12.0);
  cov(1, 1) = std::max(Syy / A - c.uv.y() * c.uv.y(), 1.0 / 12.0);
  cov(0, 1) = cov(1, 0) = Sxy / A - c.uv.x() * c.uv.y();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d l = eig.eigenvalues().cwiseMax(1.0 / 12.0);
  c.major_px = 2.0 * std::sqrt(l[1]);
  c.minor_px = 2.0 * std::sqrt(l[0]);
  c.fill = A / (std::numbers::pi * c.major_px * c.minor_px);
  // What covers the object's rim is unknown: a coarse measurement.
  c.sigma_px = std::max(0.5, 0.05 * c.radius_px);
  c.colour = bgr;
  c.colour_score = options_.colour ? options_.colour->Score(bgr) : 1.0;
  c.box = cv::Rect(static_cast<int>(c.uv.x() - c.major_px), static_cast<int>(c.uv.y() - c.major_px),
                   static_cast<int>(2 * c.major_px) + 1, static_cast<int>(2 * c.major_px) + 1);
  c.touches_border = false;
  return true;
}
bool BlobDetector::Refine(const cv::Mat& frame, const cv::Mat& labels, int label,
                          const cv::Rect& small_box, BlobCandidate* out) const {
  const int s = background_.scale();
  const cv::Rect box = FineBox(small_box, s, frame.size());
  if (box.area() == 0) return false;
  const cv::Mat region = ComponentRegion(labels, label, box, s);
  const cv::Mat I = frame(box), B = background_.full()(box);
  cv::Mat D, d;
  BackgroundDifference(I, B, &D, &d);
  const std::optional<float> core_level = CoreLevel(region, d, full_threshold_);
  if (!core_level) return false;
  BlobCore core;
  if (!FindCore(region, d, I, *core_level, &core)) return false;

  CoverageModel model;
  model.sigma = std::max(background_.noise_sigma(), 0.5);
  model.threshold = full_threshold_;
  const double min_perp = std::max(8.0 * model.sigma, 20.0);
  model.min_perp2 = min_perp * min_perp;
  ObjectChroma(core, region, B, D, d, min_perp, &model);
  const bool nearest = NeedsNearestCore(model, core, region, B);
  if (nearest) NearestCore(I, &core);
  CoverageMoments m = CoverRegion(model, core, region, B, D, d, box.tl(), nearest);
  if (m.A <= 0) return false;
  const MomentEllipse e = AlphaEllipse(m);
  if (e.radius < options_.min_radius_px) return false;

  BlobCandidate& c = *out;
  c.uv = Eigen::Vector2d(e.cx, e.cy);
  c.area_px = m.A;
  c.radius_px = e.radius;
  c.major_px = e.major;
  c.minor_px = e.minor;
  c.angle = e.angle;
  c.fill = m.H0 >= 20 ? HalfCoveredFill(m) : m.A / (std::numbers::pi * c.major_px * c.minor_px);
  // The radius across the motion (the minor axis), from the edge; or its
  // profile alone, for a fit later (FitDeferredEdge: only the track's).
  if (options_.defer_edge_fit) {
    c.edge_radius_px = c.sigma_edge_radius_px = c.edge_axis = 0.0;
    c.deferred_edge.reset();
    if (m.coverage.size() >= 9 && c.minor_px > 0.5) {
      auto deferred = std::make_shared<DeferredEdgeFit>();
      deferred->profile = BinEdgeProfile(m.coverage, c.uv, e.across);
      deferred->guess_px = c.minor_px;
      deferred->axis = std::atan2(e.across.y(), e.across.x());
      if (deferred->profile.b.size() > 0) c.deferred_edge = std::move(deferred);
    }
  } else {
    const EdgeRadius edge = FitEdgeRadius(m.coverage, c.uv, e.across, c.minor_px);
    if (edge.ok) {
      c.edge_radius_px = edge.radius_px;
      c.sigma_edge_radius_px = edge.sigma_px;
      c.edge_axis = std::atan2(e.across.y(), e.across.x());
    }
  }
  c.sigma_px = CentroidSigma(m, e, model.sigma, options_.sigma_floor_px);
  c.colour = core.colour_sum * (1.0f / static_cast<float>(core.n));
  c.contrast = Median(&core.contrast);
  c.colour_score = options_.colour ? options_.colour->Score(c.colour) : 1.0;
  c.box = box;
  // A box clipped by the image edge by less than the margin still reaches it.
  c.touches_border = box.x <= 0 || box.y <= 0 || box.x + box.width >= frame.cols ||
                     box.y + box.height >= frame.rows;
  return true;
}

}  // namespace aerofit
