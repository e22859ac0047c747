#pragma once
// Eigen support for ADOL-C's scalar types.
//
// Eigen ships NumTraits for the traceless adtl::adouble (unsupported/Eigen/AdolcForward, which
// also defines the abs/conj/real helpers Eigen's decompositions call). For the taping type
// ::adouble we provide the same here. Include this header (not the ADOL-C headers directly)
// from any code that puts an ADOL-C scalar into an Eigen matrix.
#include <adolc/adouble.h>
#include <adolc/adtl.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace adtl {
inline const adouble& conj(const adouble& x) { return x; }
inline const adouble& real(const adouble& x) { return x; }
inline adouble imag(const adouble&) { return 0.; }
inline adouble abs(const adouble& x) { return fabs(x); }
inline adouble abs2(const adouble& x) { return x * x; }
inline bool(isinf)(const adouble& x) { return std::isinf(x.getValue()); }
inline bool(isnan)(const adouble& x) { return std::isnan(x.getValue()); }
inline bool(isfinite)(const adouble& x) { return std::isfinite(x.getValue()); }
}  // namespace adtl

inline const adouble& conj(const adouble& x) { return x; }
inline const adouble& real(const adouble& x) { return x; }
inline adouble imag(const adouble&) { return 0.; }
inline adouble abs(const adouble& x) { return fabs(x); }
inline adouble abs2(const adouble& x) { return x * x; }
inline bool(isinf)(const adouble& x) { return std::isinf(x.getValue()); }
inline bool(isnan)(const adouble& x) { return std::isnan(x.getValue()); }
inline bool(isfinite)(const adouble& x) { return std::isfinite(x.getValue()); }

namespace Eigen {
template <class T>
struct CamberAdolcTraits : NumTraits<double> {
  typedef T Real;
  typedef T NonInteger;
  typedef T Nested;
  typedef T Literal;
  enum {
    IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1,
    ReadCost = 1, AddCost = 3, MulCost = 3
  };
};
template <> struct NumTraits<adtl::adouble> : CamberAdolcTraits<adtl::adouble> {};
template <> struct NumTraits<adouble> : CamberAdolcTraits<adouble> {};
// Eigen's cross product conjugates an expression temporary; ADOL-C's taping expression type
// adub cannot be copied, so conjugation of an adub materialises an adouble.
namespace internal {
template <> struct conj_retval<adub> { typedef adouble type; };
template <> struct conj_impl<adub, false> {
  static adouble run(const adub& x) { return adouble(x); }
};
}  // namespace internal

// Eigen's triangular vector solves skip an entry whose value compares equal to zero
// (TriangularSolverVector.h: `if (numext::not_equal_strict(rhs[i], 0)) rhs[i] /= L(i,i)`).
// ADOL-C compares values only, so a right-hand side whose value is exactly 0 but whose
// derivatives are not (a converged closure residual, a symmetric force) kept undivided
// derivatives: wrong sensitivities. For the AD types "not equal" compares every component
// (traceless) or is always true (taping: the tape must not depend on the taping point);
// dividing a zero is exact either way.
namespace numext {
template <>
EIGEN_STRONG_INLINE bool not_equal_strict(const adtl::adouble& x, const adtl::adouble& y) {
  if (x.getValue() != y.getValue()) return true;
  for (size_t j = 0; j < adtl::getNumDir(); ++j)
    if (x.getADValue(j) != y.getADValue(j)) return true;
  return false;
}
template <>
EIGEN_STRONG_INLINE bool not_equal_strict(const adouble&, const adouble&) { return true; }
}  // namespace numext
}  // namespace Eigen
