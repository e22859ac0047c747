#pragma once
// Normalised design parameters (paper eq. 14) and the parameter ranking of the paper's Table 2:
// parameters sorted by the largest absolute position sensitivity over all joint coordinates and
// output times, in normalised form d q / d b̃ = (b_upper - b_lower) d q / d b, so that parameters
// of different units compare. The bounds are the parameters' own (model file "lower"/"upper",
// default 0.5 and 1.5 times the value: b̃ = (b - lower) / (upper - lower)).
#include <string>
#include <vector>

#include "engine/sensitivity/direct_differentiation.hpp"

namespace camber {

struct RankEntry {
  int param = -1;              // index into Model::parameters
  std::string name, unit;
  double normalised = 0.0;     // max |d q / d b̃| [m or rad]
  double raw = 0.0;            // the same entry as d q / d b [m or rad per parameter unit]
  double relative = 0.0;       // max |(b / q_scale) d q / d b| over coordinates with q_scale > 0
  std::string coordinate;      // where the normalised maximum occurs: "q.<joint>.<coordinate>"
  double time = 0.0;           // and when [s]
  std::string relative_coordinate;
};

// One entry per parameter of the run, sorted by `normalised`, largest first. Relative
// sensitivities use q_scale = max |q - q(0)| + |q(0)| over the run (skipping coordinates that
// do not move and sit at zero) so that they stay finite where q crosses zero.
std::vector<RankEntry> rankParameters(const Model& m, const SensitivityResult& r);

}  // namespace camber
