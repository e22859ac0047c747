#pragma once
// Road surface: the flat plane z = 0 (world axes, z up) with speed bumps across its full width.
//
// A bump occupies x in [x_start, x_start + length] for every y and has the profile
//   h(s) = height (1 - cos(2 pi s / length)) / 2,  s = x - x_start,
// which is zero with zero slope at both ends (C1 surface; the curvature jumps there).
// Templated on the scalar type S (double, adouble, adtl::adouble); which bump applies is a
// branch on camber::value(x).
#include <cmath>
#include <string>
#include <vector>

#include "engine/core/adolc_eigen.hpp"
#include "engine/core/scalar.hpp"

namespace camber {

struct SpeedBump {
  double x_start = 0;  // [m]
  double length = 0;   // [m], > 0
  double height = 0;   // [m], >= 0
};

// Height and its first and second partial derivatives at one point of the road.
template <class S>
struct RoadLocal {
  S h, hx, hy, hxx, hxy, hyy;
};

class Road {
 public:
  double mu = 1.0;  // friction relative to the tire's test surface (PAC2002 mu_road_scale)
  std::vector<SpeedBump> bumps;

  // Surface height z = h(x, y) [m].
  template <class S>
  S height(const S& x, const S& y) const {
    return local(x, y).h;
  }

  // Upward unit normal (-h_x, -h_y, 1) / |(-h_x, -h_y, 1)|.
  template <class S>
  Eigen::Matrix<S, 3, 1> normal(const S& x, const S& y) const {
    using std::sqrt;
    const RoadLocal<S> r = local(x, y);
    const S inv = S(1.0 / sqrt(1.0 + r.hx * r.hx + r.hy * r.hy));
    Eigen::Matrix<S, 3, 1> n;
    n << S(-r.hx * inv), S(-r.hy * inv), inv;
    return n;
  }

  // True when no bump reaches into [x0, x1]: the road is the plane z = 0 there.
  bool flatBetween(double x0, double x1) const {
    for (const SpeedBump& b : bumps)
      if (b.x_start < x1 && b.x_start + b.length > x0) return false;
    return true;
  }

  // h and its derivatives (the bump containing x, if any; bumps do not overlap).
  template <class S>
  RoadLocal<S> local(const S& x, const S& /*y*/) const {
    using std::cos;
    using std::sin;
    RoadLocal<S> r{S(0.0), S(0.0), S(0.0), S(0.0), S(0.0), S(0.0)};
    const double xv = value(x);
    for (const SpeedBump& b : bumps) {
      // Outside this bump: flat
      if (!(xv > b.x_start && xv < b.x_start + b.length)) continue;
      // Raised-cosine profile and its x-derivatives
      const double k = 2.0 * kPi / b.length;
      const S phase = S(k * (x - b.x_start));
      r.h = S(0.5 * b.height * (1.0 - cos(phase)));
      r.hx = S(0.5 * b.height * k * sin(phase));
      r.hxx = S(0.5 * b.height * k * k * cos(phase));
      break;
    }
    return r;
  }

 private:
  static constexpr double kPi = 3.14159265358979323846;
};

// Checks mu > 0, bump length > 0, height >= 0, finite values and no overlapping bumps.
// Throws camber::InputError(file, where + "/mu" or where + "/bumps/<i>/<field>", what).
void validateRoad(const Road& road, const std::string& file, const std::string& where);

}  // namespace camber
