// Explicit instantiation of the semi-recursive formulation for the fixed-width forward types Fwd
// and FwdNarrow (engine/core/forward_ad.hpp), the sensitivities' hot path.
#include "engine/core/adolc_eigen.hpp"
#include "engine/multibody/semi_recursive.hxx"

namespace camber {

CAMBER_INSTANTIATE_SEMI_RECURSIVE(Fwd)
CAMBER_INSTANTIATE_SEMI_RECURSIVE(FwdNarrow)

}  // namespace camber
