// `camber run` as a user runs it on the coach: files written, a run killed part-way and resumed
// gives the results of an uninterrupted run, --jobs 1 and --jobs 2 give the same numbers, and bad
// input exits 2 with the file and what was expected.
#include <gtest/gtest.h>

#include "tests/cli_support.hpp"

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using camber::test::kCamber;
const std::string kModels = std::string(CAMBER_SOURCE_DIR) + "/models/";

using camber::test::CliRun;
using camber::test::readFile;
using camber::test::run;

// A small coach study: a short step steer (inline) and a 6-point sweep of l0_f, l0_r around the
// initial design (bounds 0.9-1.1 x, where every design has an equilibrium).
std::string writeProject(const std::string& dir) {
  fs::create_directories(dir);
  nlohmann::json steer = nlohmann::json::parse(readFile(kModels + "maneuvers/step-steer.json"));
  steer["t_end"] = 3.5;
  steer["transient"] = {{"t0", 1.0}, {"t1", 1.5}};
  const nlohmann::json p = {
      {"format", "camber-project/1"},
      {"name", "batch test"},
      {"model", kModels + "coach/coach.json"},
      {"maneuvers", {{{"inline", steer}}}},
      {"design", {{"parameters", {"l0_f", "l0_r"}}, {"default_bounds", {0.9, 1.1}}}},
      {"studies", {{{"kind", "sweep"}, {"name", "map"}, {"points", 6}}}},
      {"outputs", {{"figures", false}, {"html", false}}}};
  const std::string path = dir + "/project.json";
  std::ofstream(path) << p.dump(1);
  return path;
}

// results.json without what legitimately differs between runs (times, jobs, counts of what this
// process computed).
nlohmann::json comparable(const std::string& file) {
  nlohmann::json j = nlohmann::json::parse(readFile(file));
  std::function<void(nlohmann::json&)> strip = [&](nlohmann::json& v) {
    if (v.is_object()) {
      for (const char* k : {"seconds", "jobs", "executor", "evaluations_computed", "simulations"}) v.erase(k);
      for (auto& [k, x] : v.items()) strip(x);
    } else if (v.is_array()) {
      for (auto& x : v) strip(x);
    }
  };
  strip(j);
  return j;
}

long evaluationLines(const std::string& journal) {
  std::ifstream in(journal);
  long n = 0;
  for (std::string l; std::getline(in, l);) n += l.rfind("{\"evaluation\"", 0) == 0;
  return n;
}

TEST(Batch, KilledRunResumesToTheResultsOfAnUninterruptedOne) {
  const std::string base = ::testing::TempDir() + "/camber-batch";
  fs::remove_all(base);
  const std::string project = writeProject(base);

  // Uninterrupted, two worker processes.
  const CliRun full = run("run " + project + " --out " + base + "/full --jobs 2");
  ASSERT_EQ(full.code, 0) << full.out;
  for (const char* f : {"results.json", "map.csv", "journal.jsonl"}) EXPECT_TRUE(fs::exists(base + "/full/" + f)) << f;
  const nlohmann::json ref = comparable(base + "/full/results.json");
  EXPECT_EQ(ref["studies"][0]["counts"]["total"], 6);
  EXPECT_EQ(ref["studies"][0]["counts"]["ok"], 6) << "every design in the small box has an equilibrium";

  // Killed (SIGKILL, no chance to clean up) once some evaluations are journaled, then resumed
  // with one process.
  const std::string out = base + "/killed";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(kCamber.c_str(), kCamber.c_str(), "run", project.c_str(), "--out", out.c_str(), "--jobs", "1", nullptr);
    _exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (evaluationLines(out + "/journal.jsonl") < 3 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  EXPECT_FALSE(fs::exists(out + "/results.json")) << "killed before the end: no results yet";
  const long journaled = evaluationLines(out + "/journal.jsonl");
  EXPECT_GE(journaled, 3);
  const long total = evaluationLines(base + "/full/journal.jsonl");  // the initial design and the points
  EXPECT_LT(journaled, total);

  // Without --resume the journal is refused (exit 2, says what to do).
  const CliRun again = run("run " + project + " --out " + out);
  EXPECT_EQ(again.code, 2) << again.out;
  EXPECT_NE(again.out.find("--resume"), std::string::npos) << again.out;

  const CliRun resumed = run("run " + project + " --out " + out + " --jobs 1 --resume");
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("resuming from"), std::string::npos) << resumed.out;
  // Same numbers as the uninterrupted two-process run, to the last digit.
  EXPECT_EQ(comparable(out + "/results.json").dump(), ref.dump());
  // The killed run's points were not computed again: the journal holds each design once.
  EXPECT_EQ(evaluationLines(out + "/journal.jsonl"), total);
}

#ifdef CAMBER_WITH_MPI
TEST(Batch, MpiRanksGiveTheNumbersOfOneProcess) {
  const std::string base = ::testing::TempDir() + "/camber-batch-mpi";
  fs::remove_all(base);
  const std::string project = writeProject(base);
  const CliRun one = run("run " + project + " --out " + base + "/one --jobs 1");
  ASSERT_EQ(one.code, 0) << one.out;
  // Two ranks on this machine (as root mpirun needs --allow-run-as-root; --oversubscribe on 2 cores).
  const std::string mpirun = "mpirun --allow-run-as-root --oversubscribe -n 2 " + kCamber + " run " + project + " --out " + base +
                             "/mpi 2>&1";
  FILE* p = popen(mpirun.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  const nlohmann::json mpi = nlohmann::json::parse(readFile(base + "/mpi/results.json"));
  EXPECT_EQ(mpi["executor"], "mpi");
  EXPECT_EQ(mpi["jobs"], 2);
  EXPECT_EQ(comparable(base + "/mpi/results.json").dump(), comparable(base + "/one/results.json").dump());
  // Rank 0 alone journals: every design once.
  EXPECT_EQ(evaluationLines(base + "/mpi/journal.jsonl"), evaluationLines(base + "/one/journal.jsonl"));
}
#endif

TEST(Batch, BadProjectsExitTwoWithTheFileAndNothingWritten) {
  const std::string base = ::testing::TempDir() + "/camber-batch-bad";
  fs::remove_all(base);
  fs::create_directories(base);
  const std::string path = base + "/bad.json";
  std::ofstream(path) << R"({"format": "camber-project/1", "model": "missing.json", "maneuvers": [], "design": {}, "studies": []})";
  const CliRun r = run("run " + path);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(path), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/model"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(base + "/bad.results")) << "nothing is created for a project that does not load";
  const CliRun none = run("run " + base + "/nowhere.json");
  EXPECT_NE(none.code, 0);
}

}  // namespace

namespace camber {
namespace {

// `camber run` with figures, index.html and frames: the report (libcamber-report.so, Qt) and the
// frames (libcamber-offscreen.so, OSMesa) come from the executable's modules, loaded by this run.
TEST(Batch, ReportAndFramesComeFromTheModules) {
  const std::string base = ::testing::TempDir() + "/camber-batch-report";
  fs::remove_all(base);
  const std::string project = writeProject(base);
  nlohmann::json p = nlohmann::json::parse(readFile(project));
  p["studies"][0]["points"] = 2;
  p["outputs"] = {{"figures", true}, {"html", true}, {"frames", {{"count", 1}, {"size", {64, 48}}}}};
  std::ofstream(project) << p.dump(1);
  const CliRun r = run("run " + project + " --out " + base + "/out --jobs 1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(base + "/out/index.html")) << r.out;
  size_t pngs = 0;
  bool frame = false;
  for (const auto& e : fs::directory_iterator(base + "/out/figures")) {
    pngs += e.path().extension() == ".png";
    frame = frame || e.path().filename().string().rfind("frame-", 0) == 0;
  }
  EXPECT_GT(pngs, 1u) << r.out;
  EXPECT_TRUE(frame) << "no frame rendered:\n" << r.out;
  fs::remove_all(base);
}

}  // namespace
}  // namespace camber
