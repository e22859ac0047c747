// ISO 3888-1 double lane change (engine/maneuvers/iso3888, Model::PathFollower): the reference
// path and its slope, the gates, the metrics on a vehicle placed exactly on the path, then the
// coach driven by the preview driver: a straight course is held, the lane change is completed,
// and the path-error objective's gradient against central differences.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/maneuvers/iso3888.hpp"
#include "engine/model/lane_path.hpp"
#include "engine/optimization/objectives.hpp"
#include "engine/sensitivity/direct_differentiation.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

std::string path(const std::string& rel) { return std::string(CAMBER_SOURCE_DIR) + "/" + rel; }

TEST(Iso3888, PathValuesAndSlope) {
  LanePath p;
  p.x0 = 10;
  const double a = p.x0 + p.l1, b = a + p.l2, c = b + p.l3, e = c + p.l4;
  EXPECT_EQ(laneOffset(p, 0.0).y, 0.0);
  EXPECT_EQ(laneOffset(p, a).y, 0.0);
  EXPECT_NEAR(laneOffset(p, 0.5 * (a + b)).y, 0.5 * p.offset, 1e-12);
  EXPECT_EQ(laneOffset(p, b).y, p.offset);
  EXPECT_EQ(laneOffset(p, 0.5 * (b + c)).y, p.offset);
  EXPECT_NEAR(laneOffset(p, c + 0.5 * p.l4).y, 0.5 * p.offset, 1e-12);
  EXPECT_EQ(laneOffset(p, e + 1).y, 0.0);
  for (double x = 0; x < e + 20; x += 0.37) {
    const double h = 1e-6;
    const double fd = (laneOffset(p, x + h).y - laneOffset(p, x - h).y) / (2 * h);
    EXPECT_NEAR(laneOffset(p, x).dy, fd, 1e-7) << x;
  }
  // The quintic's largest slope: 15/8 offset / length.
  EXPECT_NEAR(laneOffset(p, 0.5 * (a + b)).dy, 1.875 * p.offset / p.l2, 1e-12);
}

TEST(Iso3888, GatesAndAVehicleOnThePath) {
  LanePath p;
  const double W = 2.0;
  const std::vector<LaneGate> g = laneGates(p, W);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_DOUBLE_EQ(g[0].width, 1.1 * W + 0.25);
  EXPECT_DOUBLE_EQ(g[1].width, 1.2 * W + 0.25);
  EXPECT_DOUBLE_EQ(g[1].yc, p.offset);
  EXPECT_DOUBLE_EQ(g[2].width, 1.3 * W + 0.25);                // 2.85 m, under the 3 m cap
  EXPECT_DOUBLE_EQ(laneGates(p, 2.55)[2].width, 3.0);           // the coach: 3.565 m capped at 3 m
  // A point vehicle (zero length) exactly on the path: no error, clearance (w - W)/2 at the
  // narrowest gate, no cone hit; shifted by a metre it hits one.
  std::vector<double> t, x, y, yaw, zero;
  for (int k = 0; k <= 1500; ++k) {
    t.push_back(0.01 * k);
    x.push_back(-10 + 0.1 * k);
    const PathValue<double> r = laneOffset(p, x.back());
    y.push_back(r.y);
    yaw.push_back(std::atan(r.dy));
    zero.push_back(0.0);
  }
  const LaneChangeMetrics m = laneChangeMetrics(t, x, y, yaw, zero, zero, zero, p, W, 1e-9, 1e-9);
  EXPECT_NEAR(m.path_error_max, 0.0, 1e-12);
  EXPECT_NEAR(m.path_error_rms, 0.0, 1e-12);
  EXPECT_FALSE(m.cones_hit);
  EXPECT_NEAR(m.min_clearance, 0.5 * (1.1 * W + 0.25) - 0.5 * W, 1e-6);
  for (double& v : y) v += 1.0;
  const LaneChangeMetrics s = laneChangeMetrics(t, x, y, yaw, zero, zero, zero, p, W, 1e-9, 1e-9);
  EXPECT_TRUE(s.cones_hit);
  EXPECT_NEAR(s.path_error_rms, 1.0, 1e-12);
}

Maneuver lane(double rtol) {
  Maneuver man = loadManeuver(path("models/maneuvers/double-lane-change.json"));
  man.integrator.rtol = rtol;
  man.integrator.atol = 0.1 * rtol;
  return man;
}

// With no offset the driver keeps the coach on the straight line and the wheel centred.
TEST(Iso3888, DriverHoldsAStraightCourse) {
  Maneuver man = lane(1e-6);
  man.path.offset = 0;
  const Model m = applyManeuver(loadModel(path("models/coach/coach.json")), man);
  const SimulationResult r = simulate(m, maneuverOptions(man));
  EXPECT_LT(test::maxDeviation(test::channel(r, "vehicle.cg.y")), 1e-3);
  EXPECT_LT(test::maxDeviation(test::channel(r, "q.pitman.angle")), 1e-3);
}

// The coach completes the course at three tolerances: it follows the path (largest deviation
// under 0.7 m; 0.54 m measured), keeps every footprint corner inside the cone lanes (0.105 m
// of clearance measured, at the exit lane), is back on the centre line at the end, and the
// metrics agree across tolerances.
TEST(Iso3888, CoachCompletesTheLaneChange) {
  const Model coach = loadModel(path("models/coach/coach.json"));
  double first = -1;
  for (double rtol : {1e-4, 1e-5, 1e-6}) {
    const Maneuver man = lane(rtol);
    const Model m = applyManeuver(coach, man);
    const SimulationResult r = simulate(m, maneuverOptions(man));
    const Evaluation ev = evaluateRun(m, man, r, nullptr);
    ASSERT_TRUE(ev.has_iso3888);
    const LaneChangeMetrics& k = ev.iso3888;
    EXPECT_LT(k.path_error_max, 0.7) << rtol;
    EXPECT_FALSE(k.cones_hit) << rtol;
    EXPECT_GT(k.min_clearance, 0.05) << rtol;
    EXPECT_GT(k.ay_peak, 1.0) << rtol;
    EXPECT_LT(k.ay_peak, 6.0) << rtol;
    EXPECT_LT(std::abs(test::channel(r, "vehicle.cg.y").back()), 0.2) << rtol;
    EXPECT_TRUE(std::isfinite(k.min_clearance));
    EXPECT_DOUBLE_EQ(ev.objective.value, k.path_error_rms);
    if (first < 0) first = k.path_error_rms;
    else EXPECT_NEAR(k.path_error_rms, first, 1e-3 * first) << rtol;
  }
}

// The two-point driver's near point: with the near point moved onto the far one, the command
// g e + g_n e_n is (g + g_n) e, a single-point driver of the summed gain (the same run but for
// rounding, which moves the integrator's steps: 5e-8 m of a 3.5 m offset at rtol 1e-6); with its
// own distance it steers differently.
TEST(Iso3888, NearPointOnTheFarPointIsASinglePointDriverOfTheSummedGain) {
  const Maneuver man = lane(1e-6);
  ASSERT_GT(man.driver_near_gain, 0.0);
  const Model two = applyManeuver(loadModel(path("models/coach/coach.json")), man);
  const Driver* dr = nullptr;
  for (const Driver& d : two.drivers)
    if (d.follower) dr = &d;
  ASSERT_TRUE(dr);
  auto variant = [&](double near_preview, double near_gain, double gain) {
    Model m = two;
    for (Driver& d : m.drivers)
      if (d.follower) {
        auto f = std::make_shared<PathFollower>(*d.follower);
        f->near_preview = near_preview;
        f->near_gain = near_gain;
        f->gain = gain;
        d.follower = f;
      }
    return test::channel(simulate(m, maneuverOptions(man)), "vehicle.cg.y");
  };
  const PathFollower& f = *dr->follower;
  const std::vector<double> merged = variant(f.preview, f.near_gain, f.gain);
  const std::vector<double> summed = variant(f.preview, 0.0, f.gain + f.near_gain);
  const std::vector<double> own = variant(f.near_preview, f.near_gain, f.gain);
  ASSERT_EQ(merged.size(), summed.size());
  double diff = 0, other = 0;
  for (size_t k = 0; k < merged.size(); ++k) {
    diff = std::max(diff, std::abs(merged[k] - summed[k]));
    other = std::max(other, std::abs(own[k] - summed[k]));
  }
  EXPECT_LT(diff, 1e-6) << "the near point on the far one is the summed gain";
  EXPECT_GT(other, 1e-2) << "a near point of its own steers differently";
}

// The path error's exact gradient against central differences of whole runs.
TEST(Iso3888, PathErrorGradientMatchesFiniteDifferences) {
  const Maneuver man = lane(1e-9), fd = lane(1e-11);
  const std::string coach = path("models/coach/coach.json");
  const Model m = applyManeuver(loadModel(coach), man);
  for (const char* name : {"k_stab_f", "k_f"}) {
    const std::vector<int> sel = selectParameters(m, {name});
    const Evaluation ev = evaluateManeuver(m, man, sel);
    const double b = m.parameters[static_cast<size_t>(sel[0])].value, h = 1e-3 * b;
    const double fp = evaluateManeuver(applyManeuver(loadModel(coach, {{name, b + h}}), fd), fd, {}).objective.value;
    const double fm = evaluateManeuver(applyManeuver(loadModel(coach, {{name, b - h}}), fd), fd, {}).objective.value;
    const double g = (fp - fm) / (2 * h);
    EXPECT_NEAR(ev.objective.gradient[0], g, 1e-4 * std::abs(g) + 1e-14) << name << ": AD " << ev.objective.gradient[0]
                                                                        << " FD " << g;
  }
}

}  // namespace
}  // namespace camber
