// writeReport, the format check and HeadlessQt (see report.hpp): render in memory, then write
// every file atomically with QSaveFile, index.html last.
#include "gui/report/report.hpp"

#include <exception>
#include <filesystem>
#include <memory>

#include <QApplication>
#include <QByteArray>
#include <QDir>
#include <QFileInfo>
#include <QSaveFile>

#include "gui/charts/figures.hpp"
#include "gui/charts/json_access.hpp"
#include "gui/charts/render.hpp"
#include "gui/report/html.hpp"

namespace camber::report {

using Json = nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Format check

void checkResultsFormat(const Json& results) {
  if (!results.is_object()) throw ResultsFormatError("", "expected a JSON object (a Camber results document)");
  auto fmt = results.find("format");
  if (fmt == results.end()) throw ResultsFormatError("/format", "missing: not a Camber results document");
  if (!fmt->is_string()) throw ResultsFormatError("/format", "expected a string such as \"camber-results/1\"");
  const std::string f = fmt->get<std::string>();
  const std::string want = "camber-results/1";
  if (f.compare(0, want.size(), want) != 0 || (f.size() > want.size() && f[want.size()] != '.'))
    throw ResultsFormatError("/format", "unsupported format \"" + f + "\" (this report reads " + want + ")");
  if (auto p = results.find("project"); p != results.end() && !p->is_null() && !p->is_object())
    throw ResultsFormatError("/project", "expected an object");
  for (const char* key : {"design_variables", "objectives", "constraints", "studies", "runs"}) {
    auto a = results.find(key);
    if (a == results.end() || a->is_null()) continue;
    const std::string ptr = std::string("/") + key;
    if (!a->is_array()) throw ResultsFormatError(ptr, "expected an array");
    for (size_t i = 0; i < a->size(); ++i)
      if (!(*a)[i].is_object()) throw ResultsFormatError(ptr + "/" + std::to_string(i), "expected an object");
  }
  if (const Json* studies = charts::arrayMember(results, "studies"))
    for (size_t i = 0; i < studies->size(); ++i) {
      auto k = (*studies)[i].find("kind");
      if (k == (*studies)[i].end() || !k->is_string())
        throw ResultsFormatError("/studies/" + std::to_string(i) + "/kind",
                                 "expected a string (sensitivity, sweep, optimize, pareto or multistart)");
    }
}

// ---------------------------------------------------------------------------------------------
// Headless Qt

namespace {
int g_argc = 1;
char g_arg0[] = "camber";
char* g_argv[] = {g_arg0, nullptr};
}  // namespace

HeadlessQt::HeadlessQt() {
  if (QCoreApplication* existing = QCoreApplication::instance()) {
    if (!qobject_cast<QApplication*>(existing))
      throw std::runtime_error("a QCoreApplication or QGuiApplication exists; Qt Charts need a QApplication");
    return;
  }
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  app_ = std::make_unique<QApplication>(g_argc, g_argv);
}

HeadlessQt::~HeadlessQt() = default;

// ---------------------------------------------------------------------------------------------
// The report

namespace {

struct Output {
  std::string path;
  QByteArray bytes;
};

// QSaveFile writes to a temporary created exclusively beside `path` and renames it over `path` on
// commit(); when anything fails the temporary is removed and `path` keeps its old content.
void writeAtomically(const Output& out) {
  QSaveFile file(QString::fromStdString(out.path));
  if (!file.open(QIODevice::WriteOnly)) throw ReportWriteError(out.path, file.errorString().toStdString());
  if (file.write(out.bytes) != out.bytes.size()) {
    const std::string why = file.errorString().toStdString();
    file.cancelWriting();
    throw ReportWriteError(out.path, "writing failed (" + why + ")");
  }
  if (!file.commit()) throw ReportWriteError(out.path, "could not move the finished file into place (" +
                                                           file.errorString().toStdString() + ")");
}

void makeFolder(const std::filesystem::path& dir) {
  const QString q = QString::fromStdString(dir.string());
  const QFileInfo info(q);
  if (info.exists() && !info.isDir()) throw ReportWriteError(dir.string(), "exists and is not a folder");
  if (!QDir().mkpath(q)) throw ReportWriteError(dir.string(), "cannot create the folder");
}

}  // namespace

ReportResult writeReport(const Json& results, const std::string& dir, const ReportOptions& options) {
  checkResultsFormat(results);
  if (options.width <= 0 || options.height <= 0) throw std::invalid_argument("report figure size must be positive");
  std::unique_ptr<HeadlessQt> qt;
  if (!qobject_cast<QApplication*>(QCoreApplication::instance())) qt = std::make_unique<HeadlessQt>();

  namespace fs = std::filesystem;
  const fs::path root(dir), figures = root / "figures";
  const QSize size(options.width, options.height);

  // Render everything in memory first: a failure here writes nothing.
  ReportResult result;
  std::vector<RenderedFigure> rendered;
  std::vector<Output> outputs;
  const auto catalogue = options.figures ? charts::figureCatalogue(results, options.top) : std::vector<charts::FigureSpec>{};
  for (const charts::FigureSpec& spec : catalogue) {
    std::unique_ptr<QChart> chart;
    try {
      chart.reset(spec.build());
    } catch (const std::exception& e) {
      result.skipped.push_back(spec.file + ": " + e.what());
      continue;
    }
    if (!chart) {
      result.skipped.push_back(spec.file + ": no drawable data in the results");
      continue;
    }
    const QImage image = charts::renderChartImage(*chart, size);
    outputs.push_back({(figures / (spec.file + ".png")).string(), charts::encodePng(image)});
    outputs.push_back({(figures / (spec.file + ".svg")).string(),
                       charts::renderChartSvg(*chart, size, QString::fromStdString(spec.caption))});
    rendered.push_back({spec.file, spec.caption, spec.study});
  }
  if (options.html) {
    const std::string html = reportHtml(results, rendered, result.skipped, options.width, options.height, options.top);
    outputs.push_back({(root / "index.html").string(), QByteArray::fromStdString(html)});
  }

  // Then the files: figures first, index.html (which links them) last.
  makeFolder(root);
  if (options.figures) makeFolder(figures);
  for (const Output& out : outputs) {
    writeAtomically(out);
    result.files.push_back(out.path);
  }
  return result;
}

}  // namespace camber::report
