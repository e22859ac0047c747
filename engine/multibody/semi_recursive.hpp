#pragma once
#include <type_traits>
// The double-step semi-recursive formulation (García de Jalón, Callejo, Hidalgo, "Efficient
// solution of Maggi's equations", J. Comput. Nonlinear Dynam. 7:021003, 2012), in stages:
//
//   position    node poses and joint axes from z (base to tip); closure Φ(z) = 0 solved for the
//               dependent coordinates by Newton–Raphson;
//   velocity    ż_d = -Φ_d⁻¹ (Φ_i ż_i + Φ_k ż_k); body velocities Z_k = Z_parent + b_k ż_k
//               (first velocity transformation, base to tip);
//   forces      Cartesian body forces and joint generalized forces (engine/forces);
//   dynamics    composite inertias and forces accumulated tip to base, tree mass matrix
//               M_ij = b_iᵀ M̄_j b_j, second velocity transformation ż = R ż_i,
//               and Maggi's equations Rᵀ M R z̈_i = Rᵀ (Q - M k)   (paper eq. 1), solved by
//               Cholesky.
//
// Every function takes (const Model&, Data<S>&); all results are written into Data.
#include "engine/multibody/data.hpp"

namespace camber {

struct SolverOptions {
  // Position problem (Newton on the dependent coordinates). Converged when ‖Φ‖∞ ≤ position_tol,
  // or when every independent row is at its rounding level, |Φ_r| ≤ position_rounding · ε · σ_r
  // (σ_r the magnitude of the terms of row r, constraintRoundingScales), and Newton has stopped
  // making progress (the last correction removed less than half of ‖Φ‖∞, or it was below
  // position_rounding · ε · max(1, ‖z_d‖∞)). The second test matters only where rounding keeps
  // ‖Φ‖∞ above position_tol: bodies far from the origin, coordinates of many revolutions.
  double position_tol = 1e-12;  // ‖Φ‖∞ [m, m², -] at convergence of the position problem
  double position_rounding = 64;  // allowance for rounding, in units of ε times the row's scale
  int position_max_iter = 30;
  // AD scalars on the generic Newton path: corrections taken in S after the values converged.
  // One sets the implicit-function derivatives; a tape that is replayed at other states takes
  // more, so that its fixed iteration count still converges from its recorded starting point.
  int ad_corrections = 1;
};

// Position stage: node poses R, p and screw axes b from d.z (no constraint solving), then the
// bodies' centres of mass and inertias in ground axes (nodeFrames, then bodyFrames).
template <class S> void positionKinematics(Data<S>& d);
template <class S> void nodeFrames(Data<S>& d);
template <class S> void bodyFrames(Data<S>& d);
// Constraint values (and Jacobian Φ_z when `jacobian`) at the current position.
template <class S> void evaluateConstraints(Data<S>& d, bool jacobian);
// Set driven coordinates at time t, then solve Φ(z) = 0 for the dependent coordinates,
// starting from the dependent values already in d.z. Throws NumericalError on failure.
template <class S> void solvePosition(Data<S>& d, double t, const SolverOptions& o = {});
// Rounding scale σ_r of every constraint row at the current position (needs positionKinematics):
// the magnitude of the terms its value is computed from, so that ε σ_r is the size of the
// rounding error in Φ_r (PointAlong |P_a| + |P_b| + |P_b - P_a| [m]; Distance
// |d| (|P_a| + |P_b|) + |d|² + L² [m²]; Dot 1).
template <class S> VecX<double> constraintRoundingScales(const Data<S>& d);
// Data::part_pattern for the workspace's current partition: the entries of Φ_z at its rows
// that are not structural zeros, made again whenever the partition changed since it was made.
template <class S> const PartitionPattern& partitionPattern(const Data<S>& d);
// Velocity stage: driven and dependent rates from the independent ones; body velocities.
template <class S> void solveVelocity(Data<S>& d);
// Its last part: body velocities Z from all rates d.zd (no constraint used).
template <class S> void bodyVelocities(Data<S>& d);
// Driven coordinates, their rates and accelerations at t from their functions.
template <class S> void setDriven(Data<S>& d, double t);
// Bias accelerations (z̈ = 0) of the nodes and Φ̈ at z̈ = 0.
template <class S> void biasAccelerations(Data<S>& d);
// Dynamics stage: Maggi's equations for z̈_i, then all z̈. Needs d.F and d.Qjoint.
// massStage then forceStage.
template <class S> void solveDynamics(Data<S>& d);
// Its position-dependent half: composite inertias, the tree mass matrix, Rᵀ (dependent rows
// from Φ_d R_d = -Φ_i), Maggi's matrix M̂ = Rᵀ M R and its Cholesky factor. Needs the
// position stage with Φ_z and its factorisation.
template <class S> void massStage(Data<S>& d);
// The other half, at the positions of the last massStage: velocity terms and forces to Q,
// k (bias and driven accelerations), Q̂ = Rᵀ (Q - M k), z̈_i = M̂⁻¹ Q̂ and all z̈. Needs the
// velocity and bias stages and d.F, d.Qjoint. Evaluations that change only velocities (the
// velocity columns of the Jacobian) repeat this half alone.
template <class S> void forceStage(Data<S>& d);
// Its first part: the tree mass matrix d.Mz and forces d.Qz (velocity terms included) in all
// coordinates, M z̈ = Q for an open tree (no constraints, no partition used).
template <class S> void treeDynamics(Data<S>& d);

// All accelerations from given independent ones: d.zdd_i = zdd_i, driven z̈ from their
// functions (already in d.zdd), dependent from the acceleration constraints
// Φ_d z̈_d = -(Φ_i z̈_i + Φ_k z̈_k + Φ̈_bias). Needs the position, velocity and bias stages.
template <class S> void accelerationsFrom(Data<S>& d, const VecX<S>& zdd_i);
// Residual of Maggi's equations at the accelerations in d.zdd: G = Rᵀ (M z̈ - Q), by a
// recursive inverse dynamics (no mass matrix formed) and one transposed solve with Φ_d
// (Rᵀ v = v_i - Φ_iᵀ Φ_d⁻ᵀ v_d). G = 0 exactly when d.zdd solves the equations of motion, and
// ∂G/∂z̈_i = Rᵀ M R: derivatives of z̈_i follow as -M̂⁻¹ dG (implicit function theorem), which
// is how the sensitivity equations avoid differentiating the dense linear algebra.
template <class S> VecX<S> maggiResidual(Data<S>& d);

// The whole right-hand side: positions (independent ones given), velocities (independent
// given), forces, accelerations. On return d.z, d.zd, d.zdd hold the full state.
template <class S>
void evaluateMotion(Data<S>& d, double t, const S* z_indep, const S* zd_indep,
                    const SolverOptions& o = {});

// Mechanical energy at the current position and velocity (after solveVelocity).
struct Energy {
  double kinetic = 0, potential = 0;
  double total() const { return kinetic + potential; }
};
template <class S> S kineticEnergy(const Data<S>& d);
// 6×6 inertia of a body about the ground origin for Z = [ṡ; ω] (kinetic energy ½ ZᵀMZ).
template <class S> Mat6<S> bodyInertia(const S& mass, const Vec3<S>& c, const Mat3<S>& JG);

// R v for a constant vector v: products with double factors only, and none for the zero
// components (unit axes, points on a frame's axes), which keeps AD operations to what the
// values need. (In double the plain product: the same sums in the same order, a zero term
// adding nothing, without the branches.)
template <class S>
inline Vec3<S> timesConstant(const Mat3<S>& R, const Eigen::Vector3d& v) {
  if constexpr (std::is_same_v<S, double>) {
    return R * v;
  } else {
    Vec3<S> out = Vec3<S>::Zero();
    for (int j = 0; j < 3; ++j) {
      if (v(j) == 0.0) continue;
      for (int i = 0; i < 3; ++i) out(i) += R(i, j) * v(j);
    }
    return out;
  }
}

// Ground position / velocity of a point given in the reference frame of node n.
template <class S>
Vec3<S> worldPoint(const Data<S>& d, int n, const Eigen::Vector3d& P) {
  return n < 0 ? Vec3<S>(P.cast<S>()) : Vec3<S>(timesConstant(d.R[static_cast<size_t>(n)], P) + d.p[static_cast<size_t>(n)]);
}
template <class S>
Vec3<S> worldVector(const Data<S>& d, int n, const Eigen::Vector3d& u) {
  return n < 0 ? Vec3<S>(u.cast<S>()) : timesConstant(d.R[static_cast<size_t>(n)], u);
}
// The same for a vector in the scalar type (for double, the overloads above serve).
template <class S>
  requires(!std::is_same_v<S, double>)
Vec3<S> worldPoint(const Data<S>& d, int n, const Vec3<S>& P) {
  return n < 0 ? P : Vec3<S>(d.R[static_cast<size_t>(n)] * P + d.p[static_cast<size_t>(n)]);
}
template <class S>
  requires(!std::is_same_v<S, double>)
Vec3<S> worldVector(const Data<S>& d, int n, const Vec3<S>& u) {
  return n < 0 ? u : Vec3<S>(d.R[static_cast<size_t>(n)] * u);
}
template <class S>
Vec3<S> pointVelocity(const Data<S>& d, int n, const Vec3<S>& Pw) {
  if (n < 0) return Vec3<S>::Zero();
  const Vec6<S>& Z = d.Z[static_cast<size_t>(n)];
  return Z.template head<3>() + Z.template tail<3>().cross(Pw);
}
template <class S>
Vec3<S> angularVelocity(const Data<S>& d, int n) {
  if (n < 0) return Vec3<S>::Zero();
  return d.Z[static_cast<size_t>(n)].template tail<3>();
}

}  // namespace camber
