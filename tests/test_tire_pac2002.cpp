// PAC2002 Magic Formula tire and .tir reader: reference values, signs, continuity, AD, errors.
#include <adolc/adolc.h>
#include <adolc/adtl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <string>
#include <utility>

#include "engine/core/errors.hpp"
#include "engine/tires/pac2002.hpp"
#include "engine/tires/tir_file.hpp"

namespace {

using camber::InputError;
using camber::pac2002Coefficients;
using camber::pac2002Forces;
using camber::TireForces;
using camber::TireProperties;
using camber::TireSide;

const std::string kTirPath =
    std::string(CAMBER_SOURCE_DIR) + "/assets/tires/truck_315-80R22.5_pac2002.tir";

const TireProperties& truck() {
  static const TireProperties p = camber::loadTirFile(kTirPath);
  return p;
}

constexpr double kFz0 = 35000.0;  // FNOMIN of the truck file
constexpr double kV = 16.7;       // evaluation speed (LONGVL, above VXLOW)

TireForces<double> eval(const TireProperties& p, double fz, double kappa, double alpha,
                        double gamma = 0.0, double vx = kV) {
  return pac2002Forces<double>(p, fz, kappa, alpha, gamma, vx);
}

double centralDiff(const std::function<double(double)>& f, double x, double h) {
  return (f(x + h) - f(x - h)) / (2.0 * h);
}

// Half the range (max - min) of a sampled curve: the peak factor D, free of vertical shifts.
struct Sweep {
  double max = -1e300, min = 1e300;
  double halfRange() const { return 0.5 * (max - min); }
};

Sweep sweep(const std::function<double(double)>& f, double lo, double hi, int n) {
  Sweep s;
  for (int i = 0; i <= n; ++i) {
    const double v = f(lo + (hi - lo) * i / n);
    s.max = std::max(s.max, v);
    s.min = std::min(s.min, v);
  }
  return s;
}

double relErr(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

// ------------------------------------------------------------------------------------------
// Reading the reference file
// ------------------------------------------------------------------------------------------

TEST(TirFile, ReadsReferenceTruckFile) {
  const TireProperties& p = truck();
  EXPECT_EQ(p.PROPERTY_FILE_FORMAT, "PAC2002");
  EXPECT_EQ(p.TYRESIDE, TireSide::Left);
  EXPECT_EQ(p.USE_MODE, 4);
  EXPECT_DOUBLE_EQ(p.FNOMIN, 35000.0);
  EXPECT_DOUBLE_EQ(p.UNLOADED_RADIUS, 0.548);
  EXPECT_DOUBLE_EQ(p.VERTICAL_STIFFNESS, 1e6);
  EXPECT_DOUBLE_EQ(p.VERTICAL_DAMPING, 5000.0);
  EXPECT_DOUBLE_EQ(p.VXLOW, 1.0);
  EXPECT_DOUBLE_EQ(p.LONGVL, 16.7);
  EXPECT_DOUBLE_EQ(p.PKY1, -10.289);
  EXPECT_DOUBLE_EQ(p.PEX4, 2.6509e-6);
  EXPECT_DOUBLE_EQ(p.QSY1, 0.008);
  EXPECT_DOUBLE_EQ(p.FZMAX, 78750.0);
  EXPECT_DOUBLE_EQ(p.CAMMIN, -0.26181);
  EXPECT_DOUBLE_EQ(p.LKYG, 1.0);  // given as LKG
  for (const auto& w : p.warnings) std::cout << "  tir warning: " << w << "\n";
  EXPECT_TRUE(p.warnings.empty());
}

// ------------------------------------------------------------------------------------------
// The four independent reference values of assets/tires/SOURCE.md
// ------------------------------------------------------------------------------------------

TEST(Pac2002Reference, LongitudinalSlipStiffness) {
  const TireProperties& p = truck();
  const auto c = pac2002Coefficients<double>(p, kFz0, 0.0);
  const auto fx = [&](double k) { return eval(p, kFz0, k, 0.0).fx; };
  const double fd = centralDiff(fx, 0.0, 1e-6);
  const double fd0 = centralDiff(fx, -c.shx, 1e-6);
  std::cout << std::setprecision(9) << "  Kxk coefficient = " << c.kxk
            << " N, central FD at kappa=0 = " << fd
            << " N, at kappa_x=0 = " << fd0 << " N\n";
  EXPECT_LT(relErr(c.kxk, 519680.0), 1e-3);
  EXPECT_LT(relErr(fd, 519680.0), 1e-3);
  EXPECT_LT(relErr(fd0, 519680.0), 1e-4);
}

TEST(Pac2002Reference, CorneringStiffness) {
  const TireProperties& p = truck();
  const auto c = pac2002Coefficients<double>(p, kFz0, 0.0);
  // Slope at the curve's own origin (alpha_y = 0) and at alpha = 0
  const double fd0 =
      centralDiff([&](double a) { return eval(p, kFz0, 0.0, a).fy; }, -c.shy, 1e-7);
  const double fd = centralDiff([&](double a) { return eval(p, kFz0, 0.0, a).fy; }, 0.0, 1e-7);
  std::cout << std::setprecision(9) << "  Kya coefficient = " << c.kya
            << " N/rad, FD at alpha_y=0 = " << fd0
            << ", FD at alpha=0 = " << fd << "\n";
  EXPECT_LT(relErr(c.kya, -198180.5), 1e-3);
  EXPECT_LT(relErr(fd0, -198180.5), 1e-3);
  // (at alpha = 0 the curve is sampled PHY1 = 0.0057 rad off its origin: 0.2 % lower slope)
  EXPECT_LT(relErr(fd, -198180.5), 3e-3);
  // ISO sign with TYRESIDE LEFT: positive slip angle gives a negative (restoring) side force,
  // on either side of the vehicle (mirroring keeps the stiffness, flips the shifts)
  const double fd_right = centralDiff(
      [&](double a) {
        return pac2002Forces<double>(p, kFz0, 0.0, a, 0.0, kV, 1.0, TireSide::Right).fy;
      },
      c.shy, 1e-7);
  EXPECT_LT(relErr(fd_right, -198180.5), 1e-3);
}

TEST(Pac2002Reference, LongitudinalPeak) {
  const TireProperties& p = truck();
  const Sweep s = sweep([&](double k) { return eval(p, kFz0, k, 0.0).fx; }, -1.0, 1.0, 20000);
  const auto c = pac2002Coefficients<double>(p, kFz0, 0.0);
  std::cout << std::setprecision(9) << "  Fx sweep: max = " << s.max << " N, min = " << s.min
            << " N, (max-min)/2 = " << s.halfRange() << " N, Dx coefficient = " << c.dx << "\n";
  EXPECT_LT(relErr(s.halfRange(), 27212.9), 5e-3);
  EXPECT_LT(relErr(s.max, 27212.9), 5e-3);
  EXPECT_LT(relErr(-s.min, 27212.9), 5e-3);
  EXPECT_LT(relErr(c.dx, 27212.9), 1e-5);
}

TEST(Pac2002Reference, LateralPeak) {
  const TireProperties& p = truck();
  const Sweep s = sweep([&](double a) { return eval(p, kFz0, 0.0, a).fy; }, -1.2, 1.2, 24000);
  const auto c = pac2002Coefficients<double>(p, kFz0, 0.0);
  std::cout << std::setprecision(9) << "  Fy sweep: max = " << s.max << " N, min = " << s.min
            << " N, (max-min)/2 = " << s.halfRange() << " N, Dy coefficient = " << c.dy
            << ", SVy = " << c.svy << " N\n";
  // The file's vertical shift SVy (PVY1 Fz = 533 N) lifts the curve: its half range is Dy
  EXPECT_LT(relErr(s.halfRange(), 25884.9), 5e-3);
  EXPECT_LT(relErr(std::fabs(c.dy), 25884.9), 1e-5);
  EXPECT_NEAR(s.max, std::fabs(c.dy) + c.svy, 5e-3 * 25884.9);
  EXPECT_NEAR(s.min, -std::fabs(c.dy) + c.svy, 5e-3 * 25884.9);
}

// ------------------------------------------------------------------------------------------
// Signs and symmetry
// ------------------------------------------------------------------------------------------

// The truck file has lateral shifts and an asymmetric curvature (PHY*, PVY*, PEY3 != 0).
TireProperties symmetricLateral(TireProperties p) {
  p.PHY1 = p.PHY2 = p.PHY3 = 0;
  p.PVY1 = p.PVY2 = p.PVY3 = p.PVY4 = 0;
  p.PEY3 = 0;
  return p;
}

TEST(Pac2002Symmetry, FileHasLateralShifts) {
  const TireProperties& p = truck();
  EXPECT_NE(p.PHY1, 0.0);
  EXPECT_NE(p.PVY1, 0.0);
  // With the shifts, Fy(alpha) + Fy(-alpha) is the shift-induced offset, not zero
  const double asym = eval(p, kFz0, 0.0, 0.05).fy + eval(p, kFz0, 0.0, -0.05).fy;
  EXPECT_GT(std::fabs(asym), 100.0);
}

TEST(Pac2002Symmetry, LateralForceIsOddWithoutShifts) {
  const TireProperties p = symmetricLateral(truck());
  for (double a : {1e-4, 0.01, 0.05, 0.1, 0.2, 0.5, 1.0}) {
    const double fp = eval(p, kFz0, 0.0, a).fy, fm = eval(p, kFz0, 0.0, -a).fy;
    EXPECT_NEAR(fp, -fm, 1e-9 * std::fabs(fp) + 1e-9) << "alpha = " << a;
    EXPECT_LT(fp, 0.0) << "alpha = " << a;  // ISO: positive slip angle, negative side force
  }
  EXPECT_NEAR(eval(p, kFz0, 0.0, 0.0).fy, 0.0, 1e-9);
}

TEST(Pac2002Symmetry, LongitudinalForceSigns) {
  const TireProperties& p = truck();
  // Driving slip pushes forward, braking slip backward, growing in the linear range
  double prev = eval(p, kFz0, -0.5, 0.0).fx;
  EXPECT_LT(prev, -0.7 * 27212.9);  // past the peak, Fx falls off (Ex < 1)
  EXPECT_GT(prev, -27212.9);
  for (double k = -0.04; k <= 0.04001; k += 0.005) {
    const double f = eval(p, kFz0, k, 0.0).fx;
    EXPECT_GT(f, prev) << "kappa = " << k;
    if (k > 0.002) {
      EXPECT_GT(f, 0.0) << "kappa = " << k;
    }
    if (k < -0.002) {
      EXPECT_LT(f, 0.0) << "kappa = " << k;
    }
    prev = f;
  }
  EXPECT_GT(eval(p, kFz0, 0.5, 0.0).fx, 0.7 * 27212.9);
  EXPECT_LT(eval(p, kFz0, 0.5, 0.0).fx, 27212.9);
  // Without the longitudinal shifts and PEX4 the curve is exactly odd
  TireProperties q = p;
  q.PHX1 = q.PHX2 = q.PVX1 = q.PVX2 = q.PEX4 = 0;
  for (double k : {0.001, 0.05, 0.2, 0.8})
    EXPECT_NEAR(eval(q, kFz0, k, 0.0).fx, -eval(q, kFz0, -k, 0.0).fx, 1e-8) << k;
}

TEST(Pac2002Symmetry, AligningMomentRestoresSlip) {
  const TireProperties& p = truck();
  // Pneumatic trail behind the contact centre: Mz opposes the slip angle for small |alpha|
  EXPECT_GT(eval(p, kFz0, 0.0, 0.03).mz, 0.0);
  EXPECT_LT(eval(p, kFz0, 0.0, -0.03).mz, 0.0);
  // The trail collapses at large slip: |Mz| peaks and falls
  EXPECT_LT(std::fabs(eval(p, kFz0, 0.0, 0.4).mz), std::fabs(eval(p, kFz0, 0.0, 0.05).mz));
}

TEST(Pac2002Symmetry, MirroredSideIsReflection) {
  const TireProperties& p = truck();
  for (double a : {-0.2, -0.01, 0.0, 0.03, 0.3}) {
    const double k = 0.04, g = 0.05;
    const auto l = pac2002Forces<double>(p, kFz0, k, -a, -g, kV, 1.0, TireSide::Left);
    const auto r = pac2002Forces<double>(p, kFz0, k, a, g, kV, 1.0, TireSide::Right);
    EXPECT_DOUBLE_EQ(r.fx, l.fx);
    EXPECT_DOUBLE_EQ(r.fy, -l.fy);
    EXPECT_DOUBLE_EQ(r.mx, -l.mx);
    EXPECT_DOUBLE_EQ(r.my, l.my);
    EXPECT_DOUBLE_EQ(r.mz, -l.mz);
  }
  // Default side is the file's own side
  const auto d = pac2002Forces<double>(p, kFz0, 0.02, 0.03, 0.01, kV);
  const auto l = pac2002Forces<double>(p, kFz0, 0.02, 0.03, 0.01, kV, 1.0, TireSide::Left);
  EXPECT_DOUBLE_EQ(d.fy, l.fy);
}

TEST(Pac2002Moments, RollingResistanceAndOverturning) {
  const TireProperties& p = truck();
  const auto f = eval(p, kFz0, 0.0, 0.0);
  // My = -R0 Fz QSY1 when rolling forward (QSY2..4 = 0 in the file)
  EXPECT_NEAR(f.my, -0.548 * kFz0 * 0.008, 1e-9);
  EXPECT_NEAR(eval(p, kFz0, 0.0, 0.0, 0.0, -kV).my, 0.548 * kFz0 * 0.008, 1e-9);
  // QSX* = 0 in the file: no overturning moment
  EXPECT_DOUBLE_EQ(eval(p, kFz0, 0.05, 0.1, 0.05).mx, 0.0);
  // With QSX3 set, Mx = R0 Fz QSX3 Fy / Fz0
  TireProperties q = p;
  q.QSX3 = 0.1;
  const auto g = eval(q, kFz0, 0.0, 0.05);
  EXPECT_NEAR(g.mx, 0.548 * kFz0 * 0.1 * g.fy / kFz0, 1e-9);
}

TEST(Pac2002Moments, NoLoadNoForce) {
  const TireProperties& p = truck();
  for (double fz : {0.0, -100.0}) {
    const auto f = eval(p, fz, 0.1, 0.1, 0.05);
    EXPECT_EQ(f.fx, 0.0);
    EXPECT_EQ(f.fy, 0.0);
    EXPECT_EQ(f.fz, 0.0);
    EXPECT_EQ(f.mx, 0.0);
    EXPECT_EQ(f.my, 0.0);
    EXPECT_EQ(f.mz, 0.0);
  }
  // Forces vanish continuously as Fz -> 0+
  const auto s = eval(p, 1e-6, 0.1, 0.1, 0.05);
  EXPECT_LT(std::fabs(s.fx) + std::fabs(s.fy) + std::fabs(s.mz), 1e-5);
}

// ------------------------------------------------------------------------------------------
// Continuity, low speed, saturation, combined slip, load dependence
// ------------------------------------------------------------------------------------------

void expectContinuous(const std::function<TireForces<double>(double)>& f, double x0,
                      double tol, const char* what) {
  const auto a = f(x0 - 1e-9), b = f(x0 + 1e-9);
  const double va[] = {a.fx, a.fy, a.mx, a.my, a.mz}, vb[] = {b.fx, b.fy, b.mx, b.my, b.mz};
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE(std::isfinite(va[i]) && std::isfinite(vb[i])) << what << " component " << i;
    EXPECT_NEAR(va[i], vb[i], tol) << what << " component " << i;
  }
}

TEST(Pac2002Continuity, AtZeroSlip) {
  const TireProperties& p = truck();
  const auto c = pac2002Coefficients<double>(p, kFz0, 0.0);
  const double sht = p.QHZ1 + p.QHZ2 * c.dfz;  // where sgn(alpha_t) switches in Pacejka's form
  // 2e-9 of slip changes Fx by ~1e-3 N and Mz by ~1e-4 N m: 1e-2 detects any jump
  expectContinuous([&](double k) { return eval(p, kFz0, k, 0.05, 0.02); }, 0.0, 1e-2, "kappa=0");
  expectContinuous([&](double k) { return eval(p, kFz0, k, 0.0); }, -c.shx, 1e-2, "kappa_x=0");
  expectContinuous([&](double a) { return eval(p, kFz0, 0.05, a, 0.02); }, 0.0, 1e-2, "alpha=0");
  expectContinuous([&](double a) { return eval(p, kFz0, 0.0, a); }, -c.shy, 1e-2, "alpha_y=0");
  expectContinuous([&](double a) { return eval(p, kFz0, 0.08, a); }, -sht, 1e-2, "alpha_t=0");
  expectContinuous([&](double g) { return eval(p, kFz0, 0.03, 0.05, g); }, 0.0, 1e-2, "gamma=0");
}

TEST(Pac2002Continuity, AtZeroAndLowSpeed) {
  const TireProperties& p = truck();
  const auto at = [&](double v) { return eval(p, kFz0, 0.1, 0.1, 0.03, v); };
  const auto z = at(0.0);
  // Standstill: forces faded to zero, finite, continuous from both sides
  for (double v : {z.fx, z.fy, z.mx, z.my, z.mz}) EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(z.fx, 0.0);
  EXPECT_EQ(z.fy, 0.0);
  EXPECT_EQ(z.mz, 0.0);
  EXPECT_EQ(z.my, 0.0);
  expectContinuous(at, 0.0, 1e-6, "vx=0");
  expectContinuous(at, p.VXLOW, 1e-2, "vx=VXLOW");
  expectContinuous(at, -p.VXLOW, 1e-2, "vx=-VXLOW");
  // Fade is monotone in |vx| and complete at VXLOW
  EXPECT_LT(std::fabs(at(0.2).fy), std::fabs(at(0.6).fy));
  EXPECT_DOUBLE_EQ(at(p.VXLOW).fy, at(5.0).fy);
}

TEST(Pac2002Saturation, LateralForceSaturates) {
  const TireProperties& p = truck();
  const auto c = pac2002Coefficients<double>(p, kFz0, 0.0);
  const double peak = std::fabs(c.dy) + std::fabs(c.svy);
  for (double a : {0.5, 1.0, 1.5}) {
    const double fy = std::fabs(eval(p, kFz0, 0.0, a).fy);
    EXPECT_LT(fy, 1.01 * peak) << a;
    EXPECT_LT(fy, 0.5 * std::fabs(c.kya) * a) << a;  // far below the linear extrapolation
  }
  // Beyond the peak the force falls off (curvature Ey < 1)
  EXPECT_LT(std::fabs(eval(p, kFz0, 0.0, 1.0).fy), std::fabs(eval(p, kFz0, 0.0, 0.3).fy));
  // Clamped to the file's range: alpha beyond ALPMAX gives the value at ALPMAX
  EXPECT_DOUBLE_EQ(eval(p, kFz0, 0.0, 2.0).fy, eval(p, kFz0, 0.0, p.ALPMAX).fy);
}

TEST(Pac2002Combined, SideForceDropsWithLongitudinalSlip) {
  const TireProperties& p = truck();
  for (double alpha : {0.05, 0.1, 0.2}) {
    double prev = std::fabs(eval(p, kFz0, 0.0, alpha).fy);
    for (double k : {0.02, 0.05, 0.1, 0.2, 0.4, 0.8}) {
      const double fy = std::fabs(eval(p, kFz0, k, alpha).fy);
      EXPECT_LT(fy, prev) << "alpha " << alpha << " kappa " << k;
      prev = fy;
    }
    prev = std::fabs(eval(p, kFz0, -0.05, alpha).fy);
    for (double k : {-0.1, -0.2, -0.4, -0.8}) {
      const double fy = std::fabs(eval(p, kFz0, k, alpha).fy);
      EXPECT_LT(fy, prev) << "alpha " << alpha << " kappa " << k;
      prev = fy;
    }
  }
  // And the longitudinal force drops with slip angle
  for (double k : {0.05, -0.1}) {
    EXPECT_LT(std::fabs(eval(p, kFz0, k, 0.1).fx), std::fabs(eval(p, kFz0, k, 0.0).fx));
    EXPECT_LT(std::fabs(eval(p, kFz0, k, 0.3).fx), std::fabs(eval(p, kFz0, k, 0.1).fx));
  }
  // Resultant stays inside the larger pure-slip peak
  const auto f = eval(p, kFz0, 0.2, 0.2);
  EXPECT_LT(std::hypot(f.fx, f.fy), 27212.9 * 1.01);
}

// Combined Mz without residual moment, s Fx, Gyk and SVyk is -t(alpha_t,eq) Fy0(alpha):
// the pure-slip trail read at the equivalent slip angle of (4.E77).
TEST(Pac2002Combined, AligningMomentUsesEquivalentSlip) {
  TireProperties q = truck();
  q.SSZ1 = q.SSZ2 = q.SSZ3 = q.SSZ4 = 0;                        // s = 0
  q.QDZ6 = q.QDZ7 = q.QDZ8 = q.QDZ9 = 0;                        // Mzr = 0
  q.RBY1 = 0;                                                   // Gyk = 1
  q.RVY1 = q.RVY2 = q.RVY3 = q.RVY4 = q.RVY5 = q.RVY6 = 0;      // SVyk = 0
  q.QEZ4 = q.QEZ5 = 0;                                          // Et independent of alpha_t
  TireProperties pure = q;
  pure.USE_MODE = 3;
  const auto c = pac2002Coefficients<double>(q, kFz0, 0.0);
  const double sht = q.QHZ1 + q.QHZ2 * c.dfz, r = c.kxk / c.kya;
  for (const auto& [kappa, alpha] : {std::pair{0.05, 0.03}, {-0.1, 0.08}, {0.2, -0.05}}) {
    const double at_eq =
        std::atan(std::sqrt(std::pow(std::tan(alpha + sht), 2) + r * r * kappa * kappa));
    const double a_eq = at_eq - sht;  // pure-slip angle with the same alpha_t
    const auto at_eq_pure = eval(pure, kFz0, 0.0, a_eq);
    const double t = -at_eq_pure.mz / at_eq_pure.fy * std::cos(alpha) / std::cos(a_eq);
    const double expected = -t * eval(pure, kFz0, 0.0, alpha).fy;
    const double mz = eval(q, kFz0, kappa, alpha).mz;
    EXPECT_NEAR(mz, expected, 1e-9 * std::fabs(expected)) << kappa << " " << alpha;
    // ... and differs clearly from the pure-slip moment (the test is not vacuous)
    EXPECT_GT(std::fabs(mz - eval(pure, kFz0, 0.0, alpha).mz), 0.05 * std::fabs(mz));
  }
}

TEST(Pac2002Load, PeakSideForceSublinearInLoad) {
  const TireProperties& p = truck();
  double prev_peak = 0, prev_mu = 1e9;
  for (double fz : {8750.0, 17500.0, 35000.0, 52500.0, 70000.0}) {
    const Sweep s = sweep([&](double a) { return eval(p, fz, 0.0, a).fy; }, -1.2, 1.2, 4800);
    const double peak = s.halfRange(), mu = peak / fz;
    EXPECT_GT(peak, prev_peak) << fz;
    EXPECT_LT(mu, prev_mu) << fz;
    prev_peak = peak;
    prev_mu = mu;
  }
  // Above FZMAX the Magic Formula load is held at FZMAX
  EXPECT_DOUBLE_EQ(eval(p, 90000.0, 0.0, 0.1).fy, eval(p, p.FZMAX, 0.0, 0.1).fy);
}

TEST(Pac2002Load, RoadFrictionScalesPeaks) {
  const TireProperties& p = truck();
  const auto c1 = pac2002Coefficients<double>(p, kFz0, 0.0, 1.0);
  const auto c5 = pac2002Coefficients<double>(p, kFz0, 0.0, 0.5);
  EXPECT_NEAR(c5.dx, 0.5 * c1.dx, 1e-9);
  EXPECT_NEAR(c5.dy, 0.5 * c1.dy, 1e-9);
  const double f5 = std::fabs(pac2002Forces<double>(p, kFz0, 0.0, 0.5, 0.0, kV, 0.5).fy);
  EXPECT_LT(f5, 0.51 * (std::fabs(c1.dy) + std::fabs(c1.svy)));
}

// ------------------------------------------------------------------------------------------
// Automatic differentiation
// ------------------------------------------------------------------------------------------

class Pac2002AD : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { adtl::setNumDir(3); }
};

// Traceless forward mode: dFy/dalpha, dFx/dkappa, dFy/dFz, dMz/dalpha vs central differences.
TEST_F(Pac2002AD, TracelessMatchesFiniteDifferences) {
  const TireProperties& p = truck();
  struct Point { double fz, kappa, alpha, gamma, vx; };
  for (const Point& q : {Point{30000, 0.03, 0.05, 0.02, 10.0}, Point{35000, -0.1, -0.2, 0.0, 16.7},
                         Point{50000, 0.2, 0.01, -0.05, 0.6}, Point{12000, 0.0, 0.3, 0.1, 25.0}}) {
    adtl::adouble fz = q.fz, k = q.kappa, a = q.alpha, g = q.gamma, v = q.vx;
    fz.setADValue(0, 1.0);
    k.setADValue(1, 1.0);
    a.setADValue(2, 1.0);
    const auto f = pac2002Forces<adtl::adouble>(p, fz, k, a, g, v);
    const auto at = [&](double dfz, double dk, double da) {
      return eval(p, q.fz + dfz, q.kappa + dk, q.alpha + da, q.gamma, q.vx);
    };
    const double dfy_da = (at(0, 0, 1e-6).fy - at(0, 0, -1e-6).fy) / 2e-6;
    const double dfx_dk = (at(0, 1e-6, 0).fx - at(0, -1e-6, 0).fx) / 2e-6;
    const double dfy_dfz = (at(0.01, 0, 0).fy - at(-0.01, 0, 0).fy) / 0.02;
    const double dmz_da = (at(0, 0, 1e-6).mz - at(0, 0, -1e-6).mz) / 2e-6;
    EXPECT_DOUBLE_EQ(f.fy.getValue(), at(0, 0, 0).fy);
    EXPECT_NEAR(f.fy.getADValue(2), dfy_da, 1e-6 * std::fabs(dfy_da)) << q.fz;
    EXPECT_NEAR(f.fx.getADValue(1), dfx_dk, 1e-6 * std::fabs(dfx_dk)) << q.fz;
    EXPECT_NEAR(f.fy.getADValue(0), dfy_dfz, 1e-6 * std::fabs(dfy_dfz)) << q.fz;
    EXPECT_NEAR(f.mz.getADValue(2), dmz_da, 1e-5 * std::fabs(dmz_da) + 1e-6) << q.fz;
  }
}

// Taped reverse mode gives the same gradient as the traceless forward mode.
TEST_F(Pac2002AD, TapedGradientMatchesTraceless) {
  const TireProperties& p = truck();
  const double x[3] = {30000.0, 0.03, 0.05};
  const short tag = 7;
  trace_on(tag);
  adouble ax[3];
  for (int i = 0; i < 3; ++i) ax[i] <<= x[i];
  const adouble g = 0.02, v = 10.0;
  auto f = pac2002Forces<adouble>(p, ax[0], ax[1], ax[2], g, v);
  double fy = 0;
  f.fy >>= fy;
  trace_off();
  double grad[3];
  gradient(tag, 3, x, grad);

  adtl::adouble fz = x[0], k = x[1], a = x[2];
  fz.setADValue(0, 1.0);
  k.setADValue(1, 1.0);
  a.setADValue(2, 1.0);
  const adtl::adouble g2 = 0.02, v2 = 10.0;
  const auto t = pac2002Forces<adtl::adouble>(p, fz, k, a, g2, v2);
  EXPECT_DOUBLE_EQ(fy, t.fy.getValue());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(grad[i], t.fy.getADValue(i), 1e-9 * std::fabs(grad[i]));
}

// ------------------------------------------------------------------------------------------
// .tir errors
// ------------------------------------------------------------------------------------------

class TirErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("camber_test_tire_pac2002_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::ifstream in(kTirPath);
    std::string line;
    while (std::getline(in, line)) lines_.push_back(line);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // 1-based line number of the line starting with `key`.
  int lineOf(const std::string& key) const {
    for (std::size_t i = 0; i < lines_.size(); ++i)
      if (lines_[i].rfind(key, 0) == 0 && lines_[i].find('=') != std::string::npos &&
          lines_[i].substr(0, lines_[i].find_first_of(" =")) == key)
        return static_cast<int>(i) + 1;
    return -1;
  }

  std::filesystem::path write(const std::string& name, const std::vector<std::string>& lines) {
    const auto path = dir_ / name;
    std::ofstream out(path);
    for (const auto& l : lines) out << l << "\n";
    return path;
  }

  std::vector<std::string> replaced(const std::string& key, const std::string& line) const {
    auto l = lines_;
    l.at(lineOf(key) - 1) = line;
    return l;
  }

  // Load and return the error (fails the test if none is thrown).
  InputError loadError(const std::filesystem::path& path) {
    try {
      camber::loadTirFile(path);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no InputError for " << path;
    return InputError("", "", "");
  }

  std::filesystem::path dir_;
  std::vector<std::string> lines_;
};

TEST_F(TirErrors, MalformedNumberNamesTheLine) {
  const int n = lineOf("PKX1");
  ASSERT_GT(n, 0);
  const auto e = loadError(write("bad_number.tir", replaced("PKX1", "PKX1 = 14.8x48 $ typo")));
  EXPECT_EQ(e.where(), "line " + std::to_string(n));
  EXPECT_NE(std::string(e.what()).find("malformed number '14.8x48'"), std::string::npos)
      << e.what();
  EXPECT_NE(std::string(e.what()).find("PKX1"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("bad_number.tir"), std::string::npos);
}

TEST_F(TirErrors, MissingFnominNamesTheKey) {
  auto l = lines_;
  l.erase(l.begin() + (lineOf("FNOMIN") - 1));
  const auto e = loadError(write("no_fnomin.tir", l));
  EXPECT_EQ(e.where(), "FNOMIN");
  EXPECT_NE(std::string(e.what()).find("required key FNOMIN"), std::string::npos) << e.what();
}

// A file cut anywhere before its last force-making coefficient is refused (never a tire that
// gives no force), and the message names what is missing; the whole file still loads.
TEST_F(TirErrors, TruncatedFilesAreRefused) {
  const int last = std::max({lineOf("PKX1"), lineOf("PDY1"), lineOf("PKY1"), lineOf("QBZ1")});
  ASSERT_GT(last, 0);
  for (double share : {0.1, 0.25, 0.4, 0.6, 0.8}) {
    const size_t keep = static_cast<size_t>(share * static_cast<double>(last - 1));
    const std::vector<std::string> cut(lines_.begin(), lines_.begin() + static_cast<long>(keep));
    const auto e = loadError(write("cut.tir", cut));
    EXPECT_NE(std::string(e.what()).find("cut.tir"), std::string::npos) << e.what();
    EXPECT_TRUE(std::string(e.what()).find("missing") != std::string::npos) << share << ": " << e.what();
  }
  for (const char* key : {"PDY1", "PKY1", "PDX1", "PKX1"}) {
    auto l = lines_;
    l.erase(l.begin() + (lineOf(key) - 1));
    const auto e = loadError(write("no_key.tir", l));
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no force"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(camber::loadTirFile(write("whole.tir", lines_)));
}

TEST_F(TirErrors, NonExistentFile) {
  const auto path = dir_ / "does_not_exist.tir";
  const auto e = loadError(path);
  EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
}

TEST_F(TirErrors, RejectsMf61AndOtherFormats) {
  auto l = lines_;
  l.insert(l.begin() + lineOf("PROPERTY_FILE_FORMAT"), "FITTYP = 61");
  const auto e = loadError(write("mf61.tir", l));
  EXPECT_NE(std::string(e.what()).find("6.1"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("PAC2002"), std::string::npos) << e.what();
  const auto e2 = loadError(
      write("pac89.tir", replaced("PROPERTY_FILE_FORMAT", "PROPERTY_FILE_FORMAT = 'PAC89'")));
  EXPECT_NE(std::string(e2.what()).find("'PAC89' is not supported"), std::string::npos);
  // FITTYP 6 (MF-Tyre 5.2) is accepted
  auto ok = lines_;
  ok.insert(ok.begin() + lineOf("PROPERTY_FILE_FORMAT"), "FITTYP = 6");
  EXPECT_EQ(camber::loadTirFile(write("fittyp6.tir", ok)).FITTYP, 6);
}

TEST_F(TirErrors, RejectsNonSiUnits) {
  const int n = lineOf("LENGTH");
  const auto e = loadError(write("mm.tir", replaced("LENGTH", "LENGTH = 'mm'")));
  EXPECT_EQ(e.where(), "line " + std::to_string(n));
  EXPECT_NE(std::string(e.what()).find("only SI units"), std::string::npos) << e.what();
}

TEST_F(TirErrors, SyntaxProblems) {
  // A line without '=' inside a known section
  auto l = lines_;
  l.insert(l.begin() + lineOf("PCX1"), "PCX2 1.0");
  auto e = loadError(write("no_eq.tir", l));
  EXPECT_EQ(e.where(), "line " + std::to_string(lineOf("PCX1") + 1));
  EXPECT_NE(std::string(e.what()).find("expected 'KEY = value'"), std::string::npos);
  // Duplicate key
  l = lines_;
  l.insert(l.begin() + lineOf("PCX1"), "PDX1 = 0.5");
  e = loadError(write("dup.tir", l));
  EXPECT_NE(std::string(e.what()).find("duplicate key PDX1"), std::string::npos) << e.what();
  // A string where a number is expected, and an invalid value
  e = loadError(write("str.tir", replaced("PCX1", "PCX1 = 'abc'")));
  EXPECT_NE(std::string(e.what()).find("expected a number for key PCX1"), std::string::npos);
  e = loadError(write("neg.tir", replaced("FNOMIN", "FNOMIN = -5")));
  EXPECT_NE(std::string(e.what()).find("FNOMIN must be > 0"), std::string::npos) << e.what();
}

TEST_F(TirErrors, UnknownSectionsAndKeysAreReported) {
  auto l = lines_;
  l.push_back("[SHAPE]");
  l.push_back("{radial width}");
  l.push_back(" 1.0 0.0");
  l.insert(l.begin() + lineOf("PCX1"), "PXX9 = 1.0");
  const TireProperties p = camber::loadTirFile(write("extra.tir", l));
  ASSERT_EQ(p.warnings.size(), 2u);
  EXPECT_NE(p.warnings[0].find("unknown key PXX9"), std::string::npos) << p.warnings[0];
  EXPECT_NE(p.warnings[1].find("[SHAPE]"), std::string::npos) << p.warnings[1];
  EXPECT_DOUBLE_EQ(p.PCX1, 1.7204);
}

}  // namespace
