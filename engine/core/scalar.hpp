#pragma once
// Scalar support: model code is written once, templated on Scalar, and instantiated for double,
// for ADOL-C's taping type adouble and for its traceless type adtl::adouble.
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

}  // namespace camber
