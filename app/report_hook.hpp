#pragma once
// The batch report (figures with Qt Charts, rendered off-screen, and index.html): the only
// place where the headless commands touch Qt. Builds without the GUI libraries
// (-DCAMBER_BUILD_GUI=OFF) write results.json and the CSV tables only, and say so.
#include <string>

#include <nlohmann/json.hpp>

namespace camber::app {

// Writes DIR/figures/*.png|svg and DIR/index.html; returns the index path ("" when not built).
std::string writeReportFor(const nlohmann::json& results, const std::string& dir);

}  // namespace camber::app
