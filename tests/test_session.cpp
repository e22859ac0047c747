// The engine's façade for front ends (engine/session): editable project documents validated by
// the project loader, maneuver runs, and runs that a second thread cancels or watches.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <thread>

#include "engine/session/session.hpp"

namespace camber::session {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

const std::string kSource = CAMBER_SOURCE_DIR;
const std::string kQuickstart = kSource + "/models/projects/quickstart.json";

std::string tempDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("camber-session-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// The bundled project with the step steer shortened to `t_end` (inline maneuver).
ProjectDocument shortSteer(double t_end) {
  ProjectDocument d = ProjectDocument::open(kQuickstart);
  Json m = d.maneuver(0);
  m["t_end"] = t_end;
  if (t_end < 6.0) {  // an earlier steer: 2 s of steady state remain (the loader's rule)
    m["steering"]["t0"] = 0.1;
    m["transient"] = {{"t0", 0.1}, {"t1", 1.6}};
  }
  d.setManeuver(0, m);
  return d;
}

TEST(ProjectDocument, OpensTheBundledProjectAndSavesItsOwnHash) {
  const ProjectDocument d = ProjectDocument::open(kQuickstart);
  EXPECT_EQ(d.maneuverCount(), 2u);
  EXPECT_EQ(d.maneuverKind(0), "step_steer");
  EXPECT_EQ(d.maneuverKind(1), "speed_bumps");
  EXPECT_EQ(d.studyNames(), (std::vector<std::string>{"map", "minimax"}));
  // The project in memory is the project of its saved text: same studies, same hash.
  const std::string dir = tempDir("hash");
  ProjectDocument moved = d;
  moved.setFile(dir + "/copy.json");
  writeText(moved.file(), moved.text());
  const Project from_file = loadProject(moved.file());
  const Project from_doc = moved.project();
  EXPECT_EQ(from_file.hash, from_doc.hash);
  EXPECT_EQ(from_file.model_file, loadProject(kQuickstart).model_file);  // relative paths rewritten
  ASSERT_EQ(from_file.maneuvers.size(), 2u);
  EXPECT_EQ(from_file.maneuvers[1].source, loadProject(kQuickstart).maneuvers[1].source);
}

TEST(ProjectDocument, RefusesABrokenProjectWithTheLoadersMessage) {
  const std::string dir = tempDir("broken");
  Json j = Json::parse(std::ifstream(kQuickstart));
  j["model"] = kSource + "/models/coach/coach.json";
  j["maneuvers"] = {{{"file", kSource + "/models/maneuvers/step-steer.json"}}};
  j["studies"][0]["points"] = -3;
  writeText(dir + "/p.json", j.dump(2));
  try {
    ProjectDocument::open(dir + "/p.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("p.json"), std::string::npos) << w;
    EXPECT_NE(w.find("/studies/0/points"), std::string::npos) << w;
  }
  writeText(dir + "/q.json", "{\"format\": \"camber-project/1\", ");
  EXPECT_THROW(ProjectDocument::open(dir + "/q.json"), InputError);
}

TEST(ProjectDocument, ParameterEditsAreValidatedByTheModelLoader) {
  ProjectDocument d = ProjectDocument::open(kQuickstart);
  const Json before = d.json();
  const auto rows = d.parameters();
  ASSERT_EQ(rows.size(), d.model().parameters.size());
  auto row = [&](const std::string& n) {
    for (const ParameterRow& r : d.parameters())
      if (r.name == n) return r;
    ADD_FAILURE() << "no row " << n;
    return ParameterRow{};
  };
  const ParameterRow l0 = row("l0_f");
  EXPECT_TRUE(l0.design_variable);
  EXPECT_FALSE(l0.overridden);
  EXPECT_EQ(l0.unit, "m");
  EXPECT_NEAR(l0.lower, 0.5 * l0.model_value, 1e-15);
  EXPECT_NEAR(l0.upper, 1.5 * l0.model_value, 1e-15);
  for (double v : {0.9, 1.1, 1.4}) {
    d.setValue("l0_f", v * l0.model_value);
    EXPECT_TRUE(row("l0_f").overridden);
    EXPECT_DOUBLE_EQ(row("l0_f").value, v * l0.model_value);
    EXPECT_DOUBLE_EQ(d.project().overrides.at("l0_f"), v * l0.model_value);
  }
  // Refused edits name the JSON pointer they would write and leave the document as it was.
  const Json edited = d.json();
  struct Bad {
    std::string name;
    double value;
    std::string expect;
  };
  for (const Bad& b : {Bad{"l0_f", -0.1, "free length must be positive"}, Bad{"k_f", -1.0, "stiffness must not be negative"},
                       Bad{"l0_f", std::nan(""), "finite"}, Bad{"l0_f", INFINITY, "finite"},
                       Bad{"no_such", 1.0, "unknown parameter"}}) {
    try {
      d.setValue(b.name, b.value);
      ADD_FAILURE() << b.name << " = " << b.value << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(b.expect), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("/set/" + b.name), std::string::npos) << e.what();
    }
    EXPECT_EQ(d.json(), edited);
  }
  d.clearValue("l0_f");
  EXPECT_EQ(d.json(), before);
  EXPECT_THROW(d.setBounds("l0_f", 0.3, 0.2), InputError);
  EXPECT_THROW(d.setBounds("l0_f", 0.1, INFINITY), InputError);
  d.setBounds("k_f", 1e5, 4e5);
  d.setDesignVariable("k_f", true);
  EXPECT_TRUE(row("k_f").design_variable);
  EXPECT_TRUE(row("k_f").bounds_overridden);
  EXPECT_DOUBLE_EQ(row("k_f").lower, 1e5);
  EXPECT_EQ(d.project().design.names.back(), "k_f");
  d.setDesignVariable("k_f", false);
  EXPECT_EQ(d.project().design.names, (std::vector<std::string>{"l0_f", "l0_r"}));
}

TEST(ProjectDocument, ADesignPointBecomesTheProjectsValuesWithItsBoundsKept) {
  ProjectDocument d = ProjectDocument::open(kQuickstart);
  const auto rows = d.parameters();
  const Json results = {{"design_variables",
                         {{{"name", "l0_f"}, {"lower", 0.1}, {"upper", 0.3}}, {{"name", "l0_r"}, {"lower", 0.2}, {"upper", 0.4}}}}};
  const Json point = {{"x", {0.25, 0.75}}, {"b", {0.15, 0.35}}, {"status", "ok"}};
  d.applyDesignPoint(results, point);
  const Project p = d.project();
  EXPECT_DOUBLE_EQ(p.overrides.at("l0_f"), 0.15);
  EXPECT_DOUBLE_EQ(p.overrides.at("l0_r"), 0.35);
  EXPECT_DOUBLE_EQ(p.design.bounds.at("l0_f").first, 0.1);
  EXPECT_DOUBLE_EQ(p.design.bounds.at("l0_r").second, 0.4);
  // A point that does not fit the results changes nothing.
  const Json before = d.json();
  EXPECT_THROW(d.applyDesignPoint(results, Json{{"b", {0.1}}}), InputError);
  EXPECT_THROW(d.applyDesignPoint(results, Json{{"b", {-1.0, 0.3}}}), InputError);  // a negative free length
  EXPECT_EQ(d.json(), before);
}

TEST(ProjectDocument, ManeuverEditsAreValidatedAndBecomeInline) {
  ProjectDocument d = ProjectDocument::open(kQuickstart);
  const Json before = d.json();
  Json m = d.maneuver(1);
  EXPECT_EQ(m["type"], "speed_bumps");
  Json bad = m;
  bad["speed"] = "fast";
  EXPECT_THROW(d.setManeuver(1, bad), InputError);
  bad = m;
  bad["t_end"] = -1.0;
  try {
    d.setManeuver(1, bad);
    FAIL() << "negative t_end accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/maneuvers/1/inline"), std::string::npos) << e.what();
  }
  EXPECT_EQ(d.json(), before);
  m["speed"] = 10.0;
  d.setManeuver(1, m);
  EXPECT_TRUE(d.json()["maneuvers"][1].contains("inline"));
  EXPECT_DOUBLE_EQ(d.project().maneuvers[1].maneuver.speed, 10.0);
}

TEST(ProjectDocument, NewProjectFromAModelRunsAsItIs) {
  const std::string dir = tempDir("new");
  ProjectDocument d = ProjectDocument::fromModel(kSource + "/models/coach/coach.json",
                                                 {kSource + "/models/maneuvers/step-steer.json"}, dir + "/new.json");
  const Project p = d.project();
  EXPECT_EQ(p.maneuvers.size(), 1u);
  EXPECT_EQ(p.studies.size(), 1u);
  EXPECT_FALSE(p.design.names.empty());
  EXPECT_EQ(d.json()["model"], fs::relative(kSource + "/models/coach/coach.json", dir).generic_string());
}

TEST(Runs, AManeuverRunEndsAtItsEndTimeWithUnits) {
  for (double t_end : {2.4, 3.1}) {
    const Project p = shortSteer(t_end).project();
    const ManeuverRun r = runManeuver(p, 0);
    EXPECT_EQ(r.kind, "step_steer");
    ASSERT_FALSE(r.result.channels.empty());
    EXPECT_EQ(r.result.channels[0].name, "t");
    EXPECT_NEAR(r.result.channels[0].values.back(), t_end, 1e-12);
    const Channel* ay = r.result.find("vehicle.ay");
    ASSERT_NE(ay, nullptr);
    EXPECT_EQ(ay->unit, "m/s²");
    EXPECT_GT(r.cpu_seconds, 0.0);
    EXPECT_FALSE(r.model.bodies.empty());
  }
  EXPECT_THROW(runManeuver(shortSteer(2.5).project(), 7), InputError);
}

// Progress reports: fractions in [0, 1], never decreasing within one run, ending at 1.
TEST(Runs, ProgressIsMonotoneAndEndsAtOne) {
  const Project p = shortSteer(2.5).project();
  for (double interval : {0.0, 0.01}) {
    RunControl c;
    c.progress_interval = interval;
    std::vector<double> seen;
    std::string last;
    c.on_progress = [&](double f, const std::string& note) {
      seen.push_back(f);
      last = note;
    };
    runManeuver(p, 0, &c);
    ASSERT_GE(seen.size(), 2u);
    for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1] - 1e-12);
    for (double f : seen) EXPECT_TRUE(f >= 0.0 && f <= 1.0) << f;
    EXPECT_DOUBLE_EQ(seen.back(), 1.0);
    EXPECT_NE(last.find(p.maneuvers[0].maneuver.name), std::string::npos) << last;
  }
}

// Cancel from another thread: the run ends with Cancelled within 0.2 s, at several moments of
// a long run (during the equilibrium, early, late) and for a plain run, a sensitivity run and
// a study.
double cancelLatency(const std::function<void(RunControl*)>& run, double after) {
  RunControl c;
  auto t_cancel = std::make_shared<Clock::time_point>();
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::duration<double>(after));
    *t_cancel = Clock::now();
    c.cancel();
  });
  bool cancelled = false;
  try {
    run(&c);
  } catch (const Cancelled&) {
    cancelled = true;
  }
  const auto t_end = Clock::now();
  canceller.join();
  EXPECT_TRUE(cancelled) << "the run finished before the cancel at " << after << " s";
  const double latency = std::chrono::duration<double>(t_end - *t_cancel).count();
  std::printf("cancel %.2f s after the start: stopped %.4f s later\n", after, latency);
  return latency;
}

TEST(Runs, CancelStopsAPlainRunWithinAFifthOfASecond) {
  // Long enough that the last cancel comes well before the end: the plain run passed 150 times
  // real time (a 120 s maneuver ended within 0.8 s), so 600 s, sampled every 0.05 s.
  ProjectDocument d = shortSteer(600.0);
  Json m = d.maneuver(0);
  m["dt_out"] = 0.05;
  d.setManeuver(0, m);
  const Project p = d.project();
  for (double after : {0.0, 0.05, 0.3, 0.8}) {
    const double lat = cancelLatency([&](RunControl* c) { runManeuver(p, 0, c); }, after);
    EXPECT_LT(lat, 0.2) << "cancel at " << after << " s took " << lat << " s";
  }
}

TEST(Runs, CancelStopsSensitivityRunsAndStudies) {
  ProjectDocument d = shortSteer(60.0);
  const Project p = d.project();
  const double lat_s = cancelLatency([&](RunControl* c) { runSensitivity(p, {"l0_f", "l0_r"}, 1, c); }, 0.5);
  EXPECT_LT(lat_s, 0.2);
  const double lat_map = cancelLatency([&](RunControl* c) { runStudy(p, "map", c); }, 0.5);
  EXPECT_LT(lat_map, 0.2);
  const double lat_opt = cancelLatency([&](RunControl* c) { runStudy(p, "minimax", c); }, 0.5);
  EXPECT_LT(lat_opt, 0.2);
  EXPECT_THROW(runStudy(p, "no-such-study"), InputError);
}

TEST(Runs, ASensitivityRunIsAResultsDocumentWithTheRanking) {
  ProjectDocument d = shortSteer(2.4);
  Json bumps = d.maneuver(1);
  bumps["t_end"] = 1.0;
  d.setManeuver(1, bumps);
  const Json r = runSensitivity(d.project(), {"l0_f", "k_f"}, 1);
  ASSERT_TRUE(r.contains("studies"));
  ASSERT_EQ(r["studies"].size(), 1u);
  const Json& s = r["studies"][0];
  EXPECT_EQ(s["kind"], "sensitivity");
  ASSERT_EQ(s["maneuvers"].size(), 2u);
  for (const Json& m : s["maneuvers"]) {
    ASSERT_EQ(m["ranking"].size(), 2u) << m.dump();
    EXPECT_GE(m["ranking"][0]["normalised"].get<double>(), m["ranking"][1]["normalised"].get<double>());
    EXPECT_FALSE(m["histories"].empty());
  }
}

}  // namespace
}  // namespace camber::session
