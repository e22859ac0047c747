#include "engine/io/results.hpp"

#include <filesystem>
#include <charconv>
#include <iomanip>
#include <nlohmann/json.hpp>

#include "engine/core/errors.hpp"
#include "engine/io/atomic_file.hpp"

namespace camber {

void writeResultsCsv(const std::string& path, const SimulationResult& r) {
  writeFileAtomically(path, [&](std::ostream& os) {
    for (size_t c = 0; c < r.channels.size(); ++c) os << (c ? "," : "") << r.channels[c].name;
    os << '\n';
    const size_t n = r.channels.empty() ? 0 : r.channels[0].values.size();
    std::string row;
    for (size_t i = 0; i < n; ++i) {
      row.clear();
      for (size_t c = 0; c < r.channels.size(); ++c) {
        if (c) row += ',';
        appendCsvNumber(row, r.channels[c].values[i], 12);
      }
      row += '\n';
      os.write(row.data(), static_cast<std::streamsize>(row.size()));
    }
  });
}

void appendCsvNumber(std::string& row, double v, int digits) {
  char buf[40];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
  row.append(buf, res.ptr);
}

void writeUnitsSidecar(const std::string& csv_path, const std::vector<std::string>& names,
                       const std::vector<std::string>& units) {
  nlohmann::json u = {{"format", "camber-units/1"}, {"file", std::filesystem::path(csv_path).filename().string()},
                      {"columns", nlohmann::json::array()}};
  for (size_t c = 0; c < names.size(); ++c) u["columns"].push_back({{"name", names[c]}, {"unit", units.at(c)}});
  const std::string side = csv_path.substr(0, csv_path.size() - 4) + ".units.json";
  writeFileAtomically(side, [&](std::ostream& os) { os << u.dump(1) << '\n'; });
}

void writeResultsJson(const std::string& path, const Model& m, const SimulationResult& r) {
  nlohmann::json j;
  j["model"] = m.name;
  j["summary"] = {{"degrees_of_freedom", r.info.dof()},
                  {"coordinates", r.info.coordinates},
                  {"redundant_constraints", r.info.redundant()},
                  {"steps", r.stats.steps},
                  {"rhs_evaluations", r.rhs_evaluations},
                  {"repartitions", r.repartitions},
                  {"singular_passes", r.singular_passes},
                  {"singular_seconds", r.singular_seconds},
                  {"max_position_residual", r.max_position_residual},
                  {"wall_seconds", r.wall_seconds}};
  nlohmann::json ch = nlohmann::json::array();
  for (const Channel& c : r.channels) ch.push_back({{"name", c.name}, {"unit", c.unit}, {"values", c.values}});
  j["channels"] = ch;
  writeFileAtomically(path, [&](std::ostream& os) { os << j.dump(1) << '\n'; });
}

void writeResults(const std::string& path, const Model& m, const SimulationResult& r) {
  auto ends = [&](const char* s) {
    const std::string e(s);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".csv")) {
    writeResultsCsv(path, r);
    std::vector<std::string> names, units;
    for (const Channel& c : r.channels) {
      names.push_back(c.name);
      units.push_back(c.unit);
    }
    writeUnitsSidecar(path, names, units);
  } else if (ends(".json")) writeResultsJson(path, m, r);
  else throw InputError(path, "--out", "output file must end in .csv or .json");
}

}  // namespace camber
