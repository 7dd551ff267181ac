#include "aerofit/fit/identifiability.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "aerofit/fit/fit_problem.h"
#include "arrow_normal_matrix.h"
#include "report_format.h"

namespace aerofit {

using report::Fmt;

namespace {

// The singular values (descending) and right singular vectors of the
// column-normalised Jacobian.
struct Spectrum {
  Eigen::VectorXd s;
  Eigen::MatrixXd V;
  double rank_tolerance = 1e-8;
};

Spectrum SpectrumOf(const ceres::CRSMatrix& crs, const Eigen::VectorXd& scale) {
  const int n = crs.num_cols;
  auto normalised = [&](int idx) {
    const double sc = scale[crs.cols[idx]];
    return sc > 0 ? crs.values[idx] / sc : 0.0;
  };
  Spectrum out;
  if (n <= kLargeProblem) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, n);
    for (int r = 0; r < crs.num_rows; ++r) {
      for (int idx = crs.rows[r]; idx < crs.rows[r + 1]; ++idx)
        J(r, crs.cols[idx]) = normalised(idx);
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
    out.s = svd.singularValues();
    out.V = svd.matrixV();
    return out;
  }
  std::vector<Eigen::Triplet<double>> triplets;
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int idx = crs.rows[r]; idx < crs.rows[r + 1]; ++idx) {
      triplets.emplace_back(r, crs.cols[idx], normalised(idx));
    }
  }
  Eigen::SparseMatrix<double> Js(crs.num_rows, n);
  Js.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::MatrixXd N = Eigen::MatrixXd(Js.transpose() * Js);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(N);
  // Ascending eigenvalues -> descending singular values.
  out.s = eig.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
  out.V = eig.eigenvectors().rowwise().reverse();
  out.rank_tolerance = 1e-7;
  return out;
}

std::string JoinWithAnd(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    s += (i ? (i + 1 == names.size() ? " and " : ", ") : "") + names[i];
  }
  return s;
}

}  // namespace

namespace {

// Column norms of J: the scale the analysis normalises by.
// The verdict from the rank, the extreme singular values and the null
// directions (columns of `null`, over all parameters).
Identifiability Verdict(const Eigen::VectorXd& scale, int rank, double smax, double smin,
                        const Eigen::MatrixXd& null, const std::vector<std::string>& names,
                        int observations) {
  Identifiability out;
  const int n = static_cast<int>(names.size());
  for (int c = 0; c < n; ++c) {
    if (scale[c] == 0.0) {
      out.no_effect.push_back(names[c]);
      out.unidentifiable.push_back(names[c] + " has no effect on any observation");
    }
  }
  out.rank = rank;
  out.condition = smin > 0 ? smax / smin : std::numeric_limits<double>::infinity();
  if (rank < n) {
    out.identifiable = false;
    for (int k = 0; k < null.cols(); ++k) {
      std::vector<std::string> involved;
      for (int c = 0; c < n; ++c) {
        if (std::abs(null(c, k)) > 0.1) involved.push_back(names[c]);
      }
      if (involved.size() > 1) {
        out.unidentifiable.push_back("the data cannot tell apart " + JoinWithAnd(involved) +
                                     ": a combination of them leaves every residual unchanged");
      } else if (involved.size() == 1) {
        out.unidentifiable.push_back(involved[0] + " is not determined by the data");
      }
    }
    out.unidentifiable.push_back("the problem has " + std::to_string(n) +
                                 " free parameters but only " + std::to_string(rank) +
                                 " independent directions are determined by the " +
                                 std::to_string(observations) + " observations");
  } else if (out.condition > 1e8) {
    out.warnings.push_back("the problem is poorly conditioned (condition number " +
                           Fmt(out.condition, 3) + "): standard errors may be unreliable");
  }
  return out;
}

// The arrow-shaped analysis of a large problem (the header): `group[c]` is
// -1 for a shared column, else the index of the flight block it belongs
// to. False when some row touches two flight blocks (not an arrow).
bool AnalyseByFlight(const ceres::CRSMatrix& crs, const std::vector<int>& group,
                     const std::vector<std::string>& names, int observations,
                     Identifiability* result) {
  const int n = crs.num_cols;
  ArrowNormalMatrix arrow;
  if (!BuildArrowNormalMatrix(crs, group, &arrow)) return false;
  const Eigen::VectorXd& scale = arrow.scale;
  const std::vector<int>& shared_cols = arrow.shared_cols;
  const std::vector<std::vector<int>>& flight_cols = arrow.flight_cols;
  const Eigen::MatrixXd& A = arrow.A;
  const std::vector<Eigen::MatrixXd>& D = arrow.D;
  const std::vector<Eigen::MatrixXd>& B = arrow.B;
  const int k = static_cast<int>(shared_cols.size());
  const int g_count = static_cast<int>(flight_cols.size());
  // Eigenvalues are squared singular values: the dense path's threshold,
  // 1e-7 on s, is 1e-14 on lambda, relative to the largest.
  std::vector<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>> eig(g_count);
  double lmax = k ? Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly)
                        .eigenvalues()
                        .maxCoeff()
                  : 0.0;
  for (int g = 0; g < g_count; ++g) {
    eig[g].compute(D[g]);
    if (D[g].size()) lmax = std::max(lmax, eig[g].eigenvalues().maxCoeff());
  }
  const double tol = 1e-14 * lmax;
  int rank = 0;
  double lmin = std::numeric_limits<double>::infinity();
  std::vector<Eigen::VectorXd> null_vectors;
  Eigen::MatrixXd S = A;
  std::vector<Eigen::MatrixXd> DpBt(g_count);  // D_g^+ B_g^T
  for (int g = 0; g < g_count; ++g) {
    const Eigen::VectorXd& l = eig[g].eigenvalues();
    const Eigen::MatrixXd& U = eig[g].eigenvectors();
    Eigen::VectorXd inv = Eigen::VectorXd::Zero(l.size());
    for (int i = 0; i < l.size(); ++i) {
      lmin = std::min(lmin, std::max(l[i], 0.0));
      if (l[i] > tol) {
        inv[i] = 1.0 / l[i];
        ++rank;
      } else {
        Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
        for (int j = 0; j < l.size(); ++j) v[flight_cols[g][j]] = U(j, i);
        null_vectors.push_back(v);
      }
    }
    DpBt[g] = U * inv.asDiagonal() * U.transpose() * B[g].transpose();
    S -= B[g] * DpBt[g];
  }
  if (k) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
    const Eigen::VectorXd& l = es.eigenvalues();
    for (int i = 0; i < k; ++i) {
      lmin = std::min(lmin, std::max(l[i], 0.0));
      if (l[i] > tol) {
        ++rank;
        continue;
      }
      // The whole direction: the shared part v and each flight's -D^+ B^T v.
      const Eigen::VectorXd v = es.eigenvectors().col(i);
      Eigen::VectorXd full = Eigen::VectorXd::Zero(n);
      for (int a = 0; a < k; ++a) full[shared_cols[a]] = v[a];
      for (int g = 0; g < g_count; ++g) {
        const Eigen::VectorXd w = -DpBt[g] * v;
        for (int j = 0; j < w.size(); ++j) full[flight_cols[g][j]] = w[j];
      }
      null_vectors.push_back(full.normalized());
    }
  }
  Eigen::MatrixXd null(n, null_vectors.size());
  for (std::size_t i = 0; i < null_vectors.size(); ++i) null.col(i) = null_vectors[i];
  // The extreme eigenvalues of N itself, for the condition number: the
  // largest by power iteration (N v = J^T J v, O(nnz) each), the smallest by
  // inverse iteration through the same elimination (N x = b: S x_s =
  // b_s - sum_g B_g D_g^-1 b_g, then each flight's x_g). The blocks' own
  // extreme eigenvalues bound them and start the iterations.
  auto multiply = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
    for (int r = 0; r < crs.num_rows; ++r) {
      double dot = 0.0;
      for (int i = crs.rows[r]; i < crs.rows[r + 1]; ++i) {
        if (scale[crs.cols[i]] > 0) dot += crs.values[i] / scale[crs.cols[i]] * v[crs.cols[i]];
      }
      for (int i = crs.rows[r]; i < crs.rows[r + 1]; ++i) {
        if (scale[crs.cols[i]] > 0) out[crs.cols[i]] += crs.values[i] / scale[crs.cols[i]] * dot;
      }
    }
    return out;
  };
  Eigen::VectorXd v = Eigen::VectorXd::Ones(n).normalized();
  double largest = lmax;
  for (int it = 0; it < 200; ++it) {
    const Eigen::VectorXd w = multiply(v);
    const double l = v.dot(w);
    v = w.normalized();
    if (std::abs(l - largest) < 1e-10 * l && it > 2) {
      largest = l;
      break;
    }
    largest = std::max(largest, l);
  }
  double smallest = 0.0;
  if (rank == n) {
    const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(S);
    auto solve = [&](const Eigen::VectorXd& b) {
      Eigen::VectorXd rhs_s(k);
      for (int a = 0; a < k; ++a) rhs_s[a] = b[shared_cols[a]];
      std::vector<Eigen::VectorXd> bg(g_count);
      for (int g = 0; g < g_count; ++g) {
        bg[g].resize(flight_cols[g].size());
        for (int j = 0; j < bg[g].size(); ++j) bg[g][j] = b[flight_cols[g][j]];
        rhs_s -= DpBt[g].transpose() * bg[g];
      }
      const Eigen::VectorXd xs = k ? Eigen::VectorXd(S_ldlt.solve(rhs_s)) : Eigen::VectorXd();
      Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
      for (int a = 0; a < k; ++a) x[shared_cols[a]] = xs[a];
      for (int g = 0; g < g_count; ++g) {
        const Eigen::MatrixXd& U = eig[g].eigenvectors();
        const Eigen::VectorXd dinv_b =
            U * eig[g].eigenvalues().cwiseInverse().asDiagonal() * U.transpose() * bg[g];
        const Eigen::VectorXd xg =
            dinv_b - (k ? Eigen::VectorXd(DpBt[g] * xs) : Eigen::VectorXd::Zero(bg[g].size()));
        for (int j = 0; j < xg.size(); ++j) x[flight_cols[g][j]] = xg[j];
      }
      return x;
    };
    Eigen::VectorXd u = Eigen::VectorXd::Ones(n).normalized();
    double mu = 0.0;  // the largest eigenvalue of N^-1
    for (int it = 0; it < 200; ++it) {
      const Eigen::VectorXd w = solve(u);
      const double m = u.dot(w);
      u = w.normalized();
      if (std::abs(m - mu) < 1e-10 * m && it > 2) {
        mu = m;
        break;
      }
      mu = m;
    }
    smallest = mu > 0 ? 1.0 / mu : lmin;
  }
  *result = Verdict(scale, rank, std::sqrt(largest), std::sqrt(std::max(0.0, smallest)), null,
                    names, observations);
  return true;
}

}  // namespace

Identifiability AnalyseJacobian(const ceres::CRSMatrix& crs, const std::vector<std::string>& names,
                                int observations) {
  const int n = crs.num_cols;
  const Eigen::VectorXd scale = ColumnNorms(crs);
  const Spectrum sp = SpectrumOf(crs, scale);
  const double smax = sp.s.size() ? sp.s[0] : 0.0;
  int rank = 0;
  for (int i = 0; i < sp.s.size(); ++i) {
    if (sp.s[i] > sp.rank_tolerance * smax) ++rank;
  }
  const double smin = sp.s.size() == n && n > 0 ? sp.s[n - 1] : 0.0;
  const int nulls = std::max(0, std::min<int>(n, sp.V.cols()) - rank);
  return Verdict(scale, rank, smax, smin, sp.V.block(0, rank, n, nulls), names, observations);
}

Identifiability AnalyseIdentifiability(ceres::Problem& problem, const std::vector<double*>& blocks,
                                       const std::vector<std::string>& names, int observations,
                                       const std::set<const double*>& shared) {
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  ceres::CRSMatrix crs;
  double cost = 0.0;
  problem.Evaluate(eo, &cost, nullptr, nullptr, &crs);
  if (crs.num_cols > kLargeProblem && !shared.empty()) {
    std::vector<int> group;
    int flight = 0;
    for (double* b : blocks) {
      const int size = problem.ParameterBlockTangentSize(b);
      const bool is_shared = shared.count(b) > 0;
      for (int i = 0; i < size; ++i) group.push_back(is_shared ? -1 : flight);
      if (!is_shared) ++flight;
    }
    Identifiability out;
    if (static_cast<int>(group.size()) == crs.num_cols &&
        AnalyseByFlight(crs, group, names, observations, &out)) {
      return out;
    }
  }
  return AnalyseJacobian(crs, names, observations);
}

}  // namespace aerofit
