// Rigid-disk tire contact: geometry on flat road and bumps, slip, vertical force, AD.
#include <adolc/adolc.h>
#include <adolc/adtl.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>

#include "engine/road/road.hpp"
#include "engine/tires/contact.hpp"
#include "engine/tires/pac2002.hpp"
#include "engine/tires/tir_file.hpp"

namespace {

using camber::ContactGeometry;
using camber::diskContact;
using camber::Road;
using camber::SpeedBump;
using camber::TireProperties;
using V3 = Eigen::Vector3d;

const TireProperties& truck() {
  static const TireProperties p = camber::loadTirFile(
      std::string(CAMBER_SOURCE_DIR) + "/assets/tires/truck_315-80R22.5_pac2002.tir");
  return p;
}

constexpr double kR = 0.548;

// Spin axis of a wheel heading psi (about z) with inclination gamma (about its heading).
V3 spinAxis(double psi, double gamma) {
  const V3 left(-std::sin(psi), std::cos(psi), 0.0);
  return std::cos(gamma) * left + std::sin(gamma) * V3::UnitZ();
}

TEST(DiskContact, UprightWheelOnFlatRoad) {
  const Road road;
  for (double d : {0.001, 0.035, 0.1}) {
    const V3 c(3.0, -1.5, kR - d);
    const auto g = diskContact<double>(c, spinAxis(0.0, 0.0), kR, road);
    EXPECT_TRUE(g.in_contact);
    EXPECT_NEAR(g.depth, d, 1e-12);
    EXPECT_NEAR((g.point - V3(3.0, -1.5, 0.0)).norm(), 0.0, 1e-12);  // directly below
    EXPECT_NEAR((g.normal - V3::UnitZ()).norm(), 0.0, 1e-15);
    EXPECT_NEAR((g.ex - V3::UnitX()).norm(), 0.0, 1e-12);
    EXPECT_NEAR((g.ey - V3::UnitY()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(g.gamma, 0.0, 1e-15);
  }
  // Lifted wheel: no contact, negative depth = clearance
  const auto g = diskContact<double>(V3(0, 0, kR + 0.02), spinAxis(0.0, 0.0), kR, road);
  EXPECT_FALSE(g.in_contact);
  EXPECT_NEAR(g.depth, -0.02, 1e-12);
  // Wheel lying flat: no contact, finite output
  const auto flat = diskContact<double>(V3(0, 0, 0.1), V3::UnitZ(), kR, road);
  EXPECT_FALSE(flat.in_contact);
  EXPECT_TRUE(std::isfinite(flat.depth) && std::isfinite(flat.ex.norm()));
}

TEST(DiskContact, TiltedAndSteeredWheel) {
  const Road road;
  for (double psi : {0.0, 0.4, -2.0})
    for (double gam : {-0.2, -0.05, 0.05, 0.2}) {
      const V3 c(1.0, 2.0, 0.52);
      const V3 a = spinAxis(psi, gam);
      const auto g = diskContact<double>(c, a, kR, road);
      // Inclination equals the tilt; ISO sign: positive gamma leans the top to -y
      EXPECT_NEAR(g.gamma, gam, 1e-12) << psi << " " << gam;
      // Lowest rim point of the tilted disk: depth R cos(gamma) - c_z
      EXPECT_NEAR(g.depth, kR * std::cos(gam) - c(2), 1e-12);
      // Contact point shifted sideways by R sin(gamma) (bottom moves to +y when top leans -y)
      const V3 left(-std::sin(psi), std::cos(psi), 0.0);
      const V3 expected = V3(c(0), c(1), 0.0) + kR * std::sin(gam) * left;
      EXPECT_NEAR((g.point - expected).norm(), 0.0, 1e-9);
      EXPECT_NEAR((g.ex - V3(std::cos(psi), std::sin(psi), 0.0)).norm(), 0.0, 1e-12);
      EXPECT_NEAR((g.ey - left).norm(), 0.0, 1e-12);
    }
}

// Deepest vertical penetration of the rim by brute force (fine grid over the lower rim).
double bruteForceDepth(const V3& c, const V3& a, const Road& road) {
  const V3 f = a.cross(V3::UnitZ()).normalized(), d = a.cross(f);
  double best = -1e9;
  for (int i = -150000; i <= 150000; ++i) {
    const double th = 1.5 * i / 150000.0;
    const V3 r = c + kR * (std::sin(th) * f + std::cos(th) * d);
    best = std::max(best, road.height(r(0), r(1)) - r(2));
  }
  return best;
}

TEST(DiskContact, OnSpeedBumps) {
  // A long hump, a short bump (crest radius below the wheel radius) and a 10 cm cleat whose
  // crest can be touched by the rear of the rim while the bottom still touches the road
  const Road road{1.0, {SpeedBump{10.0, 3.0, 0.1}, SpeedBump{20.0, 0.6, 0.08},
                        SpeedBump{25.0, 0.1, 0.05}}};
  int checked = 0;
  for (double x = 8.8; x < 26.0; x += 0.0737) {
    for (double gam : {0.0, 0.08}) {
      const V3 c(x, 0.4, kR - 0.02 + road.height(x, 0.4));
      const V3 a = spinAxis(0.1, gam);
      const auto g = diskContact<double>(c, a, kR, road);
      // The contact point lies on the surface
      EXPECT_LT(std::fabs(g.point(2) - road.height(g.point(0), g.point(1))), 1e-9) << x;
      // Reported rim point is on the rim, in the wheel plane
      EXPECT_NEAR((g.rim - c).norm(), kR, 1e-12);
      EXPECT_NEAR((g.rim - c).dot(a), 0.0, 1e-12);
      // It is the deepest point: matches the brute-force maximum
      const double brute = bruteForceDepth(c, a, road);
      EXPECT_NEAR(g.depth / g.normal(2), brute, 1e-9) << "x = " << x << " gamma " << gam;
      // Stationary: the rim tangent there lies in the road tangent plane
      const V3 radial = (g.rim - c) / kR;
      EXPECT_NEAR(a.cross(radial).dot(g.normal), 0.0, 1e-7) << x;
      EXPECT_NEAR(g.normal.norm(), 1.0, 1e-14);
      ++checked;
    }
  }
  EXPECT_GT(checked, 400);
}

// The sampling grids' sines and cosines are computed once per thread and kept
// (contact_detail::gridTrig). The search must give exactly what sampling with std::sin and
// std::cos at every call gives: the angles, the sines and cosines, and so the deepest grid
// point, bit for bit; also after more distinct grids than the cache keeps (it starts afresh).
TEST(DiskContact, KeptGridsGiveTheDirectSearchBitForBit) {
  namespace cd = camber::contact_detail;
  const Road road{1.0, {SpeedBump{10.0, 3.0, 0.1}, SpeedBump{20.0, 0.6, 0.08}, SpeedBump{25.0, 0.1, 0.05}}};
  // The search as it sampled before the grids were kept.
  auto direct = [&](const V3& c, const cd::RimBasis<double>& b, double centre, double half, int samples) {
    auto depth = [&](double th) {
      const V3 r = cd::rimPoint(c, b, kR, th);
      return road.height(r(0), r(1)) - r(2);
    };
    double best_theta = centre, best = depth(centre);
    for (int i = 0; i < samples; ++i) {
      const double th = centre - half + 2.0 * half * i / (samples - 1);
      const double g = depth(th);
      if (g > best) {
        best = g;
        best_theta = th;
      }
    }
    return best_theta;
  };
  auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  for (double centre : {0.0, -0.35, 0.0125, 1.1}) {
    for (int samples : {2, 7, 49, 65}) {
      const cd::GridTrig& g = cd::gridTrig(centre, 0.7, samples);
      ASSERT_EQ(g.theta.size(), static_cast<size_t>(samples));
      EXPECT_EQ(bits(g.sin_c), bits(std::sin(centre)));
      EXPECT_EQ(bits(g.cos_c), bits(std::cos(centre)));
      for (int i = 0; i < samples; ++i) {
        const double th = centre - 0.7 + 2.0 * 0.7 * i / (samples - 1);
        const size_t k = static_cast<size_t>(i);
        EXPECT_EQ(bits(g.theta[k]), bits(th));
        EXPECT_EQ(bits(g.sin[k]), bits(std::sin(th)));
        EXPECT_EQ(bits(g.cos[k]), bits(std::cos(th)));
      }
    }
  }
  int checked = 0;
  for (int pass = 0; pass < 2; ++pass) {  // the second pass finds every grid kept
    for (double x = 8.8; x < 26.0; x += 0.0737) {
      const V3 c(x, 0.4, kR - 0.02 + road.height(x, 0.4));
      const cd::RimBasis<double> b = cd::rimBasis<double>(spinAxis(0.1, 0.05 * pass));
      const int n = cd::coarseSamples(road, kR, 1.2, 49);
      const double coarse = 2.4 / (n - 1);
      const double start = cd::sampleDeepest(c, b, kR, road, 0.0, 1.2, n);
      ASSERT_EQ(bits(start), bits(direct(c, b, 0.0, 1.2, n))) << x;
      const double fine = cd::sampleDeepest(c, b, kR, road, start, coarse, 49);
      ASSERT_EQ(bits(fine), bits(direct(c, b, start, coarse, 49))) << x;
      ++checked;
    }
  }
  EXPECT_GT(checked, 400);
  // More distinct grids than are kept: the cache starts afresh and stays exact.
  const V3 c(20.0, 0.4, kR - 0.02 + road.height(20.0, 0.4));
  const cd::RimBasis<double> b = cd::rimBasis<double>(spinAxis(0.1, 0.0));
  for (int i = 0; i < 5000; ++i) {
    const double centre = -0.5 + 1e-4 * i;
    const double got = cd::sampleDeepest(c, b, kR, road, centre, 0.05, 9);
    if (i % 97 == 0) {
      ASSERT_EQ(bits(got), bits(direct(c, b, centre, 0.05, 9))) << i;
    }
  }
  EXPECT_EQ(bits(cd::sampleDeepest(c, b, kR, road, 0.0, 1.2, 49)), bits(direct(c, b, 0.0, 1.2, 49)));
}

TEST(DiskContact, DepthIsDifferentiable) {
  adtl::setNumDir(3);
  const Road road{1.0, {SpeedBump{10.0, 3.0, 0.1}}};
  for (double x : {9.8, 10.4, 11.5, 12.6}) {
    const V3 cd(x, 0.0, kR - 0.03 + road.height(x, 0.0));
    Eigen::Matrix<adtl::adouble, 3, 1> c, a;
    for (int i = 0; i < 3; ++i) {
      c(i) = cd(i);
      c(i).setADValue(i, 1.0);
    }
    const V3 ad = spinAxis(0.0, 0.03);
    for (int i = 0; i < 3; ++i) a(i) = ad(i);
    const auto g = diskContact<adtl::adouble>(c, a, kR, road);
    for (int i = 0; i < 3; ++i) {
      V3 cp = cd, cm = cd;
      cp(i) += 1e-6;
      cm(i) -= 1e-6;
      const double fd = (diskContact<double>(cp, ad, kR, road).depth -
                         diskContact<double>(cm, ad, kR, road).depth) / 2e-6;
      EXPECT_NEAR(g.depth.getADValue(i), fd, 1e-6) << "x " << x << " dir " << i;
    }
    // Envelope property: d(depth)/dc_z = -n_z (to first order in the depth)
    EXPECT_NEAR(g.depth.getADValue(2), -g.normal(2).getValue(), 1e-3);
  }
}

// The taping type runs the same contact + force pipeline; reverse gradient = forward FD.
TEST(DiskContact, TapedPipelineGradient) {
  const TireProperties& p = truck();
  const Road road{1.0, {SpeedBump{10.0, 3.0, 0.1}}};
  const V3 ad = spinAxis(0.05, 0.02);
  const double x[4] = {10.7, 0.2, kR - 0.03 + road.height(10.7, 0.2), 1.0};  // c, vy
  const auto pipeline = [&](const auto& in) {
    using S = std::decay_t<decltype(in[0])>;
    Eigen::Matrix<S, 3, 1> c, a, v;
    for (int i = 0; i < 3; ++i) {
      c(i) = in[i];
      a(i) = ad(i);
    }
    const auto g = diskContact<S>(c, a, kR, road);
    v << S(12.0), in[3], S(-0.1);
    const S fz = camber::verticalForce<S>(p, g.depth, camber::penetrationRate<S>(g, v));
    const S re = camber::effectiveRollingRadius<S>(p, g.depth);
    const auto s = camber::slipState<S>(g, v, S(12.5 / 0.52), re);
    return S(camber::pac2002Forces<S>(p, fz, s.kappa, s.alpha, g.gamma, s.vx).fy);
  };
  trace_on(3);
  adouble ax[4];
  for (int i = 0; i < 4; ++i) ax[i] <<= x[i];
  adouble fy = pipeline(ax);
  double fy_value = 0;
  fy >>= fy_value;
  trace_off();
  double grad[4];
  gradient(3, 4, x, grad);
  EXPECT_DOUBLE_EQ(fy_value, pipeline(x));
  for (int i = 0; i < 4; ++i) {
    double xp[4], xm[4];
    std::copy(x, x + 4, xp);
    std::copy(x, x + 4, xm);
    xp[i] += 1e-7;
    xm[i] -= 1e-7;
    const double fd = (pipeline(xp) - pipeline(xm)) / 2e-7;
    EXPECT_NEAR(grad[i], fd, 1e-5 * std::fabs(fd) + 1e-3) << "input " << i;
  }
  EXPECT_GT(std::fabs(grad[2]), 1e3);  // the side force depends on the load through the depth
}

TEST(Slip, KinematicsAndSafeguard) {
  const Road road;
  const auto g = diskContact<double>(V3(0, 0, kR - 0.03), spinAxis(0.3, 0.0), kR, road);
  const V3 heading(std::cos(0.3), std::sin(0.3), 0.0), left(-std::sin(0.3), std::cos(0.3), 0.0);
  const double re = 0.52;
  // Free rolling: no slip
  auto s = camber::slipState<double>(g, 10.0 * heading, 10.0 / re, re, 0.1);
  EXPECT_NEAR(s.vx, 10.0, 1e-12);
  EXPECT_NEAR(s.kappa, 0.0, 1e-12);
  EXPECT_NEAR(s.alpha, 0.0, 1e-12);
  // Braking 10 %: kappa = -(vx - omega Re)/|vx|_eps
  s = camber::slipState<double>(g, 10.0 * heading, 9.0 / re, re, 0.1);
  EXPECT_NEAR(s.kappa, -1.0 / std::sqrt(100.0 + 0.01), 1e-12);
  // Sliding to the left: positive slip angle (TYDEX)
  s = camber::slipState<double>(g, 10.0 * heading + 1.0 * left, 10.0 / re, re, 0.1);
  EXPECT_NEAR(s.vy, 1.0, 1e-12);
  EXPECT_NEAR(s.alpha, std::atan(1.0 / std::sqrt(100.01)), 1e-12);
  // Standstill with spin and side velocity: finite, smooth in vx
  s = camber::slipState<double>(g, 0.2 * left, 2.0, re, 0.1);
  EXPECT_NEAR(s.kappa, 2.0 * re / 0.1, 1e-12);
  EXPECT_NEAR(s.alpha, std::atan(2.0), 1e-12);
  const auto sp = camber::slipState<double>(g, 1e-9 * heading + 0.2 * left, 2.0, re, 0.1);
  EXPECT_NEAR(sp.kappa, s.kappa, 1e-6);
}

TEST(VerticalForce, SpringDamperWithoutPull) {
  const TireProperties& p = truck();
  EXPECT_NEAR(camber::verticalForce<double>(p, 0.035, 0.0), 35000.0, 1e-9);
  EXPECT_NEAR(camber::verticalForce<double>(p, 0.035, 0.2), 35000.0 + 5000.0 * 0.2, 1e-9);
  EXPECT_EQ(camber::verticalForce<double>(p, 0.01, -3.0), 0.0);  // rebound faster than spring
  EXPECT_EQ(camber::verticalForce<double>(p, -0.01, 1.0), 0.0);  // no contact
  // Penetration rate of a translating wheel on flat road: -n . v
  const auto g = diskContact<double>(V3(0, 0, kR - 0.03), spinAxis(0, 0), kR, Road{});
  EXPECT_NEAR(camber::penetrationRate<double>(g, V3(5.0, 0.0, -0.3)), 0.3, 1e-12);
}

TEST(VerticalForce, EffectiveRollingRadius) {
  const TireProperties& p = truck();
  const double rho = p.FNOMIN / p.VERTICAL_STIFFNESS;
  const double re = camber::effectiveRollingRadius<double>(p, rho);
  // MF-Tyre 5.2: Re = R0 - rho_Fz0 (DREFF atan(BREFF) + FREFF) at nominal deflection
  EXPECT_NEAR(re, 0.548 - rho * (0.5 * std::atan(3.5) - 0.005), 1e-12);
  EXPECT_GT(re, 0.548 - rho);  // between the loaded and the free radius
  EXPECT_LT(re, 0.548);
  EXPECT_DOUBLE_EQ(camber::effectiveRollingRadius<double>(p, -0.01), 0.548);
  TireProperties q = p;
  q.DREFF = q.BREFF = q.FREFF = 0;
  EXPECT_NEAR(camber::effectiveRollingRadius<double>(q, 0.03), 0.548 - 0.01, 1e-15);
}

TEST(TirePipeline, LoadedCorneringWheel) {
  const TireProperties& p = truck();
  const Road road;
  const double d = p.FNOMIN / p.VERTICAL_STIFFNESS;
  const auto g = diskContact<double>(V3(0, 0, kR - d), spinAxis(0.0, 0.0), kR, road);
  const double fz = camber::verticalForce<double>(p, g.depth, 0.0);
  const double re = camber::effectiveRollingRadius<double>(p, g.depth);
  const V3 v(15.0, 0.5, 0.0);  // sliding left
  const auto s = camber::slipState<double>(g, v, 15.0 / re, re);
  const auto f = camber::pac2002Forces<double>(p, fz, s.kappa, s.alpha, g.gamma, s.vx, road.mu);
  EXPECT_NEAR(fz, 35000.0, 1e-6);
  EXPECT_LT(f.fy, -5000.0);  // restoring side force to the right
  const auto w = camber::tireWrenchWorld(g, f);
  EXPECT_NEAR(w.force(2), fz, 1e-9);
  EXPECT_NEAR(w.force(1), f.fy, 1e-9);
  EXPECT_NEAR(w.moment(2), f.mz, 1e-9);
}

}  // namespace
