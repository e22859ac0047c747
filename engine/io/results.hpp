#pragma once
// Simulation results to files: CSV (one column per channel, header row of channel names) and
// JSON (channels with units, run summary). Written atomically.
#include <string>

#include "engine/integration/simulation.hpp"

namespace camber {

void writeResultsCsv(const std::string& path, const SimulationResult& r);
// Appends v with `digits` significant digits (shortest general form, as printf's %.*g) to a
// CSV row; std::to_chars, several times faster than stream formatting of doubles.
void appendCsvNumber(std::string& row, double v, int digits);
void writeResultsJson(const std::string& path, const Model& m, const SimulationResult& r);
// Chooses by extension (.csv or .json); anything else is an InputError.
void writeResults(const std::string& path, const Model& m, const SimulationResult& r);

}  // namespace camber
