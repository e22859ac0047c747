#pragma once
// The forward-mode scalars of the sensitivity hot path: Eigen's AutoDiffScalar (Eigen's
// unsupported AutoDiff module) with a fixed number of directions (Fwd: 20, FwdNarrow: 4).
//
// Why a second forward mode beside ADOL-C's traceless adtl::adouble: the traceless type keeps its
// number of directions in a global and its derivative arrays in a shared pool, so every
// operation allocates from the pool and loops over a run-time count. A fixed-size derivative
// vector lives inside the scalar and its loops are unrolled at compile time. Measured on the
// coach's sensitivity right-hand side (bench/bench_ad_modes.cpp, ad/forward-*): see
// docs/sensitivity.md, "Forward modes". ADOL-C stays the reference: the traceless full-AD and the
// taped modes (SensitivityMethod::FullAD, Tape) and the tests cross-check this one against them.
//
// More parameters than a width are differentiated in chunks of that many directions
// (direct_differentiation.cpp); fewer leave the remaining directions zero.
//
// Rules for model code (besides those of scalar.hpp): never bind a scalar expression to `auto`
// (AutoDiffScalar's expression templates would refer to destroyed temporaries); name the type.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>
#include <cmath>
#include <type_traits>

#include "engine/core/scalar.hpp"

namespace camber {

// Two widths: Fwd (20 directions) for the parameters of a design study and the state Jacobian,
// FwdNarrow (4) for runs with at most 4 parameters (a two-parameter optimisation would otherwise
// carry 18 zero directions through every operation).
inline constexpr int kForwardDirections = 20;
inline constexpr int kForwardDirectionsNarrow = 4;
template <int W>
using ForwardN = Eigen::AutoDiffScalar<Eigen::Matrix<double, W, 1>>;
using Fwd = ForwardN<kForwardDirections>;
using FwdNarrow = ForwardN<kForwardDirectionsNarrow>;

// Any AutoDiffScalar, expression types included.
template <class D>
double value(const Eigen::AutoDiffScalar<D>& x) { return x.value(); }

// Direction access shared by the forward-mode types (adtl::adouble, Fwd and FwdNarrow).
template <int W>
struct ForwardAD<ForwardN<W>> {
  static constexpr bool is = true;
  static constexpr bool fixed_width = true;
  static constexpr int directions() { return W; }
};
template <int W>
double derivative(const ForwardN<W>& x, int j) { return x.derivatives()(j); }
template <int W>
void setDerivative(ForwardN<W>& x, int j, double v) { x.derivatives()(j) = v; }

// Whether a scalar may carry derivatives that matter: a forward-mode value with a nonzero
// direction; a taped value always (the tape must record the dependence); a double never.
template <class S>
bool carriesDerivatives(const S& x) {
  if constexpr (std::is_same_v<S, double>) {
    (void)x;
    return false;
  } else if constexpr (ForwardAD<S>::is) {
    for (int j = 0; j < ForwardAD<S>::directions(); ++j)
      if (derivative(x, j) != 0.0) return true;
    return false;
  } else {
    (void)x;
    return true;
  }
}


}  // namespace camber

namespace Eigen {
// AutoDiffScalar has atan2 but not atan: d atan(x) = dx / (1 + x²); fabs for the code written
// with fabs for ADOL-C (Eigen names it abs). For any AutoDiffScalar, expression types included
// (they convert to either width, so non-template overloads would be ambiguous).
template <class D>
AutoDiffScalar<typename internal::remove_all<D>::type::PlainObject> atan(const AutoDiffScalar<D>& x) {
  using std::atan;
  using Plain = AutoDiffScalar<typename internal::remove_all<D>::type::PlainObject>;
  return Plain(atan(x.value()), x.derivatives() / (1.0 + x.value() * x.value()));
}
template <class D>
AutoDiffScalar<typename internal::remove_all<D>::type::PlainObject> fabs(const AutoDiffScalar<D>& x) {
  using Plain = AutoDiffScalar<typename internal::remove_all<D>::type::PlainObject>;
  return abs(Plain(x));
}

namespace numext {
// Eigen's triangular vector solves skip an entry whose value compares equal to zero; a zero
// value may carry nonzero derivatives (see adolc_eigen.hpp for the same on adtl::adouble).
template <>
EIGEN_STRONG_INLINE bool not_equal_strict(const camber::Fwd& x, const camber::Fwd& y) {
  return x.value() != y.value() || x.derivatives() != y.derivatives();
}
template <>
EIGEN_STRONG_INLINE bool not_equal_strict(const camber::FwdNarrow& x, const camber::FwdNarrow& y) {
  return x.value() != y.value() || x.derivatives() != y.derivatives();
}
}  // namespace numext
}  // namespace Eigen
