// The element sums with derivatives (docs/MODEL_NOTES.md, "Jets through the
// element loop"): their hand-derived Jacobian in double
// (element_jacobian.cc), the cell-average weight's own derivative
// (lift_weight_jacobian.cc), and ElementSumsFor, which runs the element loop
// for any scalar and gives a Jet its derivatives by the chain rule through
// that Jacobian.
#ifndef AEROFIT_CORE_ELEMENT_JACOBIAN_H_
#define AEROFIT_CORE_ELEMENT_JACOBIAN_H_

#include <Eigen/Core>
#include <concepts>
#include <type_traits>
#include <utility>

#include "aerofit/core/coefficients.h"
#include "aerofit/core/element_loops.h"
#include "aerofit/core/element_mesh.h"
#include "aerofit/core/scalar.h"

namespace aerofit {

// The same sums in double together with their Jacobian with respect to the
// inputs: rows drag_u, drag_cu, lift_n, lift_cn (3 each); columns U, w (3
// each). The Jacobian comes from hand-derived per-element derivatives
// (docs/MODEL_NOTES.md, "Jets through the element loop"), so its cost does
// not grow with the number of derivatives a Jet carries. It holds each
// cell's lift weight (its sign, or its cell-average weight) constant; the
// weight's own derivative is AccumulateLiftWeightJacobian's, which this
// also gives in `weight_jacobian` (if not null, with the cell-average
// sign) from the same pass over the cells.
using ElementJacobian = Eigen::Matrix<double, 12, 6>;
using LiftWeightJacobian = Eigen::Matrix<double, 6, 9>;
void AccumulateElementsJacobian(const ElementMesh& mesh, const Vec3<double>& U,
                                const Vec3<double>& w, const Vec3<double>& up, bool with_lift,
                                LiftSign lift_sign, ElementSums<double>* sums,
                                ElementJacobian* jacobian,
                                LiftWeightJacobian* weight_jacobian = nullptr);

// The derivative of the cell-average weights (LiftSign::kCellAverage): for
// each prism cell within the band |n_up| < D of its flip line
// (LiftStraddleWidth2) the lift is r G, G = A |u|^2 n/|n|, with the weight
// r = x (3 - x^2)/2, x = n_up/D, and this adds G dr^T (and c x G dr^T).
// Rows lift_n, lift_cn (3 each); columns U, w, up (3 each): the weight
// depends on the orientation through up as well (docs/MODEL_NOTES.md, "A
// cell on the flip line"). Few cells are in the band; one cheap vectorised
// pass over all finds them.
void AccumulateLiftWeightJacobian(const ElementMesh& mesh, const Vec3<double>& U,
                                  const Vec3<double>& w, const Vec3<double>& up,
                                  LiftWeightJacobian* jacobian);

// A ceres::Jet-like scalar over double: value `a`, derivative vector `v`.
template <typename T>
concept FirstOrderJet = requires(const T& x) {
  { x.a } -> std::convertible_to<double>;
  x.v;
}
&&std::is_same_v<std::remove_cvref_t<decltype(std::declval<T>().a)>, double>;

// Sums for any scalar. Jets take the fast path: values and the 12x6
// Jacobian in double, then the chain rule onto the Jets' derivative parts
// (exactly the derivative the generic loop would give; tested).
template <typename T>
inline void ElementSumsFor(const ElementMesh& mesh, const Vec3<T>& U, const Vec3<T>& w,
                           const Vec3<T>& up, ElementSums<T>* sums,
                           LiftSign lift_sign = LiftSign::kCellAverage) {
  const bool with_lift = mesh.family == ElementFamily::kPrism;
  const bool weights_vary = with_lift && lift_sign == LiftSign::kCellAverage;
  if constexpr (std::is_same_v<T, double>) {
    AccumulateElementsDouble(mesh, U, w, up, with_lift, lift_sign, sums);
  } else if constexpr (FirstOrderJet<T>) {
    using Derivative = std::remove_cvref_t<decltype(std::declval<T>().v)>;
    constexpr int N = Derivative::RowsAtCompileTime;
    const Vec3<double> Ud = ValueOf(U), wd = ValueOf(w), upd = ValueOf(up);
    ElementSums<double> sd;
    ElementJacobian J;
    LiftWeightJacobian F;
    AccumulateElementsJacobian(mesh, Ud, wd, upd, with_lift, lift_sign, &sd, &J,
                               weights_vary ? &F : nullptr);
    Eigen::Matrix<double, 6, N> din(6, U[0].v.size());
    for (int i = 0; i < 3; ++i) {
      din.row(i) = U[i].v.transpose();
      din.row(3 + i) = w[i].v.transpose();
    }
    Eigen::Matrix<double, 12, N> dout = J * din;
    if (weights_vary) {
      Eigen::Matrix<double, 9, N> din9(9, U[0].v.size());
      din9.template topRows<6>() = din;
      for (int i = 0; i < 3; ++i) din9.row(6 + i) = up[i].v.transpose();
      dout.template bottomRows<6>() += F * din9;
    }
    Vec3<T>* outs[4] = {&sums->drag_u, &sums->drag_cu, &sums->lift_n, &sums->lift_cn};
    const Vec3<double>* vals[4] = {&sd.drag_u, &sd.drag_cu, &sd.lift_n, &sd.lift_cn};
    for (int k = 0; k < 4; ++k) {
      for (int i = 0; i < 3; ++i) {
        T x;
        x.a = (*vals[k])[i];
        x.v = dout.row(3 * k + i).transpose();
        (*outs[k])[i] += x;
      }
    }
  } else {
    AccumulateElements(mesh, U, w, up, with_lift, sums, lift_sign);
  }
}

}  // namespace aerofit

#endif  // AEROFIT_CORE_ELEMENT_JACOBIAN_H_
