#pragma once
// Helpers shared by the test programs.
#include <string>

#include "engine/integration/simulation.hpp"
#include "engine/io/model_loader.hpp"

namespace camber::test {

inline std::string benchmarkModel(const std::string& stem) {
  return std::string(CAMBER_SOURCE_DIR) + "/models/benchmarks/" + stem + ".json";
}

inline const std::vector<double>& channel(const SimulationResult& r, const std::string& name) {
  const Channel* c = r.find(name);
  if (!c) throw std::runtime_error("no channel " + name);
  return c->values;
}

inline double maxDeviation(const std::vector<double>& v) {
  double d = 0;
  for (double x : v) d = std::max(d, std::abs(x - v.front()));
  return d;
}

}  // namespace camber::test
