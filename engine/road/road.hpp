#pragma once
// Road surface: the flat plane z = 0 (world axes, z up) with speed bumps across its full width,
// and optionally a random profile after ISO 8608 on a stretch of it (RoadProfile below).
//
// A bump occupies x in [x_start, x_start + length] for every y and has the profile
//   h(s) = height (1 - cos(2 pi s / length)) / 2,  s = x - x_start,
// which is zero with zero slope at both ends (C1 surface; the curvature jumps there).
// Templated on the scalar type S (double, adouble, adtl::adouble); which bump applies is a
// branch on camber::value(x).
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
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

// A random road profile after ISO 8608: the displacement PSD G_d(n) = G_d(n0) (n / n0)^-w
// (n0 = 0.1 cycles/m) between n_min and n_max, as a sum of `components` cosines at log-spaced
// wavenumbers with amplitudes sqrt(2 G_d(n_i) Δn_i) and random phases (std::mt19937_64 from
// `seed`, one phase set per track: reproducible on every platform). Two independent tracks, left
// at y = +half_track and right at y = -half_track, the height linear in y between and beyond
// them; the stretch [x_start, x_start + length] is faded in and out over `ramp` metres by a
// quintic smoothstep (C2), flat outside it. For speed the heights and their first two
// x-derivatives are tabulated at a spacing of 1 / (20 n_max) and interpolated by quintic Hermite
// polynomials (C2; relative error below 1e-7 of the profile's r.m.s., a test).
struct RoadProfileSpec {
  std::string road_class;        // "A" ... "H" when given by class (G_d(n0) its geometric mean)
  double gd0 = 64e-6;            // G_d(n0) [m³]
  double waviness = 2.0;         // w
  double n_min = 0.011, n_max = 2.83;  // [cycles/m] (ISO 8608's classification range)
  int components = 200;
  unsigned long long seed = 1;
  double x_start = 5.0, length = 250.0, ramp = 5.0;  // [m]
  double half_track = 1.0;       // [m]
};

class RoadProfile {
 public:
  explicit RoadProfile(const RoadProfileSpec& spec);
  const RoadProfileSpec& spec() const { return spec_; }
  double x0() const { return spec_.x_start; }
  double x1() const { return spec_.x_start + spec_.length; }
  // The r.m.s. height of one track where the fade is complete, sqrt(Σ A_i² / 2) [m].
  double rms() const { return rms_; }
  // The sum of cosines of track 0 (left) or 1 (right), faded, and its x-derivatives, summed
  // directly (the reference of the table; for tests and the scene).
  void exact(int track, double x, double& h, double& hx, double& hxx) const;

  // Height and derivatives at (x, y) from the table.
  template <class S>
  void local(const S& x, const S& y, RoadLocal<S>& r) const {
    const double xv = value(x);
    if (!(xv > x0() && xv < x1())) return;
    const double u = (xv - x0()) / dx_;
    size_t i = static_cast<size_t>(u);
    if (i + 1 >= hm_.size()) i = hm_.size() - 2;
    const S t = S((x - (x0() + static_cast<double>(i) * dx_)) / dx_);
    S m, m1, m2, d, d1, d2;
    hermite(hm_, i, t, m, m1, m2);
    hermite(hd_, i, t, d, d1, d2);
    const double w = spec_.half_track;
    r.h = S(m + y / w * d);
    r.hx = S(m1 + y / w * d1);
    r.hy = S(d / w);
    r.hxx = S(m2 + y / w * d2);
    r.hxy = S(d1 / w);
    r.hyy = S(0.0);
  }

 private:
  // Node k holds value, first and second derivative: v[3k], v[3k+1], v[3k+2].
  template <class S>
  void hermite(const std::vector<double>& v, size_t i, const S& t, S& p, S& p1, S& p2) const {
    const double h = dx_;
    const double a0 = v[3 * i], a1 = h * v[3 * i + 1], a2 = h * h * v[3 * i + 2];
    const double b0 = v[3 * i + 3], b1 = h * v[3 * i + 4], b2 = h * h * v[3 * i + 5];
    const double c[6] = {a0, a1, 0.5 * a2, -10 * a0 - 6 * a1 - 1.5 * a2 + 10 * b0 - 4 * b1 + 0.5 * b2,
                         15 * a0 + 8 * a1 + 1.5 * a2 - 15 * b0 + 7 * b1 - b2,
                         -6 * a0 - 3 * a1 - 0.5 * a2 + 6 * b0 - 3 * b1 + 0.5 * b2};
    p = S(c[5]);
    p1 = S(5 * c[5]);
    p2 = S(20 * c[5]);
    for (int k = 4; k >= 0; --k) p = S(p * t + c[k]);
    for (int k = 4; k >= 1; --k) p1 = S(p1 * t + k * c[k]);
    for (int k = 4; k >= 2; --k) p2 = S(p2 * t + k * (k - 1) * c[k]);
    p1 = S(p1 / h);
    p2 = S(p2 / (h * h));
  }

  RoadProfileSpec spec_;
  double dx_ = 0.0, rms_ = 0.0;
  std::vector<double> n_, amp_, phase_[2];
  std::vector<double> hm_, hd_;  // (left + right) / 2 and (left - right) / 2 at the nodes
};

class Road {
 public:
  Road() = default;
  Road(double mu_, std::vector<SpeedBump> bumps_) : mu(mu_), bumps(std::move(bumps_)) {}
  double mu = 1.0;  // friction relative to the tire's test surface (PAC2002 mu_road_scale)
  std::vector<SpeedBump> bumps;
  std::shared_ptr<const RoadProfile> profile;  // random profile, or none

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
    if (profile && profile->x0() < x1 && profile->x1() > x0) return false;
    for (const SpeedBump& b : bumps)
      if (b.x_start < x1 && b.x_start + b.length > x0) return false;
    return true;
  }

  // The shortest wavelength of the road's features along x (bump lengths, the profile's 1 / n_max)
  // [m]; +inf for a flat road.
  double shortestFeature() const {
    double s = profile ? 1.0 / profile->spec().n_max : 1e300;
    for (const SpeedBump& b : bumps) s = std::min(s, b.length);
    return s;
  }

  // h and its derivatives (the bump containing x, if any; bumps do not overlap), plus the profile.
  template <class S>
  RoadLocal<S> local(const S& x, const S& y) const {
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
    if (profile) {
      RoadLocal<S> q{S(0.0), S(0.0), S(0.0), S(0.0), S(0.0), S(0.0)};
      profile->local(x, y, q);
      r.h = S(r.h + q.h);
      r.hx = S(r.hx + q.hx);
      r.hy = S(r.hy + q.hy);
      r.hxx = S(r.hxx + q.hxx);
      r.hxy = S(r.hxy + q.hxy);
      r.hyy = S(r.hyy + q.hyy);
    }
    return r;
  }

 private:
  static constexpr double kPi = 3.14159265358979323846;
};

// The G_d(n0) of ISO 8608's road classes A ... H (geometric means: 16e-6 m³ × 4^k); throws
// std::invalid_argument for another name.
double iso8608ClassGd0(const std::string& road_class);

// Checks mu > 0, bump length > 0, height >= 0, finite values and no overlapping bumps.
// Throws camber::InputError(file, where + "/mu" or where + "/bumps/<i>/<field>", what).
void validateRoad(const Road& road, const std::string& file, const std::string& where);

}  // namespace camber
