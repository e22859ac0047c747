// camber run PROJECT.json [--out DIR] [--jobs N] [--resume]: the batch. Runs every study of a
// project (docs/projects.md), journals every finished evaluation, and writes results.json, a CSV
// per table and the report (figures and index.html) into DIR.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "app/commands.hpp"
#include "app/modules.hpp"
#include "app/report_hook.hpp"
#include "engine/core/errors.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/project/project.hpp"
#include "engine/study/runner.hpp"

namespace camber::app {

namespace {

namespace fs = std::filesystem;

// A bar on a terminal, plain lines (at most one per 10 % or 10 s) otherwise.
class ConsoleProgress : public Progress {
 public:
  ConsoleProgress() : tty_(::isatty(STDERR_FILENO) == 1) {}
  void begin(const std::string& study, const std::string& what, size_t total) override {
    study_ = study;
    what_ = what;
    total_ = total;
    t0_ = std::chrono::steady_clock::now();
    last_line_ = t0_;
    last_pct_ = -1;
    std::fprintf(stderr, "camber run: %s: %zu %s\n", study.c_str(), total, what.c_str());
  }
  void advance(size_t done, const std::string& note) override {
    const auto now = std::chrono::steady_clock::now();
    const double el = std::chrono::duration<double>(now - t0_).count();
    const size_t shown = std::min(done, total_);
    const double eta = shown > 0 && shown < total_ ? el / static_cast<double>(shown) * static_cast<double>(total_ - shown) : 0.0;
    if (tty_) {
      const int w = 30, k = total_ ? static_cast<int>(w * shown / total_) : w;
      std::fprintf(stderr, "\r  [%.*s%.*s] %zu/%zu %s, %.0f s, ETA %.0f s   ", k, "##############################", w - k,
                   "..............................", shown, total_, what_.c_str(), el, eta);
      if (!note.empty()) std::fprintf(stderr, "\n  %s\n", note.c_str());
    } else {
      const int pct = total_ ? static_cast<int>(10 * shown / total_) : 10;
      if (pct != last_pct_ || std::chrono::duration<double>(now - last_line_).count() > 10 || !note.empty()) {
        std::fprintf(stderr, "camber run: %s: %zu/%zu %s, %.0f s elapsed, ETA %.0f s%s%s\n", study_.c_str(), shown, total_,
                     what_.c_str(), el, eta, note.empty() ? "" : ": ", note.c_str());
        last_pct_ = pct;
        last_line_ = now;
      }
    }
    std::fflush(stderr);
  }
  void end(const std::string& summary) override {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    std::fprintf(stderr, "%scamber run: %s: %s (%.1f s)\n", tty_ ? "\n" : "", study_.c_str(), summary.c_str(), el);
    std::fflush(stderr);
  }

 private:
  bool tty_;
  std::string study_, what_;
  size_t total_ = 0;
  std::chrono::steady_clock::time_point t0_, last_line_;
  int last_pct_ = -1;
};

std::string num(const nlohmann::json& v) {
  if (!v.is_number()) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v.get<double>());
  return buf;
}

// A CSV field, quoted when it holds a comma, a quote or a line break.
std::string csv(std::string s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// One CSV row per evaluation: x, b, status, psi, f, g, feasible (+ extra columns).
void evaluationCsv(const std::string& path, const nlohmann::json& results, const nlohmann::json& rows,
                   const std::vector<std::string>& extra) {
  writeFileAtomically(path, [&](std::ostream& o) {
    const auto& vars = results["design_variables"];
    const auto& objs = results["objectives"];
    const auto& cons = results["constraints"];
    for (const std::string& e : extra) o << e << ',';
    for (const auto& v : vars) o << csv("x." + v["name"].get<std::string>() + " [-]") << ',';
    for (const auto& v : vars) o << csv("b." + v["name"].get<std::string>() + " [" + v["unit"].get<std::string>() + "]") << ',';
    o << "status";
    for (const auto& f : objs) o << ',' << csv("psi." + f["name"].get<std::string>() + " [" + f["unit"].get<std::string>() + "]");
    for (const auto& f : objs) o << ',' << csv("f." + f["name"].get<std::string>() + " [-]");
    for (const auto& c : cons) o << ',' << csv("g." + c["name"].get<std::string>() + " (" + c["maneuver"].get<std::string>() + ") [-]");
    o << ",feasible,cause\n";
    for (const auto& r : rows) {
      for (const std::string& e : extra)
        o << (!r.contains(e) || r[e].is_null() ? "" : r[e].is_number() ? num(r[e]) : r[e].is_string() ? csv(r[e].get<std::string>()) : r[e].dump()) << ',';
      for (const auto& x : r["x"]) o << num(x) << ',';
      for (const auto& b : r["b"]) o << num(b) << ',';
      o << r.value("status", "");
      for (const char* k : {"psi", "f", "g"}) {
        const size_t n = std::string(k) == "g" ? cons.size() : objs.size();
        for (size_t i = 0; i < n; ++i) o << ',' << (r[k].is_array() ? num(r[k][i]) : "");
      }
      o << ',' << (r.value("feasible", false) ? "true" : "false") << ',' << csv(r.value("cause", "")) << '\n';
    }
  });
}

std::vector<std::string> writeTables(const std::string& dir, const nlohmann::json& results) {
  std::vector<std::string> files;
  for (const auto& s : results["studies"]) {
    const std::string kind = s["kind"], name = s["name"];
    const std::string path = dir + "/" + name + ".csv";
    if (kind == "sweep") {
      evaluationCsv(path, results, s["points"], {});
    } else if (kind == "optimize") {
      evaluationCsv(path, results, s["history"], {"evaluation", "iteration", "gamma", "gradient_norm"});
    } else if (kind == "pareto") {
      evaluationCsv(path, results, s["points"], {"epsilon"});
    } else if (kind == "multistart") {
      nlohmann::json rows = nlohmann::json::array();
      for (const auto& r : s["runs"]) {
        if (!r.contains("end")) continue;
        nlohmann::json row = r["end"];
        row["run"] = rows.size();
        row["cluster"] = r["cluster"];
        row["evaluations"] = r["evaluations"];
        std::string sx;
        for (const auto& v : r["start"]["x"]) sx += (sx.empty() ? "" : " ") + num(v);
        row["start_x"] = sx;
        rows.push_back(row);
      }
      evaluationCsv(path, results, rows, {"run", "start_x", "cluster", "evaluations", "gamma"});
    } else if (kind == "sensitivity") {
      writeFileAtomically(path, [&](std::ostream& o) {
        o << "maneuver,rank,parameter,unit,normalised max |dq/dx| [m or rad],raw max |dq/db| [m or rad per unit],coordinate,time [s]\n";
        for (const auto& m : s["maneuvers"]) {
          if (!m.contains("ranking")) continue;
          int k = 0;
          for (const auto& e : m["ranking"])
            o << csv(m["maneuver"].get<std::string>()) << ',' << ++k << ',' << e["name"].get<std::string>() << ','
              << e["unit"].get<std::string>() << ',' << num(e["normalised"]) << ',' << num(e["raw"]) << ','
              << e["coordinate"].get<std::string>() << ',' << num(e["time"]) << '\n';
        }
      });
    } else {
      continue;
    }
    files.push_back(path);
  }
  return files;
}

void printSummary(const nlohmann::json& r) {
  const auto& objs = r["objectives"];
  std::printf("Project %s: %zu design variables, %zu objectives (normalisation \"%s\")\n",
              r["project"]["name"].get<std::string>().c_str(), r["design_variables"].size(), objs.size(),
              r["normalisation"].get<std::string>().c_str());
  for (const auto& o : objs)
    std::printf("  %-8s on %-36s initial %.6g %s\n", o["name"].get<std::string>().c_str(), o["maneuver"].get<std::string>().c_str(),
                o["initial"].get<double>(), o["unit"].get<std::string>().c_str());
  for (const auto& s : r["studies"]) {
    const std::string kind = s["kind"];
    if (kind == "optimize" && s.value("ok", false)) {
      const auto& op = s["optimum"];
      std::printf("  %s (%s, %s, %s gradients): %s after %d evaluations\n", s["name"].get<std::string>().c_str(),
                  s["mode"].get<std::string>().c_str(), s["algorithm"].get<std::string>().c_str(),
                  s["gradients"].get<std::string>().c_str(), s["result"].get<std::string>().c_str(), s["evaluations"].get<int>());
      for (size_t j = 0; j < r["design_variables"].size(); ++j) {
        const auto& v = r["design_variables"][j];
        std::printf("    %-10s %.6g -> %.6g %s (x %.4f)\n", v["name"].get<std::string>().c_str(), v["initial"].get<double>(),
                    op["b"][j].get<double>(), v["unit"].get<std::string>().c_str(), op["x"][j].get<double>());
      }
      for (size_t i = 0; i < objs.size(); ++i)
        std::printf("    %-10s %.6g -> %.6g %s (normalised %+.4f)\n", objs[i]["name"].get<std::string>().c_str(),
                    objs[i]["initial"].get<double>(), op["psi"][i].get<double>(), objs[i]["unit"].get<std::string>().c_str(),
                    op["f"][i].get<double>());
      std::printf("    feasible: %s\n", op.value("feasible", false) ? "yes" : "no");
    } else if (kind == "sweep") {
      const auto& c = s["counts"];
      std::printf("  %s: %d points, %d feasible, %d infeasible, %d failed, %zu non-dominated\n", s["name"].get<std::string>().c_str(),
                  c["total"].get<int>(), c["feasible"].get<int>(), c["ok"].get<int>() - c["feasible"].get<int>(),
                  c["failed"].get<int>(), s["nondominated"].size());
    } else if (kind == "pareto") {
      std::printf("  %s: %zu points on the front\n", s["name"].get<std::string>().c_str(), s["points"].size());
    } else if (kind == "multistart") {
      std::printf("  %s: %zu runs, %zu distinct optima, agrees with the sweep: %s\n", s["name"].get<std::string>().c_str(),
                  s["runs"].size(), s["clusters"].size(), s["agrees_with_sweep"].dump().c_str());
    }
  }
}

}  // namespace

std::string runBatch(const std::string& file, const std::string& out, int jobs, bool resume, bool no_report) {
  const Project p = loadProject(file);
  // Under mpirun every rank runs this (SPMD); rank 0 alone writes, prints and journals.
  const bool mpi = mpiSize() > 1, root = mpiRank() == 0;
  std::string dir = out;
  if (dir.empty()) dir = (fs::path(p.file).parent_path() / (fs::path(p.file).stem().string() + ".results")).string();
  if (root) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) throw InputError(dir, "--out", "cannot create the output folder: " + ec.message());
  }
  const int nj = jobs > 0 ? jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  Journal journal(dir + "/journal.jsonl", p.hash, resume, root);
  if (root && resume && !journal.loaded().empty())
    std::fprintf(stderr, "camber run: resuming from %zu journal records\n", journal.loaded().size());
  ConsoleProgress progress;
  const auto executor = mpi ? makeMpiExecutor() : makeExecutor(nj);
  RunContext ctx{executor.get(), &journal, root ? &progress : nullptr};
  nlohmann::json results = runProject(p, ctx);
  if (!root) return "";
  results["jobs"] = mpi ? mpiSize() : nj;
  results["executor"] = mpi ? "mpi" : nj > 1 ? "processes" : "serial";
  if (!no_report && p.frames.count > 0) results["frames"] = renderFrames(p, dir);  // outputs.frames (docs/rendering.md)
  writeFileAtomically(dir + "/results.json", [&](std::ostream& o) { o << results.dump(1) << '\n'; });
  const std::vector<std::string> tables = writeTables(dir, results);
  printSummary(results);
  std::printf("Results: %s/results.json", dir.c_str());
  for (const std::string& t : tables) std::printf(", %s", fs::path(t).filename().c_str());
  std::printf("\n");
  std::string index;
  if (!no_report && (p.figures || p.html)) {
    index = writeReportFor(results, dir);
    if (!index.empty()) std::printf("Report: %s\n", index.c_str());
  }
  std::fflush(stdout);
  return index;
}

void registerRun(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "Run a project's studies (sweep, optimize, pareto, multistart, sensitivity) and write its report");
  static std::string file, out;
  static int jobs = 0;
  static bool resume = false, no_report = false;
  cmd->add_option("project", file, "Project file (JSON, format camber-project/1; docs/projects.md)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", out, "Output folder (default: next to the project, PROJECT.results/)");
  cmd->add_option("--jobs", jobs, "Worker processes for independent points (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_flag("--resume", resume, "Continue an interrupted run from the journal in the output folder");
  cmd->add_flag("--no-report", no_report, "Write results.json and the CSV tables only (no figures, no index.html)");
  cmd->callback([] { runBatch(file, out, jobs, resume, no_report); });
}

}  // namespace camber::app
