#pragma once
// Simulation results to files: CSV (one column per channel, header row of channel names) and
// JSON (channels with units, run summary). Written atomically.
#include <string>

#include "engine/integration/simulation.hpp"

namespace camber {

void writeResultsCsv(const std::string& path, const SimulationResult& r);
void writeResultsJson(const std::string& path, const Model& m, const SimulationResult& r);
// Chooses by extension (.csv or .json); anything else is an InputError.
void writeResults(const std::string& path, const Model& m, const SimulationResult& r);

}  // namespace camber
