#pragma once
// TNO / ADAMS tire property files (.tir) for the PAC2002 Magic Formula tire.
//
// Accepted formats: PROPERTY_FILE_FORMAT = 'PAC2002', or 'MF_05' together with FITTYP = 6 or 21
// (MF-Tyre 5.x, whose steady-state equations PAC2002 shares); FITTYP, when present, must be 6 or
// 21. MF 6.1 / 6.2 files (FITTYP 61 / 62, PROPERTY_FILE_FORMAT 'MF_61' / 'MF_62') are rejected:
// their equations (turn slip, pressure terms, new Kya and Mx forms) are not implemented.
// Units: SI only ([UNITS] LENGTH 'meter', FORCE 'newton', ANGLE 'radian', MASS 'kg',
// TIME 'second', PRESSURE 'pascal'); a file without [UNITS] is taken as SI.
//
// Syntax: `[SECTION]` headers, `KEY = value` lines, `$` and `!` start comments (outside quotes),
// values are numbers or quoted strings ('...' or "..."). Unknown sections (e.g. [SHAPE]) are
// skipped and unknown keys ignored; both are listed in TireProperties::warnings with their line.
// Malformed lines, malformed numbers, duplicate keys and invalid values throw camber::InputError
// naming the file, the line ("line N") or the key, and what was expected.
//
// Field names are the TNO key names. Absent coefficients default to 0 and absent scaling
// factors (L...) to 1, as in the PAC2002 convention; UNLOADED_RADIUS, FNOMIN and
// VERTICAL_STIFFNESS are required.
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace camber {

// Side of the vehicle a tire is mounted on (and the file's TYRESIDE, the side it was measured on).
enum class TireSide { Left, Right };

struct TireProperties {
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  // --- provenance and diagnostics ---
  std::string file;                   // path or label the properties were read from
  std::vector<std::string> warnings;  // skipped sections, ignored keys ("line N: ...")

  // --- [MODEL] ---
  std::string PROPERTY_FILE_FORMAT;   // upper case, e.g. "PAC2002"; empty if absent
  int FITTYP = 0;                     // 0 if absent
  int USE_MODE = 4;                   // 3 uncombined, 4 combined (13/14: relaxation ignored)
  double LONGVL = 16.7;               // reference (measurement) speed [m/s]
  double VXLOW = 1.0;                 // below |vx| < VXLOW forces are faded out [m/s]
  TireSide TYRESIDE = TireSide::Left; // side the tire was measured on

  // --- [DIMENSION] ---
  double UNLOADED_RADIUS = 0;  // required [m]
  double WIDTH = 0, ASPECT_RATIO = 0, RIM_RADIUS = 0, RIM_WIDTH = 0, BOTTOMING_RADIUS = 0;

  // --- [TIRE_CONDITIONS] ---
  double IP = 0, IP_NOM = 0;  // inflation pressure, nominal [Pa] (pressure terms unsupported)

  // --- [VERTICAL] ---
  double VERTICAL_STIFFNESS = 0;  // required [N/m]
  double VERTICAL_DAMPING = 0;    // [N s/m]
  double FNOMIN = 0;              // required, nominal load Fz0 [N]
  double DREFF = 0, BREFF = 0, FREFF = 0;  // effective rolling radius (MF-Tyre 5.2)
  double DYNAMIC_STIFFNESS = 0, DYNAMIC_DAMPING = 0;

  // --- validity ranges (absent: no clamping) ---
  double KPUMIN = -kInf, KPUMAX = kInf;  // [LONG_SLIP_RANGE]
  double ALPMIN = -kInf, ALPMAX = kInf;  // [SLIP_ANGLE_RANGE] [rad]
  double CAMMIN = -kInf, CAMMAX = kInf;  // [INCLINATION_ANGLE_RANGE] [rad]
  double FZMIN = 0, FZMAX = kInf;        // [VERTICAL_FORCE_RANGE] [N]

  // --- [SCALING_COEFFICIENTS] (default 1) ---
  double LFZO = 1, LCX = 1, LMUX = 1, LEX = 1, LKX = 1, LHX = 1, LVX = 1, LGAX = 1;
  double LCY = 1, LMUY = 1, LEY = 1, LKY = 1, LHY = 1, LVY = 1, LGAY = 1, LKYG = 1;
  double LTR = 1, LRES = 1, LGAZ = 1, LXAL = 1, LYKA = 1, LVYKA = 1, LS = 1;
  double LSGKP = 1, LSGAL = 1, LGYR = 1, LMX = 1, LVMX = 1, LMY = 1, LCZ = 1, LIP = 1;

  // --- [LONGITUDINAL_COEFFICIENTS] ---
  double PCX1 = 0, PDX1 = 0, PDX2 = 0, PDX3 = 0, PEX1 = 0, PEX2 = 0, PEX3 = 0, PEX4 = 0;
  double PKX1 = 0, PKX2 = 0, PKX3 = 0, PHX1 = 0, PHX2 = 0, PVX1 = 0, PVX2 = 0;
  double RBX1 = 0, RBX2 = 0, RCX1 = 0, REX1 = 0, REX2 = 0, RHX1 = 0;
  double PTX1 = 0, PTX2 = 0, PTX3 = 0, PTX4 = 0;  // relaxation (read, not used)
  double PPX1 = 0, PPX2 = 0, PPX3 = 0, PPX4 = 0;  // pressure (must be inert)

  // --- [OVERTURNING_COEFFICIENTS] ---
  double QSX1 = 0, QSX2 = 0, QSX3 = 0, QSX4 = 0, QSX5 = 0, QSX6 = 0, QSX7 = 0, QSX8 = 0;
  double QSX9 = 0, QSX10 = 0, QSX11 = 0, QPX1 = 0;

  // --- [LATERAL_COEFFICIENTS] ---
  double PCY1 = 0, PDY1 = 0, PDY2 = 0, PDY3 = 0, PEY1 = 0, PEY2 = 0, PEY3 = 0, PEY4 = 0;
  double PKY1 = 0, PKY2 = 0, PKY3 = 0, PHY1 = 0, PHY2 = 0, PHY3 = 0;
  double PVY1 = 0, PVY2 = 0, PVY3 = 0, PVY4 = 0;
  double RBY1 = 0, RBY2 = 0, RBY3 = 0, RCY1 = 0, REY1 = 0, REY2 = 0, RHY1 = 0, RHY2 = 0;
  double RVY1 = 0, RVY2 = 0, RVY3 = 0, RVY4 = 0, RVY5 = 0, RVY6 = 0;
  double PTY1 = 0, PTY2 = 0, PTY3 = 0;            // relaxation (read, not used)
  double PPY1 = 0, PPY2 = 0, PPY3 = 0, PPY4 = 0;  // pressure (must be inert)

  // --- [ROLLING_COEFFICIENTS] ---
  double QSY1 = 0, QSY2 = 0, QSY3 = 0, QSY4 = 0;
  double QSY5 = 0, QSY6 = 0, QSY7 = 0, QSY8 = 0;  // MF 6.1 terms (must be 0)

  // --- [ALIGNING_COEFFICIENTS] ---
  double QBZ1 = 0, QBZ2 = 0, QBZ3 = 0, QBZ4 = 0, QBZ5 = 0, QBZ9 = 0, QBZ10 = 0, QCZ1 = 0;
  double QDZ1 = 0, QDZ2 = 0, QDZ3 = 0, QDZ4 = 0, QDZ6 = 0, QDZ7 = 0, QDZ8 = 0, QDZ9 = 0;
  double QEZ1 = 0, QEZ2 = 0, QEZ3 = 0, QEZ4 = 0, QEZ5 = 0;
  double QHZ1 = 0, QHZ2 = 0, QHZ3 = 0, QHZ4 = 0, QPZ1 = 0, QPZ2 = 0;
  double SSZ1 = 0, SSZ2 = 0, SSZ3 = 0, SSZ4 = 0, QTZ1 = 0, MBELT = 0;
};

// Reads and checks a .tir file. Throws camber::InputError (file, "line N" or key, what).
TireProperties loadTirFile(const std::filesystem::path& path);

// Same, from the text of a .tir file; `file` is the name used in messages.
TireProperties parseTirText(const std::string& text, const std::string& file);

}  // namespace camber
