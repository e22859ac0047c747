#pragma once
// The report of a `camber run`: every figure that applies to a results document
// (docs/results-format.md) rendered off screen to PNG and SVG in DIR/figures/, and DIR/index.html,
// a self-contained page (inline CSS, no script, no network, relative links to the figures) with
// the project, the design variables, objectives and constraints, one section per study with its
// key tables and figures, and the time histories.
//
// Every file is written atomically (QSaveFile: an exclusively created temporary beside the target,
// renamed over it once complete), the figures first and index.html last; everything is rendered in
// memory before the first file is written. A failure therefore never leaves a half-written file.
// Figures of an earlier report that no longer apply are left in figures/ (index.html does not
// link them).
//
// Qt: rendering needs a QApplication on the calling thread. writeReport uses the application that
// exists, or makes a headless one for the duration of the call (HeadlessQt); a program that writes
// several reports (camber run) keeps one HeadlessQt alive for its whole run instead.
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

class QApplication;

namespace camber::report {

struct ReportOptions {
  int width = 1000, height = 700;  // figure size in pixels (PNG) and SVG view box
  size_t top = 10;                 // parameters in the sensitivity ranking charts and tables
  bool figures = true;             // render figures/*.png and *.svg (index.html then shows them)
  bool html = true;                // write index.html
};

struct ReportResult {
  std::vector<std::string> files;    // every file written (paths under dir): figures/*.png, *.svg, index.html last
  std::vector<std::string> skipped;  // figures that applied but had nothing to draw: "stem: reason"
};

// A results document that does not follow docs/results-format.md where the report relies on it
// (not an object, unknown format, a study without a kind, ...). what() begins with the JSON
// pointer of the offending member.
class ResultsFormatError : public std::runtime_error {
 public:
  ResultsFormatError(std::string pointer, const std::string& what)
      : std::runtime_error((pointer.empty() ? std::string("/") : pointer) + ": " + what), pointer_(std::move(pointer)) {}
  const std::string& pointer() const { return pointer_; }

 private:
  std::string pointer_;
};

// A file or folder of the report that could not be created or written. what() names the path.
class ReportWriteError : public std::runtime_error {
 public:
  ReportWriteError(std::string path, const std::string& what)
      : std::runtime_error("cannot write the report: " + path + ": " + what), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Checks the structure the report relies on: an object, "format" "camber-results/1", and, when
// present, "project" an object, "design_variables", "objectives", "constraints", "studies" and
// "runs" arrays of objects, every study with a string "kind". Members the figures need but the
// check does not require are tolerated when missing (the figure is skipped). Throws
// ResultsFormatError.
void checkResultsFormat(const nlohmann::json& results);

// Writes the report of `results` into `dir` (created if needed, with dir/figures). Throws
// ResultsFormatError for a malformed document and ReportWriteError (naming the path) when a file
// or folder cannot be written; in both cases no partial file is left.
ReportResult writeReport(const nlohmann::json& results, const std::string& dir, const ReportOptions& options = {});

// Makes sure a QApplication exists while this object lives: when there is none, creates one, on
// the "offscreen" platform unless QT_QPA_PLATFORM is already set (so no display is needed), and
// destroys it again in the destructor. When one exists, does nothing. Throws std::runtime_error
// when a QCoreApplication that is not a QApplication exists (charts need QApplication).
class HeadlessQt {
 public:
  HeadlessQt();
  ~HeadlessQt();
  HeadlessQt(const HeadlessQt&) = delete;
  HeadlessQt& operator=(const HeadlessQt&) = delete;
  bool created() const { return app_ != nullptr; }  // true when this object made the application

 private:
  std::unique_ptr<QApplication> app_;
};

}  // namespace camber::report
