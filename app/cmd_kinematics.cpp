// camber kinematics MODEL.json --coordinate JOINT.COORD --range FROM:TO --tire NAME [--points N]
//   [--out FILE.csv] [--params hp_* [--derivatives-out FILE.csv] [--curve-derivatives-out FILE.csv]]
// Suspension kinematic curves over wheel travel (engine/kinematics/suspension.hpp): bump steer,
// camber gain, half-track change, roll-centre height, kingpin inclination, caster and offset;
// with --params, their exact derivatives with respect to hardpoints at the design position and
// along the curve at fixed travel.
#include <cmath>
#include <cstdio>
#include <string>

#include "app/commands.hpp"
#include "app/options.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/io/results.hpp"
#include "engine/kinematics/suspension.hpp"
#include "engine/sensitivity/direct_differentiation.hpp"

namespace camber::app {
namespace {

// The characteristics of a KinematicsPoint in the CSV files' column order, with their units.
const std::vector<std::string> kFieldNames = {"steer", "camber", "half_track", "contact_x", "roll_centre", "dsteer_dtravel",
                                              "dcamber_dtravel", "dx_dtravel", "kingpin", "caster", "kingpin_offset"};
const std::vector<std::string> kFieldUnits = {"rad", "rad", "m", "m", "m", "rad/m", "rad/m", "m/m", "rad", "rad", "m"};
std::vector<double> fields(const KinematicsPoint& p) {
  return {p.steer, p.camber, p.half_track, p.contact_x, p.roll_centre, p.dsteer_dtravel, p.dcamber_dtravel,
          p.dx_dtravel, p.kingpin, p.caster, p.kingpin_offset};
}
// Column names and units: `lead` columns first, then the characteristics, their units followed
// by `per` (the derivatives' "/(parameter unit)").
void columns(std::vector<std::string> lead_names, std::vector<std::string> lead_units, const std::string& per,
             std::vector<std::string>& names, std::vector<std::string>& units) {
  names = std::move(lead_names);
  units = std::move(lead_units);
  names.insert(names.end(), kFieldNames.begin(), kFieldNames.end());
  for (const std::string& u : kFieldUnits) units.push_back(u + per);
}

// The derivatives at the design position: per millimetre of the parameter when it is a length
// (a hardpoint), per milliradian of an angle (an axis inclination), else per unit.
void printDerivatives(const Model& m, const KinematicsResult& r, const std::string& csv) {
  const double deg = 180.0 / M_PI;
  std::printf("\nSensitivity of the design-position characteristics (q = 0) to the parameters, exact (forward AD through "
              "the loops' position and velocity problems), per mm of a hardpoint:\n");
  std::printf("  %-12s %12s %14s %13s %11s %13s %11s %12s %13s\n", "parameter", "toe[deg/mm]", "bumpst[d/m/mm]",
              "cambgain[d/m/mm]", "RC[mm/mm]", "path[mm/m/mm]", "KPI[deg/mm]", "cast[deg/mm]", "offset[mm/mm]");
  for (size_t j = 0; j < r.params.size(); ++j) {
    const Parameter& p = m.parameters[static_cast<size_t>(r.params[j])];
    const double per = p.unit == "m" || p.unit == "rad" ? 1e-3 : 1.0;  // per mm or mrad, or per unit
    const std::string note = p.unit == "m" ? "" : p.unit == "rad" ? "  (per mrad)" : "  (per " + p.unit + ")";
    const KinematicsPoint& d = r.derivatives[j];
    std::printf("  %-12s %12.5f %14.4f %13.4f %11.3f %13.4f %11.5f %12.5f %13.4f%s\n", p.name.c_str(), d.steer * deg * per,
                d.dsteer_dtravel * deg * per, d.dcamber_dtravel * deg * per, 1e3 * d.roll_centre * per,
                1e3 * d.dx_dtravel * per, d.kingpin * deg * per, d.caster * deg * per, 1e3 * d.kingpin_offset * per,
                note.c_str());
  }
  std::printf("  (toe and camber at design height do not move: every point is given there; a hardpoint changes the slopes "
              "and the axis)\n");
  if (csv.empty()) return;
  // Per unit of the row's parameter (m for a hardpoint): "rad/(parameter unit)".
  std::vector<std::string> names, units;
  columns({"parameter"}, {""}, "/(parameter unit)", names, units);
  writeFileAtomically(csv, [&](std::ostream& os) {
    for (size_t c = 0; c < names.size(); ++c) os << (c ? "," : "") << names[c];
    os << "\n";
    for (size_t j = 0; j < r.params.size(); ++j) {
      const KinematicsPoint& d = r.derivatives[j];
      std::string row = m.parameters[static_cast<size_t>(r.params[j])].name;
      for (double v : fields(d)) {
        row += ',';
        appendCsvNumber(row, v, 10);
      }
      os << row << "\n";
    }
  });
  writeUnitsSidecar(csv, names, units);
  std::printf("wrote %s and its .units.json\n", csv.c_str());
}

// The derivatives along the curve at fixed travel: a row per parameter and sweep point.
void writeCurveDerivatives(const Model& m, const KinematicsResult& r, const std::string& csv) {
  const std::string per = "/(parameter unit)";
  std::vector<std::string> names, units;
  columns({"parameter", "q", "travel", "dq"}, {"", r.coordinate_unit, "m", r.coordinate_unit + per}, per, names, units);
  writeFileAtomically(csv, [&](std::ostream& os) {
    for (size_t c = 0; c < names.size(); ++c) os << (c ? "," : "") << names[c];
    os << "\n";
    for (size_t j = 0; j < r.params.size(); ++j)
      for (size_t i = 0; i < r.points.size(); ++i) {
        const KinematicsPoint& p = r.points[i];
        const KinematicsPoint& d = r.curve_derivatives[j][i];
        std::string row = m.parameters[static_cast<size_t>(r.params[j])].name;
        std::vector<double> values = {p.q, p.travel, d.q};
        const std::vector<double> f = fields(d);
        values.insert(values.end(), f.begin(), f.end());
        for (double v : values) {
          row += ',';
          appendCsvNumber(row, v + 0.0, 10);  // + 0.0: no "-0" where a derivative vanishes
        }
        os << row << "\n";
      }
  });
  writeUnitsSidecar(csv, names, units);
  std::printf("wrote %s (the characteristics' derivatives along the curve, travel held) and its .units.json\n", csv.c_str());
}

}  // namespace

void registerKinematics(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "kinematics", "Suspension kinematics over wheel travel: bump steer, camber gain, track change, roll centre, kingpin");
  static std::string file, coordinate, range, tire, out, params, derivatives_out, curve_out;
  static int points = 21;
  static std::vector<std::string> sets;
  cmd->add_option("model", file, "Vehicle model file (JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--coordinate", coordinate,
                  "The joint coordinate swept, JOINT.COORDINATE (a wishbone angle: lower_arm_fl.angle on the coach)")
      ->required();
  cmd->add_option("--range", range, "FROM:TO of the coordinate [rad or m, its unit]")->required();
  cmd->add_option("--tire", tire, "The tire whose wheel is reported (fl on the coach)")->required();
  cmd->add_option("--points", points, "Points of the sweep")->check(CLI::Range(2, 100000))->capture_default_str();
  cmd->add_option("--set", sets, "Override a named parameter: NAME=VALUE (SI units)");
  cmd->add_option("--out", out, "Also write the curves as CSV (a .units.json beside it)");
  cmd->add_option("--params", params,
                  "Also the characteristics' exact derivatives at the design position with respect to these parameters: "
                  "comma-separated names or patterns with '*' (hp_*: the coach's front hardpoints)");
  cmd->add_option("--derivatives-out", derivatives_out, "With --params: write the derivatives as CSV (a .units.json beside it)");
  cmd->add_option("--curve-derivatives-out", curve_out,
                  "With --params: write the derivatives along the curve, at each point's travel held fixed, as CSV "
                  "(a row per parameter and point; a .units.json beside it)");
  cmd->callback([] {
    KinematicsOptions o;
    o.coordinate = coordinate;
    o.tire = tire;
    o.points = points;
    const auto colon = range.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      size_t u1 = 0, u2 = 0;
      o.from = std::stod(range.substr(0, colon), &u1);
      o.to = std::stod(range.substr(colon + 1), &u2);
      if (u1 != colon || u2 != range.size() - colon - 1 || !std::isfinite(o.from) || !std::isfinite(o.to))
        throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw InputError("", "--range " + range, "expected FROM:TO, two finite numbers (the coordinate's unit)");
    }
    if (!out.empty() && (out.size() < 4 || out.substr(out.size() - 4) != ".csv"))
      throw InputError(out, "--out", "the curves are written as CSV: give a file ending in .csv");
    if (!derivatives_out.empty() && params.empty())
      throw InputError("", "--derivatives-out", "give --params: the parameters to differentiate with respect to");
    if (!derivatives_out.empty() && (derivatives_out.size() < 4 || derivatives_out.substr(derivatives_out.size() - 4) != ".csv"))
      throw InputError(derivatives_out, "--derivatives-out", "the derivatives are written as CSV: give a file ending in .csv");
    if (!curve_out.empty() && params.empty())
      throw InputError("", "--curve-derivatives-out", "give --params: the parameters to differentiate with respect to");
    if (!curve_out.empty() && (curve_out.size() < 4 || curve_out.substr(curve_out.size() - 4) != ".csv"))
      throw InputError(curve_out, "--curve-derivatives-out", "the derivatives are written as CSV: give a file ending in .csv");
    const Model m = loadModel(file, parseSets(sets));
    if (!params.empty()) o.params = selectParameters(m, splitCommaList(params));
    const KinematicsResult r = suspensionKinematics(m, o);
    const double deg = 180.0 / M_PI;
    std::printf("%s: kinematics of tire %s over %s (bodywork and steering held)%s\n", m.name.c_str(), tire.c_str(),
                coordinate.c_str(),
                r.has_kingpin ? (", kingpin axis through " + r.kingpin_joints[0] + " and " + r.kingpin_joints[1]).c_str()
                              : ", no kingpin (the carrier has no two ball joints on a near-vertical axis)");
    std::printf("  %10s %9s %9s %9s %11s %10s %11s %11s %10s %9s %9s %10s\n", ("q [" + r.coordinate_unit + "]").c_str(),
                "travel[mm]", "toe[deg]", "camb[deg]", "halftrack[m]", "RC[mm]", "bumpst[d/m]", "cambgain[d/m]",
                "path[mm/m]", "KPI[deg]", "cast[deg]", "offset[mm]");
    for (const KinematicsPoint& p : r.points)
      std::printf("  %10.5f %9.2f %9.4f %9.4f %11.4f %10.1f %11.3f %11.3f %10.1f %9.3f %9.3f %10.1f\n", p.q, 1e3 * p.travel,
                  p.steer * deg, p.camber * deg, p.half_track, 1e3 * p.roll_centre, p.dsteer_dtravel * deg,
                  p.dcamber_dtravel * deg, 1e3 * p.dx_dtravel, p.kingpin * deg, p.caster * deg, 1e3 * p.kingpin_offset);
    std::printf("  (toe: steer angle relative to the bodywork, positive left; camber positive with the top outwards; RC: "
                "roll-centre height above the contact point; bump steer and camber gain per metre of travel; path: the wheel "
                "centre's fore-aft motion per metre of travel, positive forward)\n");
    if (!r.params.empty()) printDerivatives(m, r, derivatives_out);
    if (!curve_out.empty()) writeCurveDerivatives(m, r, curve_out);
    if (out.empty()) return;
    std::vector<std::string> names, units;
    columns({"q", "travel"}, {r.coordinate_unit, "m"}, "", names, units);
    writeFileAtomically(out, [&](std::ostream& os) {
      for (size_t c = 0; c < names.size(); ++c) os << (c ? "," : "") << names[c];
      os << "\n";
      for (const KinematicsPoint& p : r.points) {
        std::string row;
        appendCsvNumber(row, p.q, 10);
        row += ',';
        appendCsvNumber(row, p.travel, 10);
        for (double v : fields(p)) {
          row += ',';
          appendCsvNumber(row, v, 10);
        }
        os << row << "\n";
      }
    });
    writeUnitsSidecar(out, names, units);
    std::printf("wrote %s and its .units.json\n", out.c_str());
  });
}

}  // namespace camber::app
