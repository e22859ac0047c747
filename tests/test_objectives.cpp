// Objectives (handling ψh, comfort ψc) and the grip / contact constraints: gradients from the
// AD state sensitivities against central differences of the whole evaluation.
#include <gtest/gtest.h>

#include "engine/optimization/objectives.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

std::string coachFile() { return std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json"; }

Maneuver tight(const std::string& stem, double t_end) {
  Maneuver man = loadManeuver(std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/" + stem + ".json");
  man.t_end = t_end;
  man.integrator.rtol = 1e-9;
  man.integrator.atol = 1e-11;
  return man;
}

// Central differences of value(b) with relative step h; compares objective and constraints.
// fd_rtol > 0: the differenced runs at that tolerance (atol 1e-2 × it) instead of the maneuver's.
void checkGradients(const Maneuver& man, const std::vector<std::string>& names, double rel_step, double tol,
                    double constraint_tol, double fd_rtol = 0) {
  const Model m = applyManeuver(loadModel(coachFile()), man);
  const std::vector<int> sel = selectParameters(m, names);
  const Evaluation ad = evaluateManeuver(m, man, sel);
  Maneuver fd_man = man;
  if (fd_rtol > 0) {
    fd_man.integrator.rtol = fd_rtol;
    fd_man.integrator.atol = 1e-2 * fd_rtol;
  }
  for (size_t j = 0; j < sel.size(); ++j) {
    const std::string& n = names[j];
    const double b = m.parameters[static_cast<size_t>(sel[j])].value, h = rel_step * std::abs(b);
    const Evaluation ep = evaluateManeuver(applyManeuver(loadModel(coachFile(), {{n, b + h}}), fd_man), fd_man, {});
    const Evaluation em = evaluateManeuver(applyManeuver(loadModel(coachFile(), {{n, b - h}}), fd_man), fd_man, {});
    const std::pair<const Criterion*, std::pair<double, double>> rows[] = {
        {&ad.objective, {ep.objective.value, em.objective.value}},
        {&ad.grip, {ep.grip.value, em.grip.value}},
        {&ad.contact, {ep.contact.value, em.contact.value}}};
    for (const auto& [c, pm] : rows) {
      const double fd = (pm.first - pm.second) / (2 * h);
      const double t = c == &ad.objective ? tol : constraint_tol;
      EXPECT_NEAR(c->gradient[j], fd, t * std::abs(fd) + 1e-12) << c->name << " d/d" << n << ": AD " << c->gradient[j]
                                                                   << " FD " << fd;
      // Normalised gradient (eq. 14): scaled by the bound span.
      const Parameter& p = m.parameters[static_cast<size_t>(sel[j])];
      EXPECT_DOUBLE_EQ(c->gradient_normalised[j], (p.upper - p.lower) * c->gradient[j]);
    }
  }
}

TEST(Objectives, HandlingGradientMatchesFiniteDifferences) {
  checkGradients(tight("step-steer", 2.6), {"l0_f", "k_stab_f"}, 1e-3, 2e-4, 2e-4);
}

TEST(Objectives, ComfortGradientMatchesFiniteDifferences) {
  Maneuver man = tight("speed-bumps", 2.2);
  man.road.bumps.resize(1);
  // The damper's influence is weak: central differences of the constraints with relative steps
  // 1e-4, 1e-3, 1e-2 scatter by 15 %, 0.6 %, 0.1 % around the AD value (integrator noise
  // amplified by the KS aggregate), so the largest step and 2e-3 are used for them; at that
  // step the objective's central difference is within 2.5e-4 of AD (truncation), compared to 5e-4.
  checkGradients(man, {"c1_f"}, 1e-2, 5e-4, 2e-3);
  // The air spring's free length acts strongly (truncation error 1 % at a 1e-2 step, 4e-4 at
  // 3e-3). At rtol 1e-9 the differenced runs' noise scatters the central differences of ψc by
  // 1e-3 of the derivative (-0.19619, -0.19603, -0.19624, -0.19605 at relative steps 3e-3, 1e-3,
  // 3e-4, 1e-4; AD -0.196272), so they run at rtol 1e-11, where they converge on the AD value
  // (-0.196190, -0.196244, -0.196270, -0.196272 at the same steps). At 3e-4: within 1e-5 (ψc) and
  // 2e-5 (grip) of AD.
  checkGradients(man, {"l0_r"}, 3e-4, 1e-4, 1e-4, 1e-11);
}

// ISO 2631-1 comfort at the driver's seat (weighted r.m.s. and VDV of the Wk-weighted vertical
// acceleration): the gradient is the same filter applied to the sensitivities, against central
// differences of whole runs at rtol 1e-11 (as for ψc above).
TEST(Objectives, Iso2631ComfortGradientMatchesFiniteDifferences) {
  for (auto measure : {Maneuver::Comfort::Measure::Iso2631Rms, Maneuver::Comfort::Measure::Iso2631Vdv}) {
    Maneuver man = tight("speed-bumps", 2.2);
    man.road.bumps.resize(1);
    man.comfort.measure = measure;
    man.comfort.point = "driver_seat";
    man.comfort.axis = 2;
    checkGradients(man, {"l0_r"}, 3e-4, 1e-4, 1e-4, 1e-11);
  }
}

// Objective values: ψh is minus the area under a_y in the transient window, so it is negative
// for a left step steer; ψc is positive; the constraints hold for the bundled maneuvers and
// the KS aggregate bounds the true maximum from above by at most ln(N)/ρ.
TEST(Objectives, ValuesAndAggregation) {
  Maneuver man = loadManeuver(std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/step-steer.json");
  const Model m = applyManeuver(loadModel(coachFile()), man);
  const SimulationResult r = simulate(m, maneuverOptions(man));
  const Evaluation ev = evaluateRun(m, man, r, nullptr);
  double area = 0;
  const auto& t = test::channel(r, "t");
  const auto& ay = test::channel(r, "vehicle.ay");
  for (size_t k = 0; k + 1 < t.size(); ++k)
    if (t[k] >= man.transient_t0 - 1e-9 && t[k + 1] <= man.transient_t1 + 1e-9) area += 0.5 * (t[k + 1] - t[k]) * (ay[k] + ay[k + 1]);
  EXPECT_NEAR(ev.objective.value, -area, 1e-12 * std::abs(area));
  EXPECT_LT(ev.objective.value, 0.0);
  const double n = 6.0 * static_cast<double>(t.size());
  for (const Criterion* c : {&ev.grip, &ev.contact}) {
    EXPECT_LT(c->value, 0.0) << c->name;
    EXPECT_GE(c->value, c->exact_max);
    EXPECT_LE(c->value, c->exact_max + std::log(n) / 200.0);
  }
}

}  // namespace
}  // namespace camber
