// Random road profiles after ISO 8608 (engine/road/road.hpp, RoadProfile): the spectrum through
// its two moments (height and slope variance against the PSD's integrals), the classes, seeds
// and independent tracks, the table against the direct sum, the fades, AD, the JSON errors, and
// the coach driving over a class B road.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/core/errors.hpp"
#include "engine/core/scalar.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/optimization/objectives.hpp"
#include "engine/road/road.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

RoadProfileSpec longB(unsigned long long seed = 3) {
  RoadProfileSpec s;
  s.road_class = std::string(1, 'B');
  s.gd0 = iso8608ClassGd0("B");
  s.seed = seed;
  s.x_start = 0.0;
  s.length = 2000.0;
  s.ramp = 5.0;
  s.n_min = 0.1;
  s.n_max = 2.83;
  return s;
}

// Mean square of f over [a, b] sampled at step h.
template <class F>
double meanSquare(double a, double b, double h, F&& f) {
  double s = 0;
  size_t n = 0;
  for (double x = a; x < b; x += h, ++n) s += f(x) * f(x);
  return s / static_cast<double>(n);
}

// G_d(n) = G0 (n / n0)^-2: ∫ G dn = G0 n0² (1/n_min - 1/n_max); the slope's PSD (2π n)² G is
// white, ∫ = (2π)² G0 n0² (n_max - n_min). Both moments together check level and exponent.
TEST(RoadProfile, HeightAndSlopeVarianceMatchThePsd) {
  const RoadProfileSpec s = longB();
  const RoadProfile p(s);
  const double n0 = 0.1, G0 = s.gd0;
  const double var_h = G0 * n0 * n0 * (1 / s.n_min - 1 / s.n_max);
  const double var_s = 4 * M_PI * M_PI * G0 * n0 * n0 * (s.n_max - s.n_min);
  EXPECT_NEAR(p.rms() * p.rms(), var_h, 1e-3 * var_h);  // the discrete sum
  for (int track : {0, 1}) {
    auto h = [&](double x) { double v, d, dd; p.exact(track, x, v, d, dd); return v; };
    auto slope = [&](double x) { double v, d, dd; p.exact(track, x, v, d, dd); return d; };
    EXPECT_NEAR(meanSquare(10.0, 1990.0, 0.05, h), var_h, 0.05 * var_h) << "track " << track;
    EXPECT_NEAR(meanSquare(10.0, 1990.0, 0.02, slope), var_s, 0.05 * var_s) << "track " << track;
  }
  // The classes scale G_d(n0) by 4 each, the heights by 2.
  for (const auto& [cls, ratio] : {std::pair{"A", 0.5}, std::pair{"C", 2.0}, std::pair{"D", 4.0}}) {
    RoadProfileSpec c = s;
    c.road_class = cls;
    c.gd0 = iso8608ClassGd0(cls);
    c.length = 20.0;
    EXPECT_NEAR(RoadProfile(c).rms(), ratio * p.rms(), 1e-12) << cls;
  }
  EXPECT_DOUBLE_EQ(iso8608ClassGd0("A"), 16e-6);
  EXPECT_DOUBLE_EQ(iso8608ClassGd0("C"), 256e-6);
  EXPECT_DOUBLE_EQ(iso8608ClassGd0("H"), 16e-6 * std::pow(4.0, 7));
  EXPECT_THROW(iso8608ClassGd0("I"), std::invalid_argument);
}

// The same seed gives the same road; another seed another road; the two tracks are independent.
TEST(RoadProfile, SeedsAndTracks) {
  const RoadProfile a(longB(3)), b(longB(3)), c(longB(4));
  double same = 0, diff = 0, lr = 0, ll = 0, rr = 0;
  for (double x = 10; x < 1990; x += 0.37) {
    double ha, hb, hc, hr, d, dd;
    a.exact(0, x, ha, d, dd);
    b.exact(0, x, hb, d, dd);
    c.exact(0, x, hc, d, dd);
    a.exact(1, x, hr, d, dd);
    same = std::max(same, std::abs(ha - hb));
    diff = std::max(diff, std::abs(ha - hc));
    lr += ha * hr;
    ll += ha * ha;
    rr += hr * hr;
  }
  EXPECT_EQ(same, 0.0);
  EXPECT_GT(diff, a.rms());
  EXPECT_LT(std::abs(lr) / std::sqrt(ll * rr), 0.1);  // correlation of left and right
}

// The table (quintic Hermite on 1/(20 n_max) spacing) against the direct sum; the tracks at
// y = ±half_track, linear in y; flat and C2 at the fades' ends.
TEST(RoadProfile, TableMatchesTheSumAndTheTracks) {
  RoadProfileSpec s = longB();
  s.n_min = 0.011;
  s.length = 300.0;
  s.x_start = 20.0;
  s.half_track = 0.9;
  const RoadProfile p(s);
  Road road;
  road.profile = std::make_shared<const RoadProfile>(s);
  const double slope_rms = 2 * M_PI * std::sqrt(s.gd0 * 0.01 * (s.n_max - s.n_min));
  double eh = 0, ex = 0, exx = 0, curv = 0;
  for (double x = 20.001; x < 320.0; x += 0.0731) {
    double hl, hlx, hlxx, hr, hrx, hrxx;
    p.exact(0, x, hl, hlx, hlxx);
    p.exact(1, x, hr, hrx, hrxx);
    const RoadLocal<double> L = road.local(x, 0.9), R = road.local(x, -0.9), C = road.local(x, 0.3);
    eh = std::max({eh, std::abs(L.h - hl), std::abs(R.h - hr)});
    ex = std::max({ex, std::abs(L.hx - hlx), std::abs(R.hx - hrx)});
    exx = std::max({exx, std::abs(L.hxx - hlxx), std::abs(R.hxx - hrxx)});
    curv = std::max(curv, std::abs(hlxx));
    EXPECT_NEAR(C.hy, (hl - hr) / 1.8, 1e-9);
    EXPECT_NEAR(C.h, 0.5 * (hl + hr) + 0.3 / 0.9 * 0.5 * (hl - hr), 1e-9);
  }
  EXPECT_LT(eh, 1e-7 * p.rms());
  EXPECT_LT(ex, 1e-6 * slope_rms);
  EXPECT_LT(exx, 1e-4 * curv);
  // Flat outside, and height, slope and curvature going to zero at both ends.
  for (double x : {0.0, 19.99, 320.01, 1e4}) EXPECT_EQ(road.local(x, 0.5).h, 0.0);
  EXPECT_TRUE(road.flatBetween(0.0, 19.5));
  EXPECT_FALSE(road.flatBetween(19.5, 20.5));
  for (double x : {20.0 + 1e-4, 320.0 - 1e-4}) {
    const RoadLocal<double> r = road.local(x, 0.5);
    EXPECT_LT(std::abs(r.h), 1e-9);
    EXPECT_LT(std::abs(r.hx), 1e-6);
    EXPECT_LT(std::abs(r.hxx), 2e-3);
  }
}

// The forward AD type through the table: d h(x(b), y(b)) against the table's own slopes.
TEST(RoadProfile, ForwardDerivatives) {
  Road road;
  road.profile = std::make_shared<const RoadProfile>(longB());
  for (double xv : {12.3, 40.0, 333.3}) {
    FwdNarrow x(xv), y(0.4);
    x.derivatives().setZero();
    y.derivatives().setZero();
    x.derivatives()(0) = 1.0;
    y.derivatives()(1) = 1.0;
    const RoadLocal<FwdNarrow> r = road.local(x, y);
    const RoadLocal<double> d = road.local(xv, 0.4);
    EXPECT_DOUBLE_EQ(value(r.h), d.h);
    EXPECT_NEAR(r.h.derivatives()(0), d.hx, 1e-12);
    EXPECT_NEAR(r.h.derivatives()(1), d.hy, 1e-12);
    EXPECT_NEAR(r.hx.derivatives()(0), d.hxx, 1e-9);
  }
}

void expectRoadError(const nlohmann::json& profile, const std::string& fragment) {
  nlohmann::json road = {{"mu", 1.0}, {"profile", profile}};
  try {
    parseRoadJson(road, "m.json", "/road");
    ADD_FAILURE() << "no error for " << road.dump();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("m.json"), std::string::npos) << e.what();
  }
}

TEST(RoadProfile, JsonErrors) {
  expectRoadError({{"class", "Z"}}, "/road/profile/class");
  expectRoadError({{"class", "B"}, {"gd0", 1e-5}}, "one of them");
  expectRoadError(nlohmann::json::object(), "one of them");
  expectRoadError({{"class", "B"}, {"n_min", 1.0}, {"n_max", 0.5}}, "/road/profile/n_max");
  expectRoadError({{"class", "B"}, {"length", 8.0}, {"ramp", 5.0}}, "/road/profile/length");
  expectRoadError({{"class", "B"}, {"seed", -1}}, "/road/profile/seed");
  expectRoadError({{"class", "B"}, {"components", 2.5}}, "/road/profile/components");
  expectRoadError({{"class", "B"}, {"roughness", 1}}, "/road/profile/roughness");
  expectRoadError({{"class", "B"}, {"length", 5000.0}}, "at most 2e6");
  expectRoadError({{"class", "B"}, {"n_min", 1e-9}}, "/road/profile/n_min");
  const Road r = parseRoadJson({{"profile", {{"class", "C"}, {"seed", 9}}}}, "m.json", "/road");
  ASSERT_TRUE(r.profile);
  EXPECT_DOUBLE_EQ(r.profile->spec().gd0, 256e-6);
  EXPECT_EQ(r.profile->spec().seed, 9u);
}

// The coach over the bundled class B road at 80 km/h: a comfort objective at the seat that
// grows with the road class as its amplitude does (the suspension is linear enough: class C
// doubles the profile's r.m.s., and the weighted acceleration by 1.8-2.2).
TEST(RoadProfile, CoachOverAClassBRoad) {
  const Model coach = loadModel(std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json");
  Maneuver man = loadManeuver(std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/random-road-b.json");
  man.t_end = 3.0;
  const Evaluation b = evaluateManeuver(applyManeuver(coach, man), man, {});
  nlohmann::json doc = JsonIn::parseFile(std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/random-road-b.json");
  doc["road"]["profile"]["class"] = "C";
  doc["t_end"] = 3.0;
  const Maneuver c_man = parseManeuver(doc, "c.json", "");
  const Evaluation c = evaluateManeuver(applyManeuver(coach, c_man), c_man, {});
  EXPECT_GT(b.objective.value, 0.05);
  EXPECT_GT(c.objective.value / b.objective.value, 1.8);
  EXPECT_LT(c.objective.value / b.objective.value, 2.2);
  EXPECT_LT(b.contact.value, 0.0);  // every tire keeps its load on a class B road
}

// The exact gradient through the road profile, the tires and the ISO filter: d a_w / d l0_f over
// the first second on the class B road against central differences of whole runs at rtol 1e-11
// (relative steps 1e-2, 1e-3, 3e-4 give 9.4e-4, 8.8e-5, 1.9e-6 relative differences: truncation,
// falling with the step squared; c1_f agrees to 1.5e-7 at 1e-3).
TEST(RoadProfile, CoachComfortGradientOverTheRoadMatchesFiniteDifferences) {
  const std::string file = std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json";
  Maneuver man = loadManeuver(std::string(CAMBER_SOURCE_DIR) + "/models/maneuvers/random-road-b.json");
  man.t_end = 1.0;
  man.integrator.rtol = 1e-9;
  man.integrator.atol = 1e-11;
  Maneuver fd = man;
  fd.integrator.rtol = 1e-11;
  fd.integrator.atol = 1e-13;
  const Model m = applyManeuver(loadModel(file), man);
  const std::vector<int> sel = selectParameters(m, {"l0_f"});
  const Evaluation ad = evaluateManeuver(m, man, sel);
  const double b = m.parameters[static_cast<size_t>(sel[0])].value, h = 3e-4 * b;
  const Evaluation ep = evaluateManeuver(applyManeuver(loadModel(file, {{"l0_f", b + h}}), fd), fd, {});
  const Evaluation em = evaluateManeuver(applyManeuver(loadModel(file, {{"l0_f", b - h}}), fd), fd, {});
  const double central = (ep.objective.value - em.objective.value) / (2 * h);
  EXPECT_NEAR(ad.objective.gradient[0], central, 2e-5 * std::abs(central));
  EXPECT_GT(std::abs(central), 0.1);
}

}  // namespace
}  // namespace camber
