#pragma once
// The equations of motion in all coordinates with an augmented Lagrangian treatment of the
// constraints: the path a run takes through a singular position of its mechanism, where no
// choice of dependent coordinates has a regular constraint block (IFToMM A02's horizontal
// position, where every loop of the four-bar chain is flat at once).
//
// State y = [z_f; ż_f; x_c]: every coordinate that is not driven, its rate, the controller
// states. Accelerations from the augmented Lagrangian iteration (Bayo, García de Jalón, Serna):
//   (M + α Φᵀ Φ) z̈⁽ʲ⁺¹⁾ = Q − Φᵀ λ⁽ʲ⁾ − α Φᵀ c,   λ⁽ʲ⁺¹⁾ = λ⁽ʲ⁾ + α (Φ z̈⁽ʲ⁺¹⁾ + c),
//   c = Φ̈(z̈ = 0) + 2 ξ ω Φ̇ + ω² Φ   (Baumgarte stabilization of the constraint drift),
// with every constraint row, redundant ones included. M + α Φᵀ Φ is positive definite whatever
// the rank of Φ (M is), so the iteration needs no partition and no regular constraint block; it
// converges to the Lagrange-multiplier solution (the accelerations of Maggi's equations wherever
// those are defined). docs/formulation.md, "Singular positions".
#include <vector>

#include <Eigen/Cholesky>

#include "engine/integration/cvodes_integrator.hpp"
#include "engine/multibody/semi_recursive.hpp"

namespace camber {

struct AugmentedLagrangianOptions {
  double alpha = 1e7;        // penalty, relative to the mass matrix's and ΦᵀΦ's diagonal scales
  double omega = 10.0;       // Baumgarte frequency [1/s]
  double xi = 1.0;           // Baumgarte damping ratio
  int max_iterations = 30;   // of the multiplier update per evaluation
  double tolerance = 1e-14;  // relative change of z̈ at convergence
};

class AugmentedLagrangianOde : public OdeSystem {
 public:
  AugmentedLagrangianOde(Data<double>& d, AugmentedLagrangianOptions o = {});
  int size() const override { return 2 * static_cast<int>(free_.size()) + static_cast<int>(d_.xc.size()); }
  void rhs(double t, const double* y, double* ydot) override;
  // Full evaluation at (t, y): every coordinate, rate and acceleration, forces, in d.
  void evaluate(double t, const double* y);
  // The same at (t, y) projected onto the constraints first (positions by minimum-distance
  // corrections in the mass metric, then rates): the consistent state an output sample records.
  // The integrator's state is not changed.
  void evaluateProjected(double t, const double* y);
  // Only the projection: positions, rates and Φ_z of the projected state in d (no forces or
  // accelerations), e.g. to choose a partition there.
  void project(double t, const double* y);
  // The state vector of the configuration in d (after a Maggi evaluation: on the constraints).
  void stateVector(std::vector<double>& y) const;
  void errorScaleCaps(std::vector<double>& caps) const override;
  long evaluations() const { return evals_; }
  const std::vector<int>& freeCoordinates() const { return free_; }

 private:
  void load(double t, const double* y);
  void evaluateLoaded(double t);
  // x = argmin ½ xᵀ M_ff x − xᵀ r subject to Φ_f x + e = 0, by the augmented Lagrangian
  // iteration with the current factorization of M_ff + α Φ_fᵀ Φ_f.
  Eigen::VectorXd constrainedSolve(const Eigen::VectorXd& r, const Eigen::VectorXd& e) const;
  void factorize();

  Data<double>& d_;
  AugmentedLagrangianOptions o_;
  std::vector<int> free_, driven_;
  Eigen::MatrixXd A_, Phi_;  // M_ff, Φ_f
  Eigen::LLT<Eigen::MatrixXd> llt_;
  double alpha_ = 0;         // the penalty in use (scaled)
  long evals_ = 0;
};

}  // namespace camber
