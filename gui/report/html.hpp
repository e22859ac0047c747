#pragma once
// index.html of the report (internal to camber_report): the page text, built from the results
// document and the list of figures that were rendered. Every string taken from the document is
// HTML-escaped; numbers are formatted here, with their units.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace camber::report {

struct RenderedFigure {
  std::string file;     // stem: figures/<file>.png and figures/<file>.svg
  std::string caption;
  long study = -1;      // index in results["studies"], -1 for the runs
};

// &, <, >, " and ' replaced by entities.
std::string escapeHtml(const std::string& s);

std::string reportHtml(const nlohmann::json& results, const std::vector<RenderedFigure>& figures,
                       const std::vector<std::string>& skipped, int width, int height, size_t top);

}  // namespace camber::report
