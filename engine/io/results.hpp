#pragma once
// Simulation results to files: CSV (one column per channel, header row of channel names) and
// JSON (channels with units, run summary). Written atomically.
#include <string>
#include <vector>

#include "engine/integration/simulation.hpp"

namespace camber {

void writeResultsCsv(const std::string& path, const SimulationResult& r);
// Appends v with `digits` significant digits (shortest general form, as printf's %.*g) to a
// CSV row; std::to_chars, several times faster than stream formatting of doubles.
void appendCsvNumber(std::string& row, double v, int digits);
// The same written at `out`, which must have kCsvNumberRoom bytes; returns the end (at most
// kCsvNumberLength characters on). For rows built in a buffer (CsvRow), without a string's
// bookkeeping per number.
constexpr size_t kCsvNumberRoom = 64, kCsvNumberLength = 32;
char* writeCsvNumber(char* out, double v, int digits);
// A row buffer with room for `numbers` numbers and their separators (reserve returns its start).
class CsvRow {
 public:
  char* reserve(size_t numbers);

 private:
  std::vector<char> buf_;
};
// The units of a CSV file's columns, for programs (its header holds names only): beside X.csv,
// X.units.json {"format": "camber-units/1", "file": "X.csv", "columns": [{"name", "unit"}...]}.
void writeUnitsSidecar(const std::string& csv_path, const std::vector<std::string>& names,
                       const std::vector<std::string>& units);
void writeResultsJson(const std::string& path, const Model& m, const SimulationResult& r);
// Chooses by extension (.csv or .json); anything else is an InputError.
void writeResults(const std::string& path, const Model& m, const SimulationResult& r);

}  // namespace camber
