#pragma once
// Forward dynamics of a model: the state y = [z_i; ż_i] (independent coordinates and rates)
// integrated by CVODES; dependent coordinates from the position problem at every evaluation;
// coordinate partition re-chosen when the dependent block of Φ_z degrades.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/integration/cvodes_integrator.hpp"
#include "engine/multibody/partition.hpp"

namespace camber {

// The equations of motion as an OdeSystem on the current partition of `d`.
// The error-weight caps of a state [z_k; ż_k; x_c] over the coordinates k (OdeSystem::
// errorScaleCaps): 1 rad for a revolute coordinate, whose relative tolerance must not loosen
// with every turn it makes (rtol 1e-8 on a crank at 96 rad allowed 1e-6 rad per step), none for
// translations, rates and controller states. docs/formulation.md, "What a tolerance means".
std::vector<double> angleErrorCaps(const Model& m, const std::vector<int>& coords, int n_controller);

class MultibodyOde : public OdeSystem {
 public:
  MultibodyOde(Data<double>& d, SolverOptions so) : d_(d), so_(so) { accept(); }
  // y = [z_i; ż_i; x_c]: independent coordinates, their rates, controller states.
  int size() const override {
    return 2 * static_cast<int>(d_.part.indep.size()) + static_cast<int>(d_.xc.size());
  }
  void rhs(double t, const double* y, double* ydot) override;
  // Evaluate positions and velocities only (no dynamics) at (t, y).
  void kinematics(double t, const double* y);
  // Full evaluation at (t, y) (accelerations too).
  void evaluate(double t, const double* y);
  // Remember the current state as the predictor base for the dependent coordinates.
  void accept();
  // Whether `d` holds a position and velocity solution at time t on the current partition (the
  // last evaluation was at t and nothing changed it since).
  bool evaluatedAt(double t) const;
  // Whether `d` holds the full evaluation (accelerations included) at exactly (t, y): the last
  // evaluation was evaluate(t, y) and nothing evaluated or changed `d` since. CVODES's staggered
  // sensitivity corrector evaluates f(t_n, y_n) right before the sensitivity right-hand side at
  // the same y_n, and a Jacobian often follows the evaluation at its own state.
  bool holdsEvaluation(double t, const double* y) const;
  void stateVector(std::vector<double>& y) const;
  // Revolute coordinates weigh their error relative to at most 1 rad (angleErrorCaps).
  void errorScaleCaps(std::vector<double>& caps) const override;
  long evaluations() const { return evals_; }
  // Evaluations of the velocity columns of the Jacobian (velocity, forces and forceStage only).
  long velocityEvaluations() const { return velocity_evals_; }
  // ∂f/∂y by difference quotients that follow the structure of the equations (on by default):
  // the rows ż_i of f = [ż_i; z̈_i; ẋ_c] are exact ([0 I 0]); a velocity column repeats the
  // velocity, force and forceStage stages at the positions, Rᵀ, M̂ and Cholesky factor of the
  // unperturbed state (the position problem and massStage do not depend on ż); position and
  // controller-state columns are full evaluations. Increments as CVODES's own dense difference
  // quotients. Off: CVODES's difference quotients, a full evaluation per column.
  void setStructuredJacobian(bool on) { structured_jacobian_ = on; }
  bool providesJacobian() const override { return structured_jacobian_; }
  void jacobian(double t, const double* y, double* jac, const JacobianContext& ctx) override;
  // After kinematics at an accepted time t: the dependent coordinate whose position solution is
  // furthest from the motion since the last accepted state, the remainder
  // |z - z_acc - ż_acc h - ½ (ż - ż_acc) h| (h = t - t_acc), among the coordinates where it exceeds
  // the coordinate's whole motion in the step, (|ż_acc| + |ż|) h. On a smooth motion the remainder
  // is a third-order term, z⃛ h³ / 12, far below the motion; a position Newton that converged on
  // another assembly branch leaves one of the size of the gap between the branches, with rates of
  // the ordinary size. coord = -1 when no coordinate's remainder exceeds its motion.
  struct BranchCheck {
    int coord = -1;
    double remainder = 0;  // [rad or m]
    double motion = 0;     // [rad or m]
  };
  BranchCheck branchCheck() const;

 private:
  void predict(double t, const double* y);
  // f at (t, y) where y differs from the last full evaluation in ż_i only.
  void velocityRhs(double t, const double* y, double* ydot);
  void output(const double* y, double* ydot) const;
  Data<double>& d_;
  SolverOptions so_;
  VecX<double> z_acc_, zd_acc_, zdd_acc_;
  double t_acc_ = 0.0;
  bool have_zdd_acc_ = false;  // zdd_acc_ holds the accelerations at the accepted state
  bool dynamics_last_ = false;  // the last evaluation computed accelerations (evaluate, not kinematics)
  // The configuration of the last position solution, its time and partition: the base of the
  // predictor for another evaluation at that time (predict).
  VecX<double> z_last_;
  std::vector<int> dep_last_, rows_last_;
  double t_last_ = 0.0;
  bool have_last_ = false;
  long evals_ = 0, velocity_evals_ = 0;
  bool structured_jacobian_ = true;
  std::vector<double> jac_y_, jac_f0_, jac_f_, last_y_;  // last_y_: the state of the last full evaluation
};

struct SimulationOptions {
  double t_start = 0.0, t_end = 1.0, dt_out = 0.01;
  IntegratorOptions integrator;
  SolverOptions solver;
  double repartition_ratio = 0.1;  // re-choose when rcond(Φ_d) falls below this × its value at choice
  // Singular positions (docs/formulation.md): when no partition keeps rcond(Φ_d) above
  // singular_enter_ratio × its value at assembly (now or, extrapolated, at the next step), the run
  // continues on the augmented Lagrangian formulation in all coordinates, and returns to a
  // partition once one has rcond ≥ singular_exit_ratio × that value.
  double singular_enter_ratio = 0.2;
  double singular_exit_ratio = 0.4;
  // A conservative mechanism whose energy jumps between two output samples by more than
  // max(energy_jump_factor × rtol, energy_jump_floor) × its energy scale (the largest |E| and
  // kinetic energy so far, and at least Σ m |g| × the distance of each body's centre of mass from
  // its joint) stops with a numerical failure: a change of assembly branch at a singular position,
  // a pass that lost the accuracy the tolerance asks for, or a breakdown of the integration.
  // Measured on A02 (docs/formulation.md): good runs jump by at most 180 × rtol × scale between
  // samples (most below 20), a pass that spoiled the motion by 2400 ×.
  double energy_jump_factor = 500.0;
  // The floor: what double precision keeps near an ill-conditioned position (a slider-crank at
  // rtol 1e-13 close to its dead centre jumps by 9e-11 of its energy).
  double energy_jump_floor = 1e-9;
  // Any mechanism: a dependent coordinate whose position solution at an accepted step is more
  // than this [rad or m] away from the motion since the last step, and further than the
  // coordinate moved in the step (MultibodyOde::branchCheck), means the position problem
  // converged on another assembly branch: a numerical failure. (The coach's largest remainder is
  // 3.4e-3 rad at rtol 1e-2, 2e-6 rad at 1e-7; the benchmarks' below 0.02 from 1e-4 on.)
  double branch_jump_limit = 0.05;
  bool start_in_equilibrium = false;  // vehicles: start from steady straight running
  double equilibrium_speed = 0.0;     // [m/s]
  double max_samples = 1e7;           // output samples per channel a run may record (memory bound)
  bool structured_jacobian = true;    // MultibodyOde::setStructuredJacobian (off: CVODES's own)
};

// One output channel: a name (see docs/model-format.md for the naming), unit, and values.
struct Channel {
  std::string name, unit;
  std::vector<double> values;
};

struct SimulationResult {
  std::vector<Channel> channels;  // channels[0] is time
  PartitionInfo info;
  IntegratorStats stats;
  long repartitions = 0;
  long singular_passes = 0;      // times the run took the augmented Lagrangian formulation
  double singular_seconds = 0;   // [s] of simulated time on it
  long rhs_evaluations = 0;
  long velocity_evaluations = 0;  // velocity columns of the structured Jacobian (partial evaluations)
  double wall_seconds = 0.0;
  double max_position_residual = 0.0;
  std::vector<std::string> events;  // e.g. tire contact lost/regained, with times
  int equilibrium_iterations = -1;
  const Channel* find(const std::string& name) const;
};

// Channels for the current state of `d` (kinematics done): appended to `out` on first call.
class ChannelRecorder {
 public:
  // `samples`: how many samples the run will record (each channel's storage is reserved for
  // them at the first sample: growing ~290 vectors sample by sample copied them and faulted
  // their pages in, 3 % of a coach run's CPU time).
  explicit ChannelRecorder(const Model& m, size_t samples = 0);
  void record(const Data<double>& d, std::vector<Channel>& out) const;

 private:
  template <class Add> void visit(const Data<double>& d, Add&& add) const;
  const Model* m_;
  size_t samples_ = 0;
  mutable std::vector<double> vals_;  // one sample's values (kept: no allocation per sample)
};

// The samples per channel a run with these options records, (t_end - t_start) / dt_out + 2 at
// most (NaN or infinite for a bad interval: simulate refuses those, and more than max_samples).
double outputSamples(const SimulationOptions& opt);

// Assemble at t_start and integrate to t_end, recording channels every dt_out.
// Throws InputError (assembly) or NumericalError (with the time and cause).
SimulationResult simulate(const Model& m, const SimulationOptions& opt);

// Extension points of a run (sensitivity analysis): the ODE object, set-up after the
// integrator starts, and a call at every output time (after the channels are recorded).
class SimulationHooks {
 public:
  virtual ~SimulationHooks() = default;
  virtual std::unique_ptr<MultibodyOde> makeOde(Data<double>& d, const SolverOptions& so) = 0;
  virtual void started(CvodesIntegrator& cv, Data<double>& d, MultibodyOde& ode) = 0;
  virtual void output(double t, CvodesIntegrator& cv, Data<double>& d, MultibodyOde& ode) = 0;
  // A re-partition at an accepted step t: aboutToRepartition is called first, with `d` evaluated
  // (positions and velocities) at the integrator's state at t on the old partition; then the
  // partition changes, the position and velocity problems are solved on the new one, the
  // integrator is re-initialised at (t, new state) and repartitioned is called.
  virtual void aboutToRepartition(double t, CvodesIntegrator& cv, Data<double>& d, MultibodyOde& ode) {
    (void)t; (void)cv; (void)d; (void)ode;
  }
  virtual void repartitioned(double t, CvodesIntegrator& cv, Data<double>& d, MultibodyOde& ode) = 0;
};
SimulationResult simulate(const Model& m, const SimulationOptions& opt, SimulationHooks* hooks);

}  // namespace camber
