#pragma once
// Parameter rankings from state sensitivities. Normalised design parameters (paper eq. 14):
// d y / d b̃ = (b_upper - b_lower) d y / d b, so that parameters of different units compare; the
// bounds are the parameters' own (model file "lower"/"upper", default 0.5 and 1.5 times the value:
// b̃ = (b - lower) / (upper - lower)).
//
// Each parameter's score is the largest |d y / d b̃| over the chosen outputs y and the output
// times: by default over every joint coordinate q (the paper's Table 2); or over the channels
// that match chosen names or patterns (`vehicle.cg.ay`, `point.driver_seat.az`, `tire.*.fz`). With
// RankMeasure::Change the quantity is the change from the start, d(y(t) - y(0)) / d b̃, which
// leaves out what the parameter does to the static configuration (a spring's free length moves
// the ride height at t = 0) and ranks what it does to the response; there the coordinates a run
// accumulates are left out, the heading ranked by its rate (accumulatingCoordinates).
#include <string>
#include <vector>

#include "engine/sensitivity/direct_differentiation.hpp"

namespace camber {

enum class RankMeasure { Raw, Change };

struct RankOptions {
  // Channel names or patterns ('*' matches any run of characters); empty: "q.*" (the paper's).
  std::vector<std::string> channels;
  RankMeasure measure = RankMeasure::Raw;
  // A channel whose scale (below) is at most this is at noise level: no relative sensitivity.
  double noise_floor = 0.0;
  // Where `channels` came from, for the error on a pattern that matches nothing.
  std::string source_file, source_where = "--rank-by";
};

struct RankEntry {
  int param = -1;              // index into Model::parameters
  std::string name, unit;
  double normalised = 0.0;     // max |d ŷ / d b̃| (ŷ = y, or y(t) - y(0) with RankMeasure::Change)
  double raw = 0.0;            // the same entry as d ŷ / d b [unit of y per parameter unit]
  std::string coordinate;      // the channel of the maximum ("q.<joint>.<coordinate>", "vehicle.cg.ay"...)
  std::string channel_unit;    // its unit
  double time = 0.0;           // and when [s]
  // Relative sensitivity of the same entry: (b / scale) d ŷ / d b with scale = max over the run
  // of |ŷ| (the channel's own magnitude, or its largest change from t = 0): the fraction of the
  // channel's range that a 100 % change of b would move it, to first order. Not defined (NaN)
  // when the scale is at or below the noise floor.
  double relative = 0.0;
};

// True when `name` matches `pattern` ('*' matches any run of characters, including none).
bool channelMatches(const std::string& pattern, const std::string& name);
// The indices of `names` that match any of `patterns`, in the order of `names`; `unmatched` gets
// the first pattern that matches none (empty when every one matches).
std::vector<size_t> matchingChannels(const std::vector<std::string>& patterns, const std::vector<std::string>& names,
                                     std::string& unmatched);

// The coordinates a vehicle's run accumulates without bound: the bodywork's ground x, y
// (`position`) and heading (from its free joint to ground in ground axes) and the spin angle of
// every body that carries a tire (`spin`, its revolute joint). Their change from t = 0 grows
// with the run's length (a path offset like t², a spin angle like t), so the coordinate ranking
// by change (RankMeasure::Change with the default channels) ranks the heading by its rate (the
// yaw rate, qd.<joint>.yaw) and leaves the ground position and the spin angles out: the ground
// rates still turn with the heading, and a wheel's spin rate is the forward speed over the
// rolling radius (the vehicle.cg.* and tire.* channels carry what they would show, in vehicle
// and tire axes). Sorted; empty for a model without a vehicle block.
struct AccumulatingCoordinates {
  std::vector<int> position, spin;
  int heading = -1;
};
AccumulatingCoordinates accumulatingCoordinates(const Model& m);

// One entry per parameter of the run, sorted by `normalised`, largest first. InputError (at
// o.source_file, o.source_where) when a name or pattern matches no sensitivity channel of the run.
std::vector<RankEntry> rankParameters(const Model& m, const SensitivityResult& r, const RankOptions& o = {});

}  // namespace camber
