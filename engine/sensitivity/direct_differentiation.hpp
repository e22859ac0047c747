#pragma once
// State sensitivities by the direct differentiation method (paper section 3): the sensitivity
// equations ṡ_j = (∂f/∂y) s_j + ∂f/∂b_j, for all chosen parameters b_j at once, are integrated
// with the states by CVODES; their right-hand side comes from forward-mode AD of the same
// templated model code (paper eqs. 6-9): Eigen's fixed-width AutoDiffScalar (camber::Fwd,
// forward_ad.hpp) in chunks of kForwardDirections directions on the default path, ADOL-C's
// traceless vector mode and its tapes for the cross-checks. No hand-written derivative of the
// physics. Dependent coordinates' sensitivities follow from the position problem (one Newton
// correction in AD: dz_d = -Φ_d⁻¹ (Φ_i dz_i + Φ_b)).
#include <string>
#include <vector>

#include "engine/integration/simulation.hpp"

namespace camber {

struct SensitivityResult {
  SimulationResult simulation;
  std::vector<int> params;          // parameter indices, in column order
  // channels[j][c]: d(channel c)/d(parameter j) for the channels named in `names`.
  std::vector<std::string> names, units;
  std::vector<std::vector<std::vector<double>>> values;  // [param][channel][sample]
  // SensitivityMethod::Tape: tapes recorded, right-hand sides from a replay, replays rejected
  // (a changed branch: the tape was recorded again).
  long tapes = 0, tape_replays = 0, tape_rejections = 0;
  // Re-partitions (simulation.repartitions) map the sensitivities onto the new independent
  // coordinates (docs/sensitivity.md). A check of each mapping: every coordinate's and rate's
  // sensitivity recomputed from the new independent ones against the same before the change,
  // largest difference relative to the largest value, over parameters and re-partitions
  // (rounding level when the mapping is exact).
  double remap_mismatch = 0.0;
  std::vector<double> remap_times;  // when the partition changed [s]
  const std::vector<double>* find(size_t param_pos, const std::string& channel) const;
};

// How the sensitivity right-hand side is differentiated.
//   ImplicitDynamics (default): positions, velocities and forces in the fixed-width forward type
//     (Fwd), z̈_i's derivatives from the implicit function theorem on Maggi's equations,
//     dz̈_i = -M̂⁻¹ dG with G = Rᵀ (M z̈ - Q) differentiated at the double z̈_i (no dense linear
//     algebra in AD scalars; M̂'s factor reused from the double run).
//   FullAD: ADOL-C's traceless vector mode (adtl::adouble, one direction per parameter) through
//     the whole evaluation, mass matrix and Cholesky solve included (for cross-checks; several
//     times slower).
//   Tape: the sensitivity right-hand side from ADOL-C tapes of the whole evaluation replayed in
//     vector forward mode (fov_forward), recorded again whenever a branch changed (taped_rhs.hpp);
//     the Newton Jacobian and the channel derivatives at the outputs come from the
//     ImplicitDynamics evaluation. For cross-checks: measured slower than the default.
enum class SensitivityMethod { ImplicitDynamics, FullAD, Tape };

// Parameter indices from names, each once, in the order given: "design" (or no names): the
// design parameters (those not marked "design": false in the model file); "all": every
// parameter; a pattern with '*' ("hp_*": the coach's front hardpoints); or a parameter's name.
// InputError on unknown names and patterns that match nothing.
std::vector<int> selectParameters(const Model& m, const std::vector<std::string>& names);

// Simulate and integrate sensitivities of every coordinate (q, qd, qdd) and body position
// with respect to `params`. Runs that start from equilibrium get the equilibrium's own
// sensitivities as initial values (implicit function theorem on the equilibrium equations).
// When the coordinate partition changes during the run, the sensitivities of the new
// independent coordinates and rates are taken from those of all coordinates at that time.
SensitivityResult simulateWithSensitivities(const Model& m, const SimulationOptions& opt,
                                            const std::vector<int>& params,
                                            SensitivityMethod method = SensitivityMethod::ImplicitDynamics);

}  // namespace camber
