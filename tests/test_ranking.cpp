// Parameter rankings (engine/sensitivity/ranking.hpp): the channel patterns, the raw and the
// change-from-start measures and the relative column, on sensitivity histories whose maxima are
// known, then on a model whose free length moves only the static configuration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/core/errors.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/sensitivity/ranking.hpp"
#include "test_support.hpp"

namespace camber {
namespace {

TEST(Ranking, ChannelPatterns) {
  EXPECT_TRUE(channelMatches("vehicle.cg.ay", "vehicle.cg.ay"));
  EXPECT_FALSE(channelMatches("vehicle.cg.ay", "vehicle.cg.ayx"));
  EXPECT_FALSE(channelMatches("vehicle.cg.a", "vehicle.cg.ay"));
  EXPECT_TRUE(channelMatches("tire.*.fz", "tire.rl_inner.fz"));
  EXPECT_FALSE(channelMatches("tire.*.fz", "tire.rl_inner.fy"));
  EXPECT_TRUE(channelMatches("q.*", "q.chassis.z"));
  EXPECT_FALSE(channelMatches("q.*", "qd.chassis.z"));
  EXPECT_TRUE(channelMatches("*", ""));
  EXPECT_TRUE(channelMatches("*.z*", "pos.a.z.z"));
  EXPECT_TRUE(channelMatches("a*b*c", "aXbYbZc"));
  EXPECT_FALSE(channelMatches("a*b*c", "aXbYbZ"));
}

// Two parameters, two channels with known histories: y1 starts at 1 and barely moves, y2 starts
// at 0 and swings; dy/db of p1 is large and constant on y1 (a static offset), of p2 small but
// growing on y2.
struct Synthetic {
  Model m;
  SensitivityResult r;
  Synthetic() {
    m.parameters.push_back(Parameter{"p1", "N/m", "", 2.0, 1.0, 3.0, true});  // span 2
    m.parameters.push_back(Parameter{"p2", "m", "", 0.5, 0.0, 1.0, true});    // span 1
    r.params = {0, 1};
    r.names = {"q.a.z", "vehicle.cg.ay", "tire.fl.fz"};
    r.units = {"m", "m/s²", "N"};
    const int n = 11;
    Channel t{"t", "s", {}}, y1{"q.a.z", "m", {}}, y2{"vehicle.cg.ay", "m/s²", {}}, fz{"tire.fl.fz", "N", {}};
    r.values.assign(2, std::vector<std::vector<double>>(3));
    for (int k = 0; k < n; ++k) {
      const double tk = 0.1 * k;
      t.values.push_back(tk);
      y1.values.push_back(1.0 + 1e-3 * tk);
      y2.values.push_back(2.0 * std::sin(tk));
      fz.values.push_back(0.0);  // a channel that sits at zero: no relative value
      r.values[0][0].push_back(5.0);       // dy1/dp1: static, constant
      r.values[0][1].push_back(0.1 * tk);  // dy2/dp1
      r.values[0][2].push_back(1e-3);
      r.values[1][0].push_back(-0.2 * tk);  // dy1/dp2: grows
      r.values[1][1].push_back(3.0 * tk);   // dy2/dp2
      r.values[1][2].push_back(0.0);
    }
    r.simulation.channels = {t, y1, y2, fz};
  }
};

TEST(Ranking, RawMeasureOnCoordinatesIsThePapersTable) {
  Synthetic s;
  const auto rank = rankParameters(s.m, s.r);
  ASSERT_EQ(rank.size(), 2u);
  EXPECT_EQ(rank[0].name, "p1");  // |5 * 2| = 10 against |-0.2 * 1 * 1| = 0.2
  EXPECT_DOUBLE_EQ(rank[0].normalised, 10.0);
  EXPECT_DOUBLE_EQ(rank[0].raw, 5.0);
  EXPECT_EQ(rank[0].coordinate, "q.a.z");
  EXPECT_EQ(rank[0].channel_unit, "m");
  EXPECT_DOUBLE_EQ(rank[0].time, 0.0);  // the first sample of the constant maximum
  // The relative column is on the printed channel: b / max|y| * dy/db = 2 / 1.001 * 5.
  EXPECT_NEAR(rank[0].relative, 2.0 * 5.0 / 1.001, 1e-12);
  EXPECT_EQ(rank[1].name, "p2");
  EXPECT_NEAR(rank[1].normalised, 0.2, 1e-12);
  EXPECT_NEAR(rank[1].time, 1.0, 1e-12);
}

TEST(Ranking, ChangeFromStartLeavesOutTheStaticOffset) {
  Synthetic s;
  RankOptions o;
  o.measure = RankMeasure::Change;
  const auto rank = rankParameters(s.m, s.r, o);
  // p1's coordinate sensitivity is a constant offset: change 0. p2's grows to -0.2.
  EXPECT_EQ(rank[0].name, "p2");
  EXPECT_NEAR(rank[0].normalised, 0.2, 1e-12);
  EXPECT_NEAR(rank[0].raw, -0.2, 1e-12);
  // Relative to the channel's own largest change, 1e-3: (0.5 / 1e-3) * 0.2.
  EXPECT_NEAR(rank[0].relative, 0.5 * 0.2 / 1e-3, 1e-6);
  EXPECT_EQ(rank[1].name, "p1");
  EXPECT_EQ(rank[1].normalised, 0.0);
}

TEST(Ranking, ByChosenChannelsAndPatterns) {
  Synthetic s;
  RankOptions o;
  o.channels = {"vehicle.cg.ay"};
  auto rank = rankParameters(s.m, s.r, o);
  EXPECT_EQ(rank[0].name, "p2");  // 3 * 1 * 1 = 3 against 0.1 * 1 * 2 = 0.2
  EXPECT_NEAR(rank[0].normalised, 3.0, 1e-12);
  EXPECT_EQ(rank[0].coordinate, "vehicle.cg.ay");
  EXPECT_EQ(rank[0].channel_unit, "m/s²");
  EXPECT_NEAR(rank[0].relative, 0.5 * 3.0 / (2.0 * std::sin(1.0)), 1e-12);  // max |2 sin t| on [0, 1 s]
  o.channels = {"tire.*"};
  rank = rankParameters(s.m, s.r, o);
  EXPECT_EQ(rank[0].name, "p1");
  EXPECT_TRUE(std::isnan(rank[0].relative)) << "a channel at zero has no relative sensitivity";
  o.channels = {"tire.*.mz"};
  EXPECT_THROW(rankParameters(s.m, s.r, o), InputError);
}

// The relative value near zero: a channel whose scale is under the noise floor gets none.
TEST(Ranking, RelativeSensitivityIsGuardedAtTheNoiseFloor) {
  Synthetic s;
  RankOptions o;
  o.measure = RankMeasure::Change;
  o.noise_floor = 1e-2;  // above y1's whole change (1e-3)
  const auto rank = rankParameters(s.m, s.r, o);
  EXPECT_EQ(rank[0].name, "p2");
  EXPECT_TRUE(std::isnan(rank[0].relative));
}

// The coordinates a vehicle's run accumulates (the bodywork's ground x, y, heading and the wheels'
// spin angles): the coach's seven, none for a mechanism; by change from t = 0 the coordinate
// ranking takes the yaw rate for the heading and leaves the ground position and the spin angles
// out, the raw (paper's) ranking keeps the coordinates themselves.
TEST(Ranking, AccumulatingCoordinatesAreRankedByTheirRatesOnChange) {
  const Model coach = loadModel(std::string(CAMBER_SOURCE_DIR) + "/models/coach/coach.json");
  auto names = [&](const std::vector<int>& ks) {
    std::vector<std::string> out;
    for (int k : ks) out.push_back(coach.coordName(k));
    std::sort(out.begin(), out.end());
    return out;
  };
  const AccumulatingCoordinates acc = accumulatingCoordinates(coach);
  EXPECT_EQ(names(acc.position), (std::vector<std::string>{"chassis.x", "chassis.y"}));
  EXPECT_EQ(names(acc.spin), (std::vector<std::string>{"spin_fl.angle", "spin_fr.angle", "spin_rl.angle", "spin_rr.angle"}));
  EXPECT_EQ(coach.coordName(acc.heading), "chassis.yaw");
  const AccumulatingCoordinates none =
      accumulatingCoordinates(loadModel(std::string(CAMBER_SOURCE_DIR) + "/models/benchmarks/a01-pendulum.json"));
  EXPECT_TRUE(none.position.empty() && none.spin.empty() && none.heading < 0);

  SensitivityResult r;
  r.params = {0, 1, 2};
  r.names = {"q.chassis.y", "qd.chassis.y", "q.chassis.z", "q.spin_fl.angle", "qd.spin_fl.angle", "q.chassis.yaw",
             "qd.chassis.yaw"};
  r.units = {"m", "m/s", "m", "rad", "rad/s", "rad", "rad/s"};
  Channel t{"t", "s", {}};
  r.values.assign(3, std::vector<std::vector<double>>(r.names.size()));
  for (int k = 0; k <= 20; ++k) {
    const double tk = 0.3 * k;
    t.values.push_back(tk);
    // p0: a path offset growing like t² (its ground rate like t) and a ride height change;
    // p1: a spin angle and its rate growing; p2: a heading growing like t²,
    // its rate like t.
    const double row0[] = {10 * tk * tk, 20 * tk, 0.01 * tk, 0.0, 0.0, 0.0, 0.0};
    const double row1[] = {0.0, 0.0, 1e-3 * tk, 5 * tk, 5.0 + tk, 0.0, 0.0};
    const double row2[] = {0.0, 0.0, 0.0, 0.0, 0.0, 3 * tk * tk, 6 * tk};
    for (size_t c = 0; c < r.names.size(); ++c) {
      r.values[0][c].push_back(row0[c]);
      r.values[1][c].push_back(row1[c]);
      r.values[2][c].push_back(row2[c]);
    }
  }
  r.simulation.channels = {t};
  RankOptions o;
  o.measure = RankMeasure::Change;
  const auto rank = rankParameters(coach, r, o);
  ASSERT_EQ(rank.size(), 3u);
  for (const RankEntry& e : rank) {
    if (e.param == 0) {
      EXPECT_EQ(e.coordinate, "q.chassis.z");  // neither the ground position nor its rate
      EXPECT_NEAR(e.raw, 0.06, 1e-12);
    }
    if (e.param == 1) {
      EXPECT_EQ(e.coordinate, "q.chassis.z");  // neither the spin angle nor its rate
      EXPECT_NEAR(e.raw, 6e-3, 1e-12);
    }
    if (e.param == 2) {
      EXPECT_EQ(e.coordinate, "qd.chassis.yaw");  // the yaw rate, not the heading
      EXPECT_EQ(e.channel_unit, "rad/s");
      EXPECT_NEAR(e.raw, 36.0, 1e-9);
    }
  }
  o.measure = RankMeasure::Raw;
  for (const RankEntry& e : rankParameters(coach, r, o)) {
    if (e.param == 0) {
      EXPECT_EQ(e.coordinate, "q.chassis.y");  // the paper's ranking is unchanged
    }
  }
  // Channels named explicitly are ranked as named.
  o.measure = RankMeasure::Change;
  o.channels = {"q.chassis.y"};
  EXPECT_EQ(rankParameters(coach, r, o).front().coordinate, "q.chassis.y");
}

}  // namespace
}  // namespace camber
