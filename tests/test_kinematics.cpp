// Suspension kinematics (engine/kinematics/suspension.hpp) of the coach's double wishbone: the
// exact slopes from the velocity transformation against differences of the swept curves, the
// mirror symmetry of the two front corners, the kingpin axis against the ball joints' points of
// the model file, and the inputs it refuses.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/errors.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/kinematics/suspension.hpp"

namespace camber {
namespace {

const std::string kCoach = std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json";

KinematicsResult sweep(const Model& m, const std::string& coord, const std::string& tire, double a, double b, int n) {
  KinematicsOptions o;
  o.coordinate = coord;
  o.tire = tire;
  o.from = a;
  o.to = b;
  o.points = n;
  return suspensionKinematics(m, o);
}

// Bump steer and camber gain from the rates against central differences of the sampled toe and
// camber curves over travel, at two sample densities (the difference error falls as h²).
TEST(Kinematics, ExactSlopesMatchDifferencesOfTheCurves) {
  const Model m = loadModel(kCoach);
  for (int n : {81, 161}) {
    const KinematicsResult r = sweep(m, "lower_arm_fl.angle", "fl", -0.12, 0.12, n);
    ASSERT_EQ(r.points.size(), static_cast<size_t>(n));
    double worst_s = 0, worst_c = 0, scale_s = 0, scale_c = 0;
    for (size_t i = 1; i + 1 < r.points.size(); ++i) {
      const KinematicsPoint &a = r.points[i - 1], &p = r.points[i], &b = r.points[i + 1];
      const double dt = b.travel - a.travel;
      worst_s = std::max(worst_s, std::abs((b.steer - a.steer) / dt - p.dsteer_dtravel));
      worst_c = std::max(worst_c, std::abs((b.camber - a.camber) / dt - p.dcamber_dtravel));
      scale_s = std::max(scale_s, std::abs(p.dsteer_dtravel));
      scale_c = std::max(scale_c, std::abs(p.dcamber_dtravel));
    }
    EXPECT_GT(scale_c, 0.01) << "the wishbones change camber";
    EXPECT_LT(worst_s, 2e-3 * scale_s + 1e-6) << n << " points";
    EXPECT_LT(worst_c, 2e-3 * scale_c) << n << " points";
    // Travel is monotonic in the lower arm's angle through the range.
    const bool up = r.points.back().travel > r.points.front().travel;
    for (size_t i = 1; i < r.points.size(); ++i) EXPECT_EQ(r.points[i].travel > r.points[i - 1].travel, up) << i;
  }
}

// The right corner is the left one mirrored: the same travel, camber, half track, roll centre,
// kingpin inclination and caster at mirrored coordinates; toe opposite.
TEST(Kinematics, FrontCornersAreMirrorImages) {
  const Model m = loadModel(kCoach);
  const KinematicsResult l = sweep(m, "lower_arm_fl.angle", "fl", -0.1, 0.1, 11);
  const KinematicsResult r = sweep(m, "lower_arm_fr.angle", "fr", -0.1, 0.1, 11);
  ASSERT_TRUE(l.has_kingpin && r.has_kingpin);
  // The arms' revolute axes are both +x: the same angle moves the two wheels oppositely.
  for (size_t i = 0; i < l.points.size(); ++i) {
    const KinematicsPoint& a = l.points[i];
    const KinematicsPoint& b = r.points[l.points.size() - 1 - i];
    EXPECT_NEAR(a.travel, b.travel, 1e-6) << i;
    EXPECT_NEAR(a.camber, b.camber, 1e-6) << i;
    EXPECT_NEAR(a.half_track, b.half_track, 1e-6) << i;
    EXPECT_NEAR(a.roll_centre, b.roll_centre, 1e-5) << i;
    EXPECT_NEAR(a.kingpin, b.kingpin, 1e-6) << i;
    EXPECT_NEAR(a.caster, b.caster, 1e-6) << i;
  }
}

// At the reference configuration the kingpin axis is the line through the two ball joints'
// points of the model file (ground axes = bodywork axes there).
TEST(Kinematics, KingpinAxisIsTheBallJointsLine) {
  const Model m = loadModel(kCoach);
  const Joint* lo = nullptr;
  const Joint* up = nullptr;
  for (const Joint& j : m.joints) {
    if (j.name == "lower_ball_fl") lo = &j;
    if (j.name == "upper_ball_fl") up = &j;
  }
  ASSERT_TRUE(lo && up);
  const Eigen::Vector3d u = up->point - lo->point;
  // The reference configuration: the arm's own initial angle (0), a sweep through it.
  const KinematicsResult r = sweep(m, "lower_arm_fl.angle", "fl", -0.01, 0.01, 3);
  const KinematicsPoint& p = r.points[1];
  EXPECT_NEAR(p.q, 0.0, 1e-15);
  EXPECT_NEAR(p.travel, 0.0, 1e-12);
  EXPECT_NEAR(p.kingpin, std::atan2(-u.y(), u.z()), 1e-9);
  EXPECT_NEAR(p.caster, std::atan2(-u.x(), u.z()), 1e-9);
}

// The rear axle's carrier hangs on two link ball joints, left and right: not a kingpin.
TEST(Kinematics, RigidAxleLinksAreNotAKingpin) {
  const Model m = loadModel(kCoach);
  const KinematicsResult r = sweep(m, "axle.z", "rl_outer", -0.02, 0.02, 3);
  EXPECT_FALSE(r.has_kingpin);
  for (const KinematicsPoint& p : r.points) EXPECT_TRUE(std::isnan(p.kingpin));
}

// The wheel path in the side view: with both wishbones' inner axes inclined by θ (front end up),
// the wishbones swing in planes perpendicular to their axes, so the wheel centre's path turns by
// about θ: d(dx/dtravel) ≈ -tan θ (to 10 %: the upright also turns about its kingpin with bump
// steer); one axis alone turns it by less.
TEST(Kinematics, InclinedWishboneAxesTurnTheWheelPath) {
  const Model flat = loadModel(kCoach);
  for (double theta : {0.02, 0.04, -0.03}) {
    const Model tilted = loadModel(kCoach, {{"hp_la_incl", theta}, {"hp_ua_incl", theta}});
    const double a = sweep(flat, "lower_arm_fl.angle", "fl", -0.05, 0.05, 3).points[1].dx_dtravel;
    const double b = sweep(tilted, "lower_arm_fl.angle", "fl", -0.05, 0.05, 3).points[1].dx_dtravel;
    EXPECT_NEAR(b - a, -std::tan(theta), 0.1 * std::abs(std::tan(theta))) << theta;
  }
  // Inclining one axis of the pair alone turns the path by less than both together.
  const Model lower = loadModel(kCoach, {{"hp_la_incl", 0.04}});
  const double a = sweep(flat, "lower_arm_fl.angle", "fl", -0.05, 0.05, 3).points[1].dx_dtravel;
  const double l = sweep(lower, "lower_arm_fl.angle", "fl", -0.05, 0.05, 3).points[1].dx_dtravel;
  EXPECT_LT(l - a, 0.0);
  EXPECT_GT(l - a, -std::tan(0.04));
}

TEST(Kinematics, RefusedInputs) {
  const Model m = loadModel(kCoach);
  EXPECT_THROW(sweep(m, "no_joint.angle", "fl", -0.1, 0.1, 5), InputError);
  EXPECT_THROW(sweep(m, "pitman.angle", "fl", -0.1, 0.1, 5), InputError);   // driven
  EXPECT_THROW(sweep(m, "lower_arm_fl.angle", "xx", -0.1, 0.1, 5), InputError);
  EXPECT_THROW(sweep(m, "lower_arm_fl.angle", "fl", 0.1, -0.1, 5), InputError);
  EXPECT_THROW(sweep(m, "lower_arm_fl.angle", "fl", -0.1, 0.1, 1), InputError);
  // The wheel can be swept far enough that the loop opens: a numerical error naming the value.
  try {
    sweep(m, "lower_arm_fl.angle", "fl", -3.0, 3.0, 7);
    ADD_FAILURE() << "a loop that cannot close was accepted";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("lower_arm_fl.angle = "), std::string::npos) << e.what();
  } catch (const InputError&) {
  }
}

}  // namespace
}  // namespace camber
