// camber-report: re-renders the report of a results.json (written by `camber run`) into a folder,
// without running anything: figures/*.png, figures/*.svg and index.html, as `camber run` writes
// them. A developer tool for changing the figures and for results copied from another machine.
//
//   camber-report RESULTS.json OUTDIR [--size 1000x700] [--top 10]
//
// Exit codes as camber's: 0 success, 2 bad input (the message names the file and the JSON
// pointer or line and column), 1 other (a file that cannot be written, ...).
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "gui/report/report.hpp"

namespace {

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

nlohmann::json readResults(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadInput(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    size_t line = 1, col = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        line++;
        col = 1;
      } else {
        col++;
      }
    }
    throw BadInput(path + ": line " + std::to_string(line) + ", column " + std::to_string(col) +
                   ": invalid JSON: " + e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"camber-report: renders the report (figures and index.html) of a Camber results.json"};
  std::string input, out, size = "1000x700";
  size_t top = 10;
  app.add_option("results", input, "results.json written by camber run")->required();
  app.add_option("outdir", out, "Folder for index.html and figures/ (created if needed)")->required();
  app.add_option("--size", size, "Figure size in pixels, WIDTHxHEIGHT")->capture_default_str();
  app.add_option("--top", top, "Parameters in the sensitivity rankings")->capture_default_str()->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    camber::report::ReportOptions options;
    options.top = top;
    int w = 0, h = 0;
    char x = 0;
    std::istringstream sizes(size);
    if (!(sizes >> w >> x >> h) || x != 'x' || w < 100 || h < 100 || w > 10000 || h > 10000 || !sizes.eof())
      throw BadInput("--size: expected WIDTHxHEIGHT in pixels, 100 to 10000 each, got \"" + size + "\"");
    options.width = w;
    options.height = h;
    const nlohmann::json results = readResults(input);
    try {
      camber::report::checkResultsFormat(results);
    } catch (const camber::report::ResultsFormatError& e) {
      throw BadInput(input + ": " + e.what());
    }
    camber::report::HeadlessQt qt;
    const camber::report::ReportResult r = camber::report::writeReport(results, out, options);
    std::cout << "camber-report: wrote " << r.files.size() << " files into " << out << " (index.html, "
              << (r.files.size() - 1) / 2 << " figures as PNG and SVG)\n";
    for (const std::string& s : r.skipped) std::cout << "  not drawn: " << s << '\n';
  } catch (const BadInput& e) {
    std::cerr << "camber-report: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "camber-report: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
