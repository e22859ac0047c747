// Explicit instantiation of the semi-recursive formulation for every scalar Camber uses:
// double (simulation), ADOL-C taping adouble and traceless adtl::adouble (sensitivities,
// cross-checks), and the fixed-width forward types Fwd and FwdNarrow (the sensitivity hot path).
#include "engine/core/adolc_eigen.hpp"
#include "engine/multibody/semi_recursive.hxx"

namespace camber {

#define CAMBER_INSTANTIATE_SEMI_RECURSIVE(S)                                                 \
  template struct Data<S>;                                                                 \
  template void resetParameters<S>(Data<S>&);                                              \
  template void resolveConstants<S>(Data<S>&);                                             \
  template void positionKinematics<S>(Data<S>&);                                           \
  template void evaluateConstraints<S>(Data<S>&, bool);                                    \
  template VecX<double> constraintRoundingScales<S>(const Data<S>&);                       \
  template void solvePosition<S>(Data<S>&, double, const SolverOptions&);                  \
  template void solveVelocity<S>(Data<S>&);                                                \
  template void biasAccelerations<S>(Data<S>&);                                            \
  template void solveDynamics<S>(Data<S>&);                                                \
  template void treeDynamics<S>(Data<S>&);                                                 \
  template void bodyVelocities<S>(Data<S>&);                                               \
  template void setDriven<S>(Data<S>&, double);                                            \
  template void accelerationsFrom<S>(Data<S>&, const VecX<S>&);                            \
  template VecX<S> maggiResidual<S>(Data<S>&);                                              \
  template void evaluateMotion<S>(Data<S>&, double, const S*, const S*, const SolverOptions&); \
  template S kineticEnergy<S>(const Data<S>&);                                             \
  template Mat6<S> bodyInertia<S>(const S&, const Vec3<S>&, const Mat3<S>&);               \
  template void computeForces<S>(Data<S>&);                                                \
  template ElementState<S> elementState<S>(const Data<S>&, size_t);                        \
  template S potentialEnergy<S>(const Data<S>&);

CAMBER_INSTANTIATE_SEMI_RECURSIVE(double)
CAMBER_INSTANTIATE_SEMI_RECURSIVE(adouble)
CAMBER_INSTANTIATE_SEMI_RECURSIVE(adtl::adouble)
CAMBER_INSTANTIATE_SEMI_RECURSIVE(Fwd)
CAMBER_INSTANTIATE_SEMI_RECURSIVE(FwdNarrow)

}  // namespace camber
