#pragma once
// Scalar support: model code is written once, templated on Scalar, and instantiated for double,
// for ADOL-C's taping type adouble, for its traceless type adtl::adouble and for the
// fixed-width forward type camber::Fwd (forward_ad.hpp).
//
// Rules for templated model code:
// - call math functions unqualified after `using std::sin;` etc. (ADL finds ADOL-C overloads);
// - use camber::value(x) to read the plain double of a scalar (for branching decisions,
//   messages and pivoting choices);
// - branch through camber::select(cond, a, b) so the AD types can give a branch-aware version.
#include <adolc/adouble.h>
#include <adolc/adtl.h>

#include <cmath>

namespace camber {

inline double value(double x) { return x; }
inline double value(const badouble& x) { return x.getValue(); }
inline double value(const adtl::adouble& x) { return x.getValue(); }

template <class S>
S select(bool cond, const S& a, const S& b) { return cond ? a : b; }

// Forward-mode scalars (adtl::adouble here, camber::Fwd in forward_ad.hpp): whether S is one, its
// number of directions, and the derivative along direction j.
// fixed_width: the directions are an Eigen vector of compile-time size (x.derivatives()).
template <class S>
struct ForwardAD {
  static constexpr bool is = false;
  static constexpr bool fixed_width = false;
};
template <>
struct ForwardAD<adtl::adouble> {
  static constexpr bool is = true;
  static constexpr bool fixed_width = false;
  static int directions() { return static_cast<int>(adtl::getNumDir()); }
};
inline double derivative(const adtl::adouble& x, int j) { return x.getADValue(static_cast<size_t>(j)); }
inline void setDerivative(adtl::adouble& x, int j, double v) { x.setADValue(static_cast<size_t>(j), v); }

}  // namespace camber

// The fixed-width forward type and its overloads of value() and derivative(), declared before
// any templated model code that calls them.
#include "engine/core/forward_ad.hpp"
