// Road with speed bumps: profile, smoothness, normal, AD and validation.
#include <adolc/adtl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/core/errors.hpp"
#include "engine/road/road.hpp"

namespace {

using camber::InputError;
using camber::Road;
using camber::SpeedBump;

Road twoBumps() { return Road{0.8, {SpeedBump{10.0, 2.0, 0.08}, SpeedBump{20.0, 0.5, 0.05}}}; }

double slopeFd(const Road& r, double x, double y, double h) {
  return (r.height(x + h, y) - r.height(x - h, y)) / (2.0 * h);
}

TEST(Road, FlatOutsideBumps) {
  const Road r = twoBumps();
  for (double x : {-100.0, 0.0, 9.999, 12.001, 15.0, 19.99, 20.51, 1e4})
    for (double y : {-3.0, 0.0, 7.5}) {
      EXPECT_EQ(r.height(x, y), 0.0) << x;
      const auto n = r.normal(x, y);
      EXPECT_EQ(n(0), 0.0);
      EXPECT_EQ(n(1), 0.0);
      EXPECT_EQ(n(2), 1.0);
    }
}

TEST(Road, RaisedCosineProfile) {
  const Road r = twoBumps();
  // Peak at mid-length, full road width, profile h (1 - cos(2 pi s / L)) / 2
  EXPECT_NEAR(r.height(11.0, 0.0), 0.08, 1e-15);
  EXPECT_NEAR(r.height(11.0, -50.0), 0.08, 1e-15);
  EXPECT_NEAR(r.height(20.25, 3.0), 0.05, 1e-15);
  EXPECT_NEAR(r.height(10.5, 0.0), 0.04, 1e-15);  // quarter length: half height
  for (double s = 0.01; s < 2.0; s += 0.1)
    EXPECT_NEAR(r.height(10.0 + s, 1.0), 0.04 * (1.0 - std::cos(M_PI * s)), 1e-15) << s;
}

TEST(Road, ContinuousAndC1AtBumpEnds) {
  const Road r = twoBumps();
  for (double x_end : {10.0, 12.0, 20.0, 20.5}) {
    // Height continuous: tends to 0 from inside, second order in the distance
    for (double d : {1e-3, 1e-5, 1e-7}) {
      const double h_in = std::max(r.height(x_end - d, 0.0), r.height(x_end + d, 0.0));
      EXPECT_LT(h_in, 2.0 * 0.08 * (M_PI * d / 0.5) * (M_PI * d / 0.5)) << x_end << " " << d;
    }
    // Slope continuous: one-sided slopes near the end both tend to 0
    const double left = slopeFd(r, x_end - 2e-6, 0.0, 1e-6);
    const double right = slopeFd(r, x_end + 2e-6, 0.0, 1e-6);
    EXPECT_NEAR(left, right, 1e-5) << x_end;
    EXPECT_NEAR(left, 0.0, 1e-5) << x_end;
  }
  // Inside, the slope is far from zero (the test above is not vacuous)
  EXPECT_GT(std::fabs(slopeFd(r, 10.5, 0.0, 1e-6)), 0.1);
}

TEST(Road, LocalDerivativesMatchFiniteDifferences) {
  const Road r = twoBumps();
  for (double x : {10.1, 10.7, 11.3, 11.95, 20.1, 20.3}) {
    const auto l = r.local(x, 0.0);
    EXPECT_NEAR(l.hx, slopeFd(r, x, 0.0, 1e-6), 1e-8) << x;
    const double hxx = (r.local(x + 1e-6, 0.0).hx - r.local(x - 1e-6, 0.0).hx) / 2e-6;
    EXPECT_NEAR(l.hxx, hxx, 1e-6 * std::max(1.0, std::fabs(hxx))) << x;
    EXPECT_EQ(l.hy, 0.0);
    EXPECT_EQ(l.hxy, 0.0);
    EXPECT_EQ(l.hyy, 0.0);
  }
}

TEST(Road, NormalIsUnitAndPerpendicularToSurface) {
  const Road r = twoBumps();
  for (double x = 9.5; x < 21.0; x += 0.0731) {
    const double y = 0.3 * x;
    const auto n = r.normal(x, y);
    EXPECT_NEAR(n.norm(), 1.0, 1e-14) << x;
    // Expected normal from finite differences of the height alone
    const double hx = slopeFd(r, x, y, 1e-6);
    const double hy = (r.height(x, y + 1e-6) - r.height(x, y - 1e-6)) / 2e-6;
    const Eigen::Vector3d e = Eigen::Vector3d(-hx, -hy, 1.0).normalized();
    EXPECT_NEAR((n - e).norm(), 0.0, 1e-8) << x;
    EXPECT_GT(n(2), 0.0);
  }
}

TEST(Road, TracelessDerivativeOfHeight) {
  adtl::setNumDir(1);
  const Road r = twoBumps();
  for (double xv : {10.3, 11.6, 20.2, 5.0}) {
    adtl::adouble x = xv, y = 0.0;
    x.setADValue(0, 1.0);
    const adtl::adouble h = r.height(x, y);
    EXPECT_DOUBLE_EQ(h.getValue(), r.height(xv, 0.0));
    EXPECT_NEAR(h.getADValue(0), slopeFd(r, xv, 0.0, 1e-6), 1e-8) << xv;
    const auto n = r.normal(x, y);
    EXPECT_NEAR(n(2).getValue(), r.normal(xv, 0.0)(2), 1e-15);
  }
}

// Validation errors name the file and a JSON-pointer location under the caller's `where`.
InputError validationError(const Road& r) {
  try {
    camber::validateRoad(r, "model.json", "/road");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", "", "");
}

TEST(RoadValidation, AcceptsValidRoads) {
  EXPECT_NO_THROW(camber::validateRoad(twoBumps(), "model.json", "/road"));
  EXPECT_NO_THROW(camber::validateRoad(Road{}, "model.json", "/road"));
  // Touching bumps (end of one = start of next) are allowed: still C1
  EXPECT_NO_THROW(camber::validateRoad(Road{1.0, {{0.0, 1.0, 0.1}, {1.0, 1.0, 0.1}}}, "m", "/r"));
}

TEST(RoadValidation, RejectsBadValues) {
  auto e = validationError(Road{0.0, {}});
  EXPECT_EQ(e.where(), "/road/mu");
  EXPECT_EQ(e.file(), "model.json");
  EXPECT_NE(std::string(e.what()).find("mu must be > 0"), std::string::npos) << e.what();
  e = validationError(Road{-1.0, {}});
  EXPECT_EQ(e.where(), "/road/mu");
  e = validationError(Road{1.0, {{0.0, 1.0, 0.1}, {5.0, -2.0, 0.1}}});
  EXPECT_EQ(e.where(), "/road/bumps/1/length");
  EXPECT_NE(std::string(e.what()).find("length must be"), std::string::npos) << e.what();
  e = validationError(Road{1.0, {{5.0, 0.0, 0.1}}});
  EXPECT_EQ(e.where(), "/road/bumps/0/length");
  e = validationError(Road{1.0, {{5.0, 1.0, -0.1}}});
  EXPECT_EQ(e.where(), "/road/bumps/0/height");
  EXPECT_NE(std::string(e.what()).find("height must be"), std::string::npos) << e.what();
  e = validationError(Road{1.0, {{NAN, 1.0, 0.1}}});
  EXPECT_EQ(e.where(), "/road/bumps/0/x_start");
}

TEST(RoadValidation, RejectsOverlappingBumps) {
  // Listed out of order: bump 0 (x 10..12) starts inside bump 2 (x 9..10.5)
  const auto e = validationError(Road{1.0, {{10.0, 2.0, 0.1}, {30.0, 1.0, 0.1}, {9.0, 1.5, 0.1}}});
  EXPECT_EQ(e.where(), "/road/bumps/0/x_start");
  EXPECT_NE(std::string(e.what()).find("must not overlap"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("inside bump 2"), std::string::npos) << e.what();
}

}  // namespace
