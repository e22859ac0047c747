// Force elements: the paper's knee damper, sharp and with the C2 blend at its breakpoints.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/adolc_eigen.hpp"
#include "engine/forces/force_elements.hpp"

namespace camber {
namespace {

Real constant(double v) {
  Real r;
  r.value = v;
  return r;
}

// The coach's front damper (Table 1) with a given band.
ForceElement damper(double band) {
  ForceElement e;
  e.knee_damper = true;
  e.c1 = constant(19830);
  e.c2 = constant(9915);
  e.c3 = constant(9915);
  e.c4 = constant(4957);
  e.v11 = constant(0.01);
  e.v22 = constant(-0.01);
  e.knee_smoothing = constant(band);
  return e;
}

// Sharp curve of Fig. 2b, written out independently of the engine.
double sharp(double v) {
  if (v >= 0) return v <= 0.01 ? 19830 * v : 19830 * 0.01 + 9915 * (v - 0.01);
  return v >= -0.01 ? 9915 * v : 9915 * -0.01 + 4957 * (v + 0.01);
}

struct Eval {
  double f, df;  // force [N] and its slope dF/dv [N s/m] from ADOL-C (one direction)
};

Eval evalAD(const Data<adtl::adouble>& d, const ForceElement& e, double v) {
  adtl::adouble x(v);
  x.setADValue(0, 1.0);
  const adtl::adouble f = kneeDamper(d, e, x);
  return {f.getValue(), f.getADValue(0)};
}

class KneeDamper : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { adtl::setNumDir(1); }
  Model model;
};

TEST_F(KneeDamper, SharpKneesMatchTheFigureAndGiveOneSidedSlopes) {
  const Data<double> d(model);
  const ForceElement e = damper(0.0);
  for (double v : {-0.5, -0.02, -0.01, -0.004, 0.0, 0.003, 0.01, 0.02, 0.7})
    EXPECT_NEAR(kneeDamper(d, e, v), sharp(v), 1e-9) << "v = " << v;
  const Data<adtl::adouble> a(model);
  EXPECT_DOUBLE_EQ(evalAD(a, e, 0.005).df, 19830);
  EXPECT_DOUBLE_EQ(evalAD(a, e, 0.02).df, 9915);
  EXPECT_DOUBLE_EQ(evalAD(a, e, -0.005).df, 9915);
  EXPECT_DOUBLE_EQ(evalAD(a, e, -0.02).df, 4957);
}

TEST_F(KneeDamper, BlendIsExactOutsideTheBandsAndPassesThroughTheBreakpoints) {
  const Data<double> d(model);
  const double band = 0.004;
  const ForceElement e = damper(band);
  // Outside |v - v_k| < band the curve is the sharp one.
  for (double v : {-0.3, -0.0141, -0.006, 0.0041, 0.0059, 0.0141, 0.4})
    EXPECT_NEAR(kneeDamper(d, e, v), sharp(v), 1e-9) << "v = " << v;
  EXPECT_EQ(kneeDamper(d, e, 0.0), 0.0);  // no force offset at rest
  EXPECT_NEAR(kneeDamper(d, e, 0.01), sharp(0.01), 1e-9);
  EXPECT_NEAR(kneeDamper(d, e, -0.01), sharp(-0.01), 1e-9);
  // Inside the bands: the deviation bound 0.0706 band |Δc| of the quintic blend.
  double worst = 0;
  for (int i = -3000; i <= 3000; ++i) {
    const double v = 1e-5 * i;
    worst = std::max(worst, std::abs(kneeDamper(d, e, v) - sharp(v)));
  }
  EXPECT_LE(worst, 0.0706 * band * 9915 * (1 + 1e-6));
  EXPECT_GT(worst, 0.06 * band * 9915);  // the blend does act
  // Slope inside a band: c_l + Δc d(xσ)/dx with d(xσ)/dx in [-0.1736, 1.1736], so it overshoots
  // the adjacent slopes by at most 17.4 % of their difference and the force stays increasing.
  const Data<adtl::adouble> a(model);
  for (int i = -3000; i <= 3000; ++i) {
    const double v = 1e-5 * i + 1e-7;
    const Eval ev = evalAD(a, e, v);
    // Adjacent slopes: c4, c3 around v22; c3, c1 around 0; c1, c2 around v11.
    const double lo = v < -0.005 ? 4957 : 9915, hi = v < -0.005 ? 9915 : 19830;
    EXPECT_GE(ev.df, lo - 0.1736 * (hi - lo)) << "v = " << v;
    EXPECT_LE(ev.df, hi + 0.1736 * (hi - lo)) << "v = " << v;
    EXPECT_GT(ev.df, 0) << "v = " << v;
  }
}

TEST_F(KneeDamper, BlendIsTwiceContinuouslyDifferentiable) {
  const Data<adtl::adouble> a(model);
  const double band = 0.004;
  const ForceElement e = damper(band);
  // At every band edge the AD slope on both sides agrees, and so does its change rate (second
  // derivative by a difference of AD slopes): no jump in F, F' or F''.
  for (double vk : {-0.01, 0.0, 0.01}) {
    for (double edge : {vk - band, vk + band}) {
      const double h = 1e-9, g = 1e-6;
      const Eval lo = evalAD(a, e, edge - h), hi = evalAD(a, e, edge + h);
      EXPECT_NEAR(lo.f, hi.f, 1e-4) << "edge " << edge;
      EXPECT_NEAR(lo.df, hi.df, 1e-2) << "edge " << edge;
      const double d2_lo = (evalAD(a, e, edge - h).df - evalAD(a, e, edge - h - g).df) / g;
      const double d2_hi = (evalAD(a, e, edge + h + g).df - evalAD(a, e, edge + h).df) / g;
      EXPECT_NEAR(d2_lo, d2_hi, 2e-3 * 9915 / band) << "edge " << edge;
    }
  }
  // Inside a band the AD slope is the derivative of the blended curve: central differences.
  const Data<double> d(model);
  for (double v : {-0.012, -0.0095, -0.002, 0.0007, 0.0031, 0.0088, 0.0129}) {
    const double h = 1e-8;
    const double fd = (kneeDamper(d, e, v + h) - kneeDamper(d, e, v - h)) / (2 * h);
    EXPECT_NEAR(evalAD(a, e, v).df, fd, 1e-5 * 19830) << "v = " << v;
  }
}

// The band is a parameter like the others: ADOL-C's derivative of the force with respect to it
// (and to a knee) against central differences, inside the bands.
TEST_F(KneeDamper, DerivativesWithRespectToBandAndKnee) {
  Model m;
  for (const char* n : {"band", "v11"}) {
    Parameter p;
    p.name = n;
    m.parameters.push_back(p);
  }
  m.parameters[0].value = 0.004;
  m.parameters[1].value = 0.01;
  ForceElement e = damper(0.0);
  e.knee_smoothing.param = 0;
  e.v11.param = 1;
  auto force = [&](double band, double v11, double v) {
    Model mm = m;
    mm.parameters[0].value = band;
    mm.parameters[1].value = v11;
    const Data<double> d(mm);
    return kneeDamper(d, e, v);
  };
  adtl::setNumDir(2);  // no traceless adouble is alive here; they all die before it is set back
  {
    Data<adtl::adouble> a(m);
    a.params[0].setADValue(0, 1.0);
    a.params[1].setADValue(1, 1.0);
    for (double v : {-0.0113, -0.002, 0.0017, 0.0093, 0.0121}) {
      const adtl::adouble f = kneeDamper(a, e, adtl::adouble(v));
      const double h = 1e-7;
      const double d_band = (force(0.004 + h, 0.01, v) - force(0.004 - h, 0.01, v)) / (2 * h);
      const double d_v11 = (force(0.004, 0.01 + h, v) - force(0.004, 0.01 - h, v)) / (2 * h);
      EXPECT_NEAR(f.getADValue(0), d_band, 1e-5 * std::abs(d_band) + 1e-3) << "v = " << v;
      EXPECT_NEAR(f.getADValue(1), d_v11, 1e-5 * std::abs(d_v11) + 1e-3) << "v = " << v;
    }
    EXPECT_GT(std::abs(kneeDamper(a, e, adtl::adouble(0.0093)).getADValue(0)), 1.0);  // the band acts there
  }
  adtl::setNumDir(1);
}

TEST_F(KneeDamper, BandIsNarrowedToHalfTheSmallerKnee) {
  const Data<double> d(model);
  // A band wider than the knees allow is cut to 0.005 m/s: the curve is sharp at 0.0051.
  const ForceElement wide = damper(0.02), half = damper(0.005);
  for (double v : {-0.013, -0.004, 0.0, 0.002, 0.0051, 0.009, 0.0149, 0.016})
    EXPECT_DOUBLE_EQ(kneeDamper(d, wide, v), kneeDamper(d, half, v)) << "v = " << v;
}

}  // namespace
}  // namespace camber
