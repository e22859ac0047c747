// The batch report (gui/report) and the chart builders (gui/charts) on a synthetic but realistic
// results document (docs/results-format.md): a 2-variable sweep of 30 points with failed and
// infeasible points, a minimax optimization of 5 iterations, a 6-point Pareto front, a 4-run
// multistart, a sensitivity study of two maneuvers and the initial / optimum time histories.
// Checks the files written (every PNG and SVG, index.html), that each PNG has the size asked, is
// not blank, fills the image (not a thumbnail in a blank page) and shows its series' colours, that
// every SVG is XML with drawn paths, the HTML escaping, the figures skipped for missing data, the
// format errors and the atomic, clean failure on a folder that cannot be written.
// Runs on the offscreen Qt platform (QT_QPA_PLATFORM=offscreen, set by ctest and by HeadlessQt).
//
// CAMBER_TEST_REPORT_DIR=DIR keeps the full report (and its results.json) in DIR for a look.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <QCoreApplication>
#include <QFile>
#include <QImage>
#include <QtCharts/QChartView>
#include <QtCharts/QXYSeries>
#include <QXmlStreamReader>

#include "gui/charts/charts.hpp"
#include "gui/charts/figures.hpp"
#include "gui/charts/render.hpp"
#include "gui/charts/style.hpp"
#include "gui/report/report.hpp"

namespace camber {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
namespace palette = charts::palette;

// ---------------------------------------------------------------------------------------------
// A synthetic results document

// Normalised objectives of a made-up two-variable problem with a trade-off: f0 is least near
// x = (0.8, 0.3), f1 near (0.2, 0.6); both vanish at the initial design x0 = (0.5, 0.5).
double F0(double a, double b) { return 0.3 * (a - 0.8) * (a - 0.8) + 0.1 * (b - 0.3) * (b - 0.3); }
double F1(double a, double b) { return 0.25 * (a - 0.2) * (a - 0.2) + 0.15 * (b - 0.6) * (b - 0.6); }

const double kLower = 0.1172, kUpper = 0.3516;
const double kPsi0[2] = {-3.4306, 2.5300};

Json eval(double a, double b, bool failed = false) {
  Json e;
  e["x"] = {a, b};
  e["b"] = {kLower + a * (kUpper - kLower), kLower + b * (kUpper - kLower)};
  if (failed) {
    e["status"] = "failed";
    e["cause"] = "at t = 2.31 s: CVODES: convergence test failures (tire lift-off)";
    e["psi"] = nullptr;
    e["f"] = nullptr;
    e["g"] = nullptr;
    e["feasible"] = false;
    return e;
  }
  const double f0 = F0(a, b) - F0(0.5, 0.5), f1 = F1(a, b) - F1(0.5, 0.5);
  e["status"] = "ok";
  e["f"] = {f0, f1};
  e["psi"] = {kPsi0[0] + f0 * std::abs(kPsi0[0]), kPsi0[1] + f1 * std::abs(kPsi0[1])};
  // grip (step steer) infeasible for a soft front (x0 < 0.15), contact (bumps) for x1 > 0.92.
  e["g"] = {0.15 - a, -0.12, -0.57, b - 0.92};
  e["feasible"] = a >= 0.15 && b <= 0.92;
  e["seconds"] = 0.78;
  e["steps"] = 4791;
  return e;
}

double halton(int i, int base) {
  double f = 1, r = 0;
  for (; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

Json sweepStudy() {
  Json pts = Json::array();
  for (int i = 1; i <= 30; ++i) {
    const double a = halton(i, 2), b = halton(i, 3);
    const bool failed = (a > 0.85 && b > 0.6) || i == 17;  // the stiff corner and one more
    pts.push_back(eval(a, b, failed));
  }
  // Non-dominated feasible points by f.
  Json nd = Json::array();
  int ok = 0, feasible = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (pts[i]["status"] != "ok") continue;
    ++ok;
    if (!pts[i]["feasible"].get<bool>()) continue;
    ++feasible;
    bool dominated = false;
    for (size_t k = 0; k < pts.size() && !dominated; ++k) {
      if (k == i || pts[k]["status"] != "ok" || !pts[k]["feasible"].get<bool>()) continue;
      const auto &fi = pts[i]["f"], &fk = pts[k]["f"];
      dominated = fk[0] <= fi[0] && fk[1] <= fi[1] && (fk[0] < fi[0] || fk[1] < fi[1]);
    }
    if (!dominated) nd.push_back(i);
  }
  return {{"name", "grid sweep"},
          {"kind", "sweep"},
          {"sample", "halton"},
          {"points", pts},
          {"nondominated", nd},
          {"counts", {{"total", 30}, {"ok", ok}, {"failed", 30 - ok}, {"feasible", feasible}}},
          {"seconds", 24.1}};
}

// The minimax iterates: x_k = x0 + (x* - x0)(1 - 0.5^k), k = 0..5; between them line-search
// evaluations that repeat the iteration number (and must not appear in the history figures).
const double kOpt[2] = {0.52, 0.42};
double iterateX(int k, int j) { return 0.5 + (kOpt[j] - 0.5) * (1 - std::pow(0.5, k)); }

Json optimizeStudy() {
  Json history = Json::array();
  int evaluation = 0;
  auto entry = [&](double a, double b, int iteration) {
    Json e = eval(a, b);
    e["evaluation"] = evaluation++;
    e["iteration"] = iteration;
    e["gamma"] = std::max(e["f"][0].get<double>(), e["f"][1].get<double>());
    e["gradient_norm"] = 0.1 * std::pow(0.5, iteration);
    history.push_back(e);
  };
  for (int k = 0; k <= 5; ++k) {
    entry(iterateX(k, 0), iterateX(k, 1), k);
    if (k == 1 || k == 3) entry(0.9, 0.05, k);  // a rejected line-search step
  }
  Json opt = eval(iterateX(5, 0), iterateX(5, 1));
  opt["gamma"] = std::max(opt["f"][0].get<double>(), opt["f"][1].get<double>());
  return {{"name", "minimax"},   {"kind", "optimize"},  {"mode", "minimax"},        {"algorithm", "LD_SLSQP"},
          {"gradients", "exact"}, {"history", history}, {"initial", eval(0.5, 0.5)}, {"optimum", opt},
          {"result", "XTOL_REACHED"}, {"evaluations", history.size()}, {"iterations", 5}, {"simulations", 2 * history.size()},
          {"seconds", 12.3}};
}

// The exact front of F0, F1: the minimisers of w F0 + (1 - w) F1 for w from 1 to 0.
Json paretoStudy() {
  Json pts = Json::array();
  for (int i = 0; i < 6; ++i) {
    const double w = 1 - i / 5.0;
    const double a = (w * 0.3 * 0.8 + (1 - w) * 0.25 * 0.2) / (w * 0.3 + (1 - w) * 0.25);
    const double b = (w * 0.1 * 0.3 + (1 - w) * 0.15 * 0.6) / (w * 0.1 + (1 - w) * 0.15);
    Json p = eval(a, b);
    p["epsilon"] = p["f"][1];
    p["ranking"] = Json::array();
    pts.push_back(p);
  }
  return {{"name", "front"}, {"kind", "pareto"}, {"method", "epsilon-constraint"}, {"points", pts}, {"seconds", 30.5}};
}

Json multistartStudy() {
  const double starts[4][2] = {{0.1, 0.1}, {0.9, 0.2}, {0.2, 0.85}, {0.75, 0.75}};
  const double ends[4][2] = {{0.52, 0.42}, {0.521, 0.419}, {0.519, 0.421}, {0.64, 0.33}};
  Json runs = Json::array();
  for (int i = 0; i < 4; ++i) {
    Json end = eval(ends[i][0], ends[i][1]);
    end["gamma"] = std::max(end["f"][0].get<double>(), end["f"][1].get<double>());
    runs.push_back({{"start", eval(starts[i][0], starts[i][1])}, {"end", end}, {"evaluations", 14 + i},
                    {"result", "XTOL_REACHED"}, {"cluster", i == 3 ? 1 : 0}});
  }
  Json clusters = Json::array({{{"x", {0.52, 0.42}}, {"f", runs[0]["end"]["f"]}, {"gamma", runs[0]["end"]["gamma"]}, {"runs", {0, 1, 2}}},
                               {{"x", {0.64, 0.33}}, {"f", runs[3]["end"]["f"]}, {"gamma", runs[3]["end"]["gamma"]}, {"runs", {3}}}});
  return {{"name", "multistart"}, {"kind", "multistart"}, {"runs", runs}, {"clusters", clusters},
          {"best", 0},            {"agrees_with_sweep", true}, {"seconds", 40.2}};
}

const char* kStepSteer = "ISO 7401 step steer, 80 km/h";
const char* kBumps = "Speed bumps, 5 pairs, 40 km/h";

Json sensitivityStudy() {
  // Paper Table 2 as computed by Camber (docs/sensitivity.md).
  const std::vector<std::pair<const char*, double>> ss = {
      {"l0_f", 15.24},   {"k_f", 5.157},     {"l0_r", 2.145},      {"k_r", 0.615},  {"k_stab_f", 0.507}, {"k_stab_r", 0.358},
      {"k_torsion", 0.0729}, {"c1_f", 0.0098}, {"c3_f", 0.0061}, {"v11_f", 0.0032}, {"c2_f", 0.0011}, {"v22_f", 0.0005}};
  const std::vector<std::pair<const char*, double>> sb = {
      {"l0_f", 1.186}, {"l0_r", 0.530}, {"k_f", 0.464}, {"k_r", 0.187}, {"c2_r", 0.0396}, {"c2_f", 0.0362}, {"c4_r", 0.0205},
      {"k_torsion", 0.0001}};
  auto ranking = [](const std::vector<std::pair<const char*, double>>& rows, const char* coord, double t) {
    Json r = Json::array();
    for (const auto& [n, v] : rows)
      r.push_back({{"name", n}, {"unit", n[0] == 'l' ? "m" : "N/m"}, {"normalised", v}, {"raw", v / 0.2344},
                   {"coordinate", coord}, {"time", t}});
    return r;
  };
  auto histories = [](const std::vector<std::pair<const char*, double>>& rows, const char* channel, bool oscillate) {
    Json h = Json::array();
    for (size_t k = 0; k < 3; ++k) {
      Json t = Json::array(), v = Json::array();
      for (int i = 0; i <= 300; ++i) {
        const double ti = 0.02 * i;
        t.push_back(ti);
        v.push_back(oscillate ? rows[k].second * std::exp(-0.4 * ti) * std::sin(6.0 * ti + k)
                              : rows[k].second * (ti / 6) * (ti / 6) * (k == 1 ? -1 : 1));
      }
      h.push_back({{"parameter", rows[k].first}, {"channel", channel}, {"unit", "m"}, {"t", t}, {"values", v}});
    }
    return h;
  };
  return {{"name", "sensitivities"},
          {"kind", "sensitivity"},
          {"maneuvers",
           {{{"maneuver", kStepSteer}, {"ranking", ranking(ss, "chassis.y", 6.0)}, {"histories", histories(ss, "q.chassis.y", false)}},
            {{"maneuver", kBumps}, {"ranking", ranking(sb, "upper_arm_fl", 3.59)}, {"histories", histories(sb, "q.chassis.z", true)}}}},
          {"seconds", 3.1}};
}

Json runs() {
  Json out = Json::array();
  auto run = [&](const char* maneuver, const char* objective, const char* design, const char* channel, const char* unit,
                 auto&& f) {
    Json t = Json::array(), v = Json::array();
    for (int i = 0; i <= 600; ++i) {
      t.push_back(0.01 * i);
      v.push_back(f(0.01 * i));
    }
    out.push_back({{"maneuver", maneuver}, {"objective", objective}, {"design", design}, {"study", "minimax"},
                   {"channel", channel}, {"unit", unit}, {"t", t}, {"values", v}});
  };
  auto ay = [](double gain, double zeta) {
    return [=](double t) {
      if (t < 0.5) return 0.0;
      const double s = t - 0.5, w = 5.0;
      return gain * (1 - std::exp(-zeta * w * s) * std::cos(w * std::sqrt(1 - zeta * zeta) * s));
    };
  };
  auto az = [](double amp, double decay) {
    return [=](double t) {
      double a = 0;
      for (int k = 0; k < 5; ++k) {
        const double s = t - 0.6 - 1.05 * k;
        if (s > 0) a += amp * std::exp(-decay * s) * std::sin(9.0 * s);
      }
      return a;
    };
  };
  run(kStepSteer, "handling", "initial", "vehicle.ay", "m/s^2", ay(3.43, 0.35));
  run(kStepSteer, "handling", "optimum", "vehicle.ay", "m/s^2", ay(3.52, 0.5));
  run(kBumps, "comfort", "initial", "vehicle.az", "m/s^2", az(2.5, 2.0));
  run(kBumps, "comfort", "optimum", "vehicle.az", "m/s^2", az(2.1, 2.6));
  return out;
}

Json fullResults(const std::string& name = "paper 2 parameters <script>alert('x')</script> & co") {
  Json r;
  r["format"] = "camber-results/1";
  r["camber_version"] = "0.1.0";
  r["project"] = {{"file", "/abs/path/paper-2-parameters.json"}, {"name", name}, {"hash", "fnv1a64:0123abcd89ef4567"}};
  r["design_variables"] = {
      {{"name", "l0_f"}, {"unit", "m"}, {"description", "front air spring relaxed length <b>"}, {"lower", kLower},
       {"upper", kUpper}, {"initial", 0.2344}, {"initial_x", 0.5}},
      {{"name", "l0_r"}, {"unit", "m"}, {"description", "rear air spring relaxed length"}, {"lower", kLower},
       {"upper", kUpper}, {"initial", 0.2344}, {"initial_x", 0.5}}};
  r["objectives"] = {{{"name", "handling"}, {"maneuver", kStepSteer}, {"unit", "m/s"}, {"description", "ψh"},
                      {"initial", kPsi0[0]}, {"scale", 3.4306}},
                     {{"name", "comfort"}, {"maneuver", kBumps}, {"unit", "m/s^2"}, {"description", "ψc"},
                      {"initial", kPsi0[1]}, {"scale", 2.53}}};
  r["constraints"] = {{{"name", "grip"}, {"maneuver", kStepSteer}, {"unit", "-"}, {"description", "KS of tire grip"}},
                      {{"name", "contact"}, {"maneuver", kStepSteer}, {"unit", "-"}, {"description", "KS of tire load"}},
                      {{"name", "grip"}, {"maneuver", kBumps}, {"unit", "-"}, {"description", "KS of tire grip"}},
                      {{"name", "contact"}, {"maneuver", kBumps}, {"unit", "-"}, {"description", "KS of tire load"}}};
  r["normalisation"] = "initial";
  r["studies"] = {sensitivityStudy(), sweepStudy(), optimizeStudy(), paretoStudy(), multistartStudy()};
  r["runs"] = runs();
  r["failures"] = 4;
  r["seconds"] = 81.2;
  return r;
}

// ---------------------------------------------------------------------------------------------
// Helpers

class Report : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { qt_ = std::make_unique<report::HeadlessQt>(); }
  static void TearDownTestSuite() { qt_.reset(); }

  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("camber-test-report-" + std::to_string(::getpid())) / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_.parent_path());
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  static std::unique_ptr<report::HeadlessQt> qt_;
};
std::unique_ptr<report::HeadlessQt> Report::qt_;

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

bool near(QRgb a, QRgb b, int tol) {
  return std::abs(qRed(a) - qRed(b)) <= tol && std::abs(qGreen(a) - qGreen(b)) <= tol &&
         std::abs(qBlue(a) - qBlue(b)) <= tol;
}

struct PixelStats {
  double inkShare = 0;      // share of pixels that are not white
  double spanX = 0, spanY = 0;  // extent of the non-white pixels, as a share of the size
};

PixelStats pixelStats(const QImage& img) {
  PixelStats s;
  int ink = 0, x0 = img.width(), x1 = -1, y0 = img.height(), y1 = -1;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      if (!near(img.pixel(x, y), 0xffffffff, 4)) {
        ++ink;
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  s.inkShare = double(ink) / (img.width() * img.height());
  s.spanX = x1 < x0 ? 0 : double(x1 - x0 + 1) / img.width();
  s.spanY = y1 < y0 ? 0 : double(y1 - y0 + 1) / img.height();
  return s;
}

int countColour(const QImage& img, QRgb colour, int tol = 6) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) n += near(img.pixel(x, y), colour, tol);
  return n;
}

// The colours each figure's series must show (at least a marker's worth of pixels each).
std::map<std::string, std::vector<QRgb>> expectedFigures() {
  const std::string ss = "iso-7401-step-steer-80-km-h", sb = "speed-bumps-5-pairs-40-km-h";
  return {
      {"design-space_grid-sweep",
       {palette::feasible, palette::infeasible, palette::failed, palette::nondominated, palette::initial, palette::optimum(0)}},
      {"objective-space_grid-sweep",
       {palette::feasible, palette::infeasible, palette::nondominated, palette::pareto, palette::initial, palette::optimum(0)}},
      {"history-x_minimax", {palette::series(0), palette::series(1)}},
      {"history-f_minimax", {palette::series(0), palette::series(1), palette::gamma}},
      {"multistart_multistart", {palette::start, palette::optimum(0), palette::optimum(1), palette::initial}},
      {"sensitivity-ranking_sensitivities_" + ss, {palette::bar}},
      {"sensitivity-ranking_sensitivities_" + sb, {palette::bar}},
      {"sensitivity-history_sensitivities_" + ss + "_q-chassis-y", {palette::series(0), palette::series(1), palette::series(2)}},
      {"sensitivity-history_sensitivities_" + sb + "_q-chassis-z", {palette::series(0), palette::series(1), palette::series(2)}},
      {"time-history_" + ss + "_vehicle-ay", {palette::initial, palette::optimum(0)}},
      {"time-history_" + sb + "_vehicle-az", {palette::initial, palette::optimum(0)}},
  };
}

// ---------------------------------------------------------------------------------------------
// Tests

TEST_F(Report, WritesEveryFigureAsPngAndSvgAndTheIndex) {
  const Json results = fullResults();
  const char* keep = std::getenv("CAMBER_TEST_REPORT_DIR");
  const fs::path out = keep ? fs::path(keep) : dir_;
  const report::ReportResult r = report::writeReport(results, out.string());
  if (keep) std::ofstream(out / "results.json") << results.dump(1);

  const auto expected = expectedFigures();
  std::set<std::string> want;
  for (const auto& [stem, colours] : expected) want.insert({stem + ".png", stem + ".svg"});
  EXPECT_EQ(entries(out / "figures"), want);
  EXPECT_TRUE(r.skipped.empty()) << r.skipped.front();
  ASSERT_EQ(r.files.size(), want.size() + 1);
  EXPECT_EQ(fs::path(r.files.back()).filename(), "index.html");
  for (const std::string& f : r.files) EXPECT_TRUE(fs::exists(f)) << f;

  for (const auto& [stem, colours] : expected) {
    SCOPED_TRACE(stem);
    QImage img;
    ASSERT_TRUE(img.load(QString::fromStdString((out / "figures" / (stem + ".png")).string()), "PNG"));
    EXPECT_EQ(img.width(), 1000);
    EXPECT_EQ(img.height(), 700);
    const PixelStats s = pixelStats(img);
    EXPECT_GT(s.inkShare, 0.03);  // axes, grid, labels, series
    EXPECT_LT(s.inkShare, 0.6);   // not a filled page either
    // The chart fills the image: a chart laid out at thumbnail size in a blank page would not.
    EXPECT_GT(s.spanX, 0.9);
    EXPECT_GT(s.spanY, 0.85);
    for (QRgb c : colours) EXPECT_GT(countColour(img, c), 15) << "colour " << std::hex << c;

    QFile svg(QString::fromStdString((out / "figures" / (stem + ".svg")).string()));
    ASSERT_TRUE(svg.open(QIODevice::ReadOnly));
    QXmlStreamReader xml(&svg);
    int drawn = 0, elements = 0;
    QString root;
    while (!xml.atEnd()) {
      if (xml.readNext() != QXmlStreamReader::StartElement) continue;
      if (elements++ == 0) root = xml.name().toString();
      if (xml.name() == QLatin1String("path") || xml.name() == QLatin1String("polyline")) ++drawn;
    }
    EXPECT_FALSE(xml.hasError()) << xml.errorString().toStdString();
    EXPECT_EQ(root, "svg");
    EXPECT_GT(drawn, 5);
  }

  const std::string html = readText(out / "index.html");
  EXPECT_NE(html.find("paper 2 parameters &lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; co"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);  // the description's markup, escaped
  EXPECT_NE(html.find("relaxed length &lt;b&gt;"), std::string::npos);
  for (const auto& [stem, colours] : expected)
    EXPECT_NE(html.find("<img src=\"figures/" + stem + ".png\""), std::string::npos) << stem;
  size_t imgs = 0;
  for (size_t p = html.find("<img "); p != std::string::npos; p = html.find("<img ", p + 1)) ++imgs;
  EXPECT_EQ(imgs, expected.size());
  // Tables with units: bounds, the optimum's change, the counts, the ranking.
  EXPECT_NE(html.find("0.1172"), std::string::npos);
  EXPECT_NE(html.find("-3.4306 m/s"), std::string::npos);
  EXPECT_NE(html.find("XTOL_REACHED"), std::string::npos);
  EXPECT_NE(html.find("15.24"), std::string::npos);
  EXPECT_NE(html.find("CVODES: convergence test failures"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // nothing from the network
  EXPECT_EQ(html.find('\x01'), std::string::npos);   // the table builder's cell marker
}

TEST_F(Report, WithoutASweepThereIsNoDesignSpaceFigure) {
  Json results = fullResults("no sweep");
  Json& studies = results["studies"];
  studies.erase(std::remove_if(studies.begin(), studies.end(), [](const Json& s) { return s["kind"] == "sweep"; }),
                studies.end());
  const report::ReportResult r = report::writeReport(results, dir_.string());
  const auto files = entries(dir_ / "figures");
  for (const std::string& f : files) EXPECT_EQ(f.find("design-space"), std::string::npos) << f;
  // The Pareto front still has its objective-space figure, and the other studies theirs.
  EXPECT_TRUE(files.count("objective-space_front.png"));
  EXPECT_TRUE(files.count("history-x_minimax.png"));
  EXPECT_TRUE(files.count("multistart_multistart.png"));
  EXPECT_TRUE(fs::exists(dir_ / "index.html"));
}

TEST_F(Report, MinimalDocumentGivesAPageWithoutFigures) {
  const Json results = {{"format", "camber-results/1"}, {"project", {{"name", "empty"}}}};
  const report::ReportResult r = report::writeReport(results, dir_.string());
  ASSERT_EQ(r.files.size(), 1u);
  EXPECT_TRUE(entries(dir_ / "figures").empty());
  const std::string html = readText(dir_ / "index.html");
  EXPECT_NE(html.find("empty"), std::string::npos);
  EXPECT_NE(html.find("No studies"), std::string::npos);
}

TEST_F(Report, FailedAndMalformedPointsAreTolerated) {
  Json results = fullResults("tolerant");
  for (Json& s : results["studies"]) {
    if (s["kind"] == "sweep") {
      for (Json& p : s["points"]) p = eval(p["x"][0], p["x"][1], true);  // every point failed
      s["nondominated"] = {999, -1, "a"};
      s.erase("counts");
    }
    if (s["kind"] == "optimize") {
      s["history"][2]["x"] = "oops";
      s["history"][3].erase("iteration");
      s["optimum"]["f"] = nullptr;
    }
    if (s["kind"] == "pareto") s.erase("points");
    if (s["kind"] == "sensitivity") s["maneuvers"][0]["ranking"][0]["normalised"] = "big";
  }
  results["runs"][1]["values"] = Json::array({1, 2});  // length differs from t: skipped
  // Builders: the design space shows the failed points as crosses; the objective space has nothing.
  const Json& sweep = results["studies"][1];
  std::unique_ptr<QChart> design(charts::designSpaceChart(results, sweep));
  ASSERT_TRUE(design);
  qsizetype crosses = 0;
  for (QAbstractSeries* s : design->series())
    if (s->name().startsWith("failed")) crosses = static_cast<QXYSeries*>(s)->count();
  EXPECT_EQ(crosses, 30);
  EXPECT_EQ(charts::objectiveSpaceChart(results, &sweep), nullptr);

  const report::ReportResult r = report::writeReport(results, dir_.string());
  const auto files = entries(dir_ / "figures");
  EXPECT_TRUE(files.count("design-space_grid-sweep.png"));
  EXPECT_FALSE(files.count("objective-space_grid-sweep.png"));
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_EQ(r.skipped[0].rfind("objective-space_grid-sweep:", 0), 0u) << r.skipped[0];
  EXPECT_TRUE(files.count("time-history_iso-7401-step-steer-80-km-h_vehicle-ay.png"));  // the initial run alone
  EXPECT_NE(readText(dir_ / "index.html").find("Figures not drawn"), std::string::npos);
}

TEST_F(Report, HistoryHasOneEntryPerIteration) {
  const Json results = fullResults();
  const Json& optimize = results["studies"][2];
  ASSERT_EQ(optimize["kind"], "optimize");
  std::unique_ptr<QChart> x(charts::designHistoryChart(results, optimize));
  ASSERT_TRUE(x);
  ASSERT_EQ(x->series().size(), 2);
  for (int j = 0; j < 2; ++j) {
    auto* s = static_cast<QXYSeries*>(x->series()[j]);
    ASSERT_EQ(s->count(), 6);  // iterations 0..5, without the two line-search evaluations
    for (int k = 0; k < 6; ++k) {
      EXPECT_DOUBLE_EQ(s->at(k).x(), k);
      EXPECT_DOUBLE_EQ(s->at(k).y(), iterateX(k, j));
    }
  }
  std::unique_ptr<QChart> f(charts::objectiveHistoryChart(results, optimize));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->series().size(), 3);  // f[0], f[1], gamma
  for (QAbstractSeries* s : f->series()) EXPECT_EQ(static_cast<QXYSeries*>(s)->count(), 6);
}

// The ranking chart names what it ranks on: joint coordinates [m or rad], or a channel with its
// unit (a ranking by vehicle.cg.ay in m/s², as `rank_by` gives).
TEST_F(Report, RankingChartNamesItsChannelAndUnit) {
  Json study = {{"kind", "sensitivity"}, {"name", "s"},
                {"maneuvers", Json::array({{{"maneuver", "step"},
                                            {"ranking", Json::array({{{"name", "hp_tri_x"}, {"normalised", 0.53},
                                                                      {"coordinate", "vehicle.cg.ay"}, {"channel_unit", "m/s²"}},
                                                                     {{"name", "hp_tro_x"}, {"normalised", 0.46},
                                                                      {"coordinate", "vehicle.cg.ay"}, {"channel_unit", "m/s²"}}})}}})}};
  auto title = [](QChart* c) {
    std::unique_ptr<QChart> owned(c);
    for (QAbstractAxis* a : owned->axes(Qt::Horizontal)) return a->titleText().toStdString();
    return std::string();
  };
  const std::string channel = title(charts::sensitivityRankingChart(study, 0));
  EXPECT_NE(channel.find("∂y/∂x| of vehicle.cg.ay"), std::string::npos) << channel;
  EXPECT_NE(channel.find("[m/s²]"), std::string::npos) << channel;
  study["maneuvers"][0]["ranking"][1]["coordinate"] = "tire.fl.fz";
  study["maneuvers"][0]["ranking"][1]["channel_unit"] = "N";
  const std::string two = title(charts::sensitivityRankingChart(study, 0));
  EXPECT_NE(two.find("[m/s² or N]"), std::string::npos) << two;
  for (Json& e : study["maneuvers"][0]["ranking"]) {
    e["coordinate"] = "q.chassis.y";
    e.erase("channel_unit");  // as older results have
  }
  const std::string coordinates = title(charts::sensitivityRankingChart(study, 0));
  EXPECT_NE(coordinates.find("∂q/∂x| over the run  [m or rad]"), std::string::npos) << coordinates;
}

TEST_F(Report, BuildersReturnNullWithoutData) {
  Json results = fullResults();
  const Json sweep = results["studies"][1];
  results["design_variables"].erase(1);
  Json oneVariable = sweep;
  for (Json& p : oneVariable["points"]) p["x"] = {p["x"][0]};
  EXPECT_EQ(charts::designSpaceChart(results, oneVariable), nullptr);
  EXPECT_EQ(charts::timeHistoryChart(results, "no such maneuver", "vehicle.ay"), nullptr);
  EXPECT_EQ(charts::sensitivityRankingChart(results["studies"][0], 7), nullptr);
  EXPECT_EQ(charts::multistartChart(results, Json::object()), nullptr);
}

TEST_F(Report, FolderThatCannotBeWrittenRaisesAndLeavesNothingPartial) {
  const Json results = fullResults();
  // figures/ cannot be created: a file of that name is in the way. An earlier index.html stays.
  fs::create_directories(dir_);
  std::ofstream(dir_ / "figures") << "not a folder";
  std::ofstream(dir_ / "index.html") << "earlier report";
  try {
    report::writeReport(results, dir_.string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir_ / "figures").string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"figures", "index.html"}));  // no temporaries
  EXPECT_EQ(readText(dir_ / "index.html"), "earlier report");

  // The report folder itself cannot be created (its parent is a file).
  const fs::path blocked = dir_ / "index.html" / "report";
  try {
    report::writeReport(results, blocked.string());
    FAIL() << "no exception";
  } catch (const report::ReportWriteError& e) {
    EXPECT_NE(std::string(e.what()).find(blocked.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(readText(dir_ / "index.html"), "earlier report");

  // index.html cannot replace a folder of that name: the figures are written whole, the failure
  // names the page, and no temporary is left beside it.
  const fs::path third = dir_ / "third";
  fs::create_directories(third / "index.html");
  EXPECT_THROW(report::writeReport(results, third.string()), report::ReportWriteError);
  EXPECT_EQ(entries(third), (std::set<std::string>{"figures", "index.html"}));
  for (const std::string& f : entries(third / "figures"))
    EXPECT_TRUE(f.size() > 4 && (f.substr(f.size() - 4) == ".png" || f.substr(f.size() - 4) == ".svg")) << f;
}

TEST_F(Report, FormatErrorsNameTheJsonPointer) {
  auto pointerOf = [&](const Json& j) -> std::string {
    try {
      report::writeReport(j, dir_.string());
    } catch (const report::ResultsFormatError& e) {
      return e.pointer();
    }
    return "(no error)";
  };
  EXPECT_EQ(pointerOf(Json::array()), "");
  EXPECT_EQ(pointerOf({{"project", {{"name", "x"}}}}), "/format");
  EXPECT_EQ(pointerOf({{"format", "camber-project/1"}}), "/format");
  EXPECT_EQ(pointerOf({{"format", "camber-results/10"}}), "/format");
  EXPECT_EQ(pointerOf({{"format", "camber-results/1"}, {"studies", {{"kind", "sweep"}}}}), "/studies");
  Json r = fullResults();
  r["studies"][3].erase("kind");
  EXPECT_EQ(pointerOf(r), "/studies/3/kind");
  r = fullResults();
  r["runs"][2] = 5;
  EXPECT_EQ(pointerOf(r), "/runs/2");
  EXPECT_FALSE(fs::exists(dir_));  // nothing was written
  try {
    report::checkResultsFormat({{"format", "camber-results/1"}, {"studies", {{{"name", "s"}}}}});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/studies/0/kind: expected a string", 0), 0u) << e.what();
  }
}

TEST_F(Report, ChartShownInAViewRendersAtTheRequestedSize) {
  // The GUI's case: the chart belongs to a view (never shown). Rendering lays it out at the size
  // asked, not at the view's, and gives it back to the view.
  const Json results = fullResults();
  QChartView view(charts::designSpaceChart(results, results["studies"][1]));
  QChart* chart = view.chart();
  const QImage img = charts::renderChartImage(*chart, QSize(800, 600));
  EXPECT_EQ(img.size(), QSize(800, 600));
  const PixelStats s = pixelStats(img);
  EXPECT_GT(s.spanX, 0.9);
  EXPECT_GT(s.spanY, 0.85);
  EXPECT_GT(countColour(img, palette::feasible), 15);
  EXPECT_EQ(chart->scene(), view.scene());
}

TEST_F(Report, OptionsChooseTheSizeTheFiguresAndThePage) {
  const Json results = fullResults();
  report::ReportOptions options;
  options.width = 640;
  options.height = 480;
  options.html = false;
  report::ReportResult r = report::writeReport(results, dir_.string(), options);
  EXPECT_EQ(r.files.size(), 2 * expectedFigures().size());
  EXPECT_FALSE(fs::exists(dir_ / "index.html"));
  QImage img;
  ASSERT_TRUE(img.load(QString::fromStdString((dir_ / "figures" / "history-x_minimax.png").string())));
  EXPECT_EQ(img.size(), QSize(640, 480));
  EXPECT_GT(pixelStats(img).spanX, 0.9);

  const fs::path page = dir_ / "page-only";
  options.html = true;
  options.figures = false;
  r = report::writeReport(results, page.string(), options);
  ASSERT_EQ(r.files.size(), 1u);
  EXPECT_FALSE(fs::exists(page / "figures"));
  const std::string html = readText(page / "index.html");
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_NE(html.find("Initial design and optimum"), std::string::npos);
}

TEST_F(Report, WriteReportMakesItsOwnApplicationWhenNoneExists) {
  qt_.reset();
  ASSERT_EQ(QCoreApplication::instance(), nullptr);
  const report::ReportResult r = report::writeReport(fullResults("own application"), dir_.string());
  EXPECT_EQ(QCoreApplication::instance(), nullptr);  // made for the call, gone again
  EXPECT_EQ(r.files.size(), 2 * expectedFigures().size() + 1);
  qt_ = std::make_unique<report::HeadlessQt>();
  EXPECT_TRUE(qt_->created());
}

TEST_F(Report, HeadlessQtReusesAnExistingApplication) {
  report::HeadlessQt second;
  EXPECT_FALSE(second.created());
  EXPECT_NE(QCoreApplication::instance(), nullptr);
}

}  // namespace
}  // namespace camber
