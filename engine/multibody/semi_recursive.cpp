// Explicit instantiation of the semi-recursive formulation for double (simulation) and ADOL-C's
// taping adouble and traceless adtl::adouble (sensitivities, cross-checks); the fixed-width
// forward types in semi_recursive_forward.cpp (two translation units build in parallel).
#include "engine/core/adolc_eigen.hpp"
#include "engine/multibody/semi_recursive.hxx"

namespace camber {

CAMBER_INSTANTIATE_SEMI_RECURSIVE(double)
CAMBER_INSTANTIATE_SEMI_RECURSIVE(adouble)
CAMBER_INSTANTIATE_SEMI_RECURSIVE(adtl::adouble)

}  // namespace camber
