#pragma once
// Helpers shared by the test programs.
#include <string>

#include <gtest/gtest.h>

#include <cmath>

#include "engine/integration/simulation.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/sensitivity/direct_differentiation.hpp"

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

inline std::string coachFile() { return std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json"; }

// A maneuver of models/maneuvers/ shortened to t_end, sampled every 0.01 s, at rtol (atol 1e-2 rtol).
inline Maneuver coachManeuver(const std::string& stem, double t_end, double rtol) {
  Maneuver man = loadManeuver(std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/" + stem + ".json");
  man.t_end = t_end;
  man.dt_out = 0.01;
  man.integrator.rtol = rtol;
  man.integrator.atol = 1e-2 * rtol;
  return man;
}

// AD state sensitivities of the coach (rtol 1e-9) against central differences of whole runs
// (equilibrium included) of models loaded with the parameter at b ± h, at fd_rtol: every
// channel's largest |AD − FD| within tol of its largest |FD| (which must be nonzero).
inline void coachSensitivityAgainstFiniteDifferences(const std::string& stem, double t_end, const std::string& param,
                                                     const std::vector<std::string>& channels, double h, double tol,
                                                     double fd_rtol) {
  const Maneuver man = coachManeuver(stem, t_end, 1e-9);
  const Maneuver fd_man = coachManeuver(stem, t_end, fd_rtol);
  const Model m = applyManeuver(loadModel(coachFile()), man);
  const SensitivityResult r = simulateWithSensitivities(m, maneuverOptions(man), selectParameters(m, {param}));
  const double b = m.parameters[static_cast<size_t>(m.findParameter(param))].value;
  const SimulationResult rp = simulate(applyManeuver(loadModel(coachFile(), {{param, b + h}}), fd_man), maneuverOptions(fd_man));
  const SimulationResult rm = simulate(applyManeuver(loadModel(coachFile(), {{param, b - h}}), fd_man), maneuverOptions(fd_man));
  for (const std::string& ch : channels) {
    const auto& vp = channel(rp, ch);
    const auto& vm = channel(rm, ch);
    const auto* ad = r.find(0, ch);
    ASSERT_NE(ad, nullptr) << ch;
    double worst = 0, scale = 0;
    for (size_t k = 0; k < vp.size(); ++k) {
      const double fd = (vp[k] - vm[k]) / (2 * h);
      worst = std::max(worst, std::abs((*ad)[k] - fd));
      scale = std::max(scale, std::abs(fd));
    }
    EXPECT_GT(scale, 0.0) << ch;
    EXPECT_LT(worst, tol * scale) << "coach " << stem << " d" << ch << "/d" << param << ": max |AD - FD| " << worst
                                  << " of max |FD| " << scale;
  }
}

}  // namespace camber::test
