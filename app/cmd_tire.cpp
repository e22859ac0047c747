// camber tire FILE.tir --fz N [--kappa K] [--alpha RAD] [--gamma RAD] [--vx M/S] [--sweep alpha|kappa]
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "app/options.hpp"
#include "app/commands.hpp"
#include "engine/core/errors.hpp"
#include "engine/tires/pac2002.hpp"
#include "engine/tires/tir_file.hpp"

namespace camber::app {

void registerTire(CLI::App& app) {
  auto* cmd = app.add_subcommand("tire", "Evaluate a PAC2002 tire property file: forces and moments (N, N m), W axes");
  static std::string file, sweep, side = "file";
  static double fz = 0, kappa = 0, alpha = 0, gamma = 0, vx = 16.7, from = 0, to = 0;
  static int points = 41;
  cmd->add_option("tir", file, "Tire property file (.tir, PAC2002)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--fz", fz, "Vertical load [N], > 0")->required()->check(kFinitePositive);
  cmd->add_option("--kappa", kappa, "Longitudinal slip [-]")->capture_default_str()->check(kFinite);
  cmd->add_option("--alpha", alpha, "Slip angle [rad] (radians, not degrees)")->capture_default_str()->check(kFinite);
  cmd->add_option("--gamma", gamma, "Inclination (camber) angle [rad] (radians, not degrees)")->capture_default_str()->check(kFinite);
  cmd->add_option("--vx", vx, "Forward speed of the wheel centre [m/s]")->capture_default_str()->check(kFinite);
  cmd->add_option("--side", side, "Mounted side: file (the file's TYRESIDE), left or right")
      ->check(CLI::IsMember({"file", "left", "right"}))->capture_default_str();
  cmd->add_option("--sweep", sweep, "Print a CSV curve over alpha [rad] or kappa [-]")->check(CLI::IsMember({"alpha", "kappa"}));
  cmd->add_option("--from", from, "Sweep start (default: -0.3 rad or -0.5)")->check(kFinite);
  cmd->add_option("--to", to, "Sweep end (default: 0.3 rad or 0.5)")->check(kFinite);
  cmd->add_option("--points", points, "Sweep points")->check(CLI::Range(2, 100000))->capture_default_str();
  cmd->callback([] {
    const TireProperties tp = loadTirFile(file);
    // Angles are radians: --alpha 5 means 286 degrees. Say so where a value looks like degrees.
    auto warnAngle = [](const char* what, double v) {
      if (std::abs(v) > 1.5707963267948966)
        std::fprintf(stderr, "camber: warning: %s = %.6g rad is %.4g degrees (beyond +-90 degrees): angles are in radians\n",
                     what, v, v * 57.29577951308232);
    };
    warnAngle("--alpha", alpha);
    warnAngle("--gamma", gamma);
    if (sweep == "alpha") warnAngle("--from", from), warnAngle("--to", to);
    for (const std::string& w : tp.warnings) std::fprintf(stderr, "camber: warning: %s: %s\n", file.c_str(), w.c_str());
    std::optional<TireSide> s;
    if (side == "left") s = TireSide::Left;
    if (side == "right") s = TireSide::Right;
    // Finite inputs far outside the tire's range (e.g. --vx 1e308) can overflow the formulas: refuse
    // them by name rather than print null (JSON) or nan (CSV).
    auto eval = [&](double k, double a) {
      const TireForces<double> f = pac2002Forces<double>(tp, fz, k, a, gamma, vx, 1.0, s);
      const std::pair<const char*, double> out[] = {{"Fx", f.fx}, {"Fy", f.fy}, {"Fz", f.fz},
                                                    {"Mx", f.mx}, {"My", f.my}, {"Mz", f.mz}};
      for (const auto& [name, v] : out)
        if (!std::isfinite(v)) {
          char at[200];
          std::snprintf(at, sizeof at, "--fz %.6g --kappa %.6g --alpha %.6g --gamma %.6g --vx %.6g", fz, k, a, gamma, vx);
          throw InputError(file, at, std::string("inputs outside the range the Magic Formula can be evaluated in: ") +
                                         name + " is not finite there (SI units: N, rad, m/s)");
        }
      return f;
    };
    if (sweep.empty()) {
      const TireForces<double> f = eval(kappa, alpha);
      nlohmann::json j = {{"inputs", {{"fz_N", fz}, {"kappa", kappa}, {"alpha_rad", alpha}, {"gamma_rad", gamma}, {"vx_m_s", vx}}},
                          {"Fx_N", f.fx}, {"Fy_N", f.fy}, {"Fz_N", f.fz}, {"Mx_Nm", f.mx}, {"My_Nm", f.my}, {"Mz_Nm", f.mz}};
      std::printf("%s\n", j.dump(2).c_str());
      return;
    }
    const bool a = sweep == "alpha";
    const double lo = from != to ? from : (a ? -0.3 : -0.5), hi = from != to ? to : (a ? 0.3 : 0.5);
    std::printf("%s,Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm\n", a ? "alpha_rad" : "kappa");
    for (int i = 0; i < points; ++i) {
      const double x = lo + (hi - lo) * i / (points - 1);
      const TireForces<double> f = a ? eval(kappa, x) : eval(x, alpha);
      std::printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", x, f.fx, f.fy, f.fz, f.mx, f.my, f.mz);  // full precision
    }
  });
}

}  // namespace camber::app
