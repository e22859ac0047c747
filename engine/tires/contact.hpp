#pragma once
// Rigid-disk tire contact with a Road, slip kinematics and the vertical tire force.
//
// Geometry: the tire is a rigid disk of radius R in the wheel plane (centre c, unit spin axis
// a, world axes with z up). The spin axis points to the wheel's left, so that positive spin
// rate Ω rolls the wheel forward (along a × n); this holds for left and right wheels alike.
// The contact point is the rim point that penetrates deepest vertically into the road, found by
// sampling the lower rim in double precision (a coarse grid, then a fine grid around its best
// point) and refining with Newton iterations in S. At that
// point the rim tangent lies in the local road tangent plane, i.e. it is the lowest point of
// the disk relative to the local road plane. The reported contact point is the road surface
// point vertically below (or above) that rim point, so it lies exactly on the surface.
//
// Contact frame (ISO / TYDEX W axes): z = n (road normal at the contact point), x = a × n
// normalised (heading in the road plane, perpendicular to a), y = n × x (left).
// Inclination γ = asin(a · n): positive when the wheel top leans to -y (right, seen from
// behind). Penetration depth = (surface point - rim point) · n, positive in contact.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "engine/core/adolc_eigen.hpp"
#include "engine/core/scalar.hpp"
#include "engine/road/road.hpp"
#include "engine/tires/pac2002.hpp"
#include "engine/tires/tir_file.hpp"

namespace camber {

template <class S>
struct ContactGeometry {
  using Vec = Eigen::Matrix<S, 3, 1>;
  bool in_contact = false;  // value(depth) > 0
  Vec point;                // contact point on the road surface (world) [m]
  Vec rim;                  // deepest rim point of the disk (world) [m]
  Vec normal;               // road normal at `point`, W-axis z
  Vec ex, ey;               // W-axis x (heading) and y (left)
  S depth;                  // penetration along the normal [m]
  S gamma;                  // inclination angle [rad]
};

// Slip state of the wheel in W axes.
template <class S>
struct SlipState {
  S vx, vy;   // contact-point velocity components along ex, ey [m/s]
  S kappa;    // longitudinal slip -(vx - Ω Re)/|vx|_ε [-]
  S alpha;    // slip angle atan(vy/|vx|_ε) [rad]
};

// Tire force and moment in world axes, acting on the wheel at ContactGeometry::point.
template <class S>
struct TireWrench {
  Eigen::Matrix<S, 3, 1> force, moment;
};

namespace contact_detail {

template <class S>
using V3 = Eigen::Matrix<S, 3, 1>;

template <class S>
S dot(const V3<S>& u, const V3<S>& v) {
  return S(u(0) * v(0) + u(1) * v(1) + u(2) * v(2));
}

template <class S>
V3<S> cross(const V3<S>& u, const V3<S>& v) {
  V3<S> r;
  r << S(u(1) * v(2) - u(2) * v(1)), S(u(2) * v(0) - u(0) * v(2)), S(u(0) * v(1) - u(1) * v(0));
  return r;
}

template <class S>
V3<S> normalized(const V3<S>& u) {
  using std::sqrt;
  const S inv = S(1.0 / sqrt(dot(u, u)));
  V3<S> r;
  r << S(u(0) * inv), S(u(1) * inv), S(u(2) * inv);
  return r;
}

template <class S>
V3<double> values(const V3<S>& u) {
  return V3<double>(value(u(0)), value(u(1)), value(u(2)));
}

// In-plane rim basis: f forward and horizontal, d downward; rim(θ) = c + R (sin θ f + cos θ d).
template <class S>
struct RimBasis {
  V3<S> f, d;
};

template <class S>
RimBasis<S> rimBasis(const V3<S>& a) {
  const V3<S> up(S(0.0), S(0.0), S(1.0));
  const V3<S> f = normalized(cross(a, up));
  return {f, cross(a, f)};
}

// The rim point at the angle whose sine and cosine are sn and cs.
template <class S>
V3<S> rimPointAt(const V3<S>& c, const RimBasis<S>& b, double radius, const S& sn, const S& cs) {
  const S s = S(radius * sn), co = S(radius * cs);
  V3<S> r;
  r << S(c(0) + s * b.f(0) + co * b.d(0)), S(c(1) + s * b.f(1) + co * b.d(1)),
      S(c(2) + s * b.f(2) + co * b.d(2));
  return r;
}

template <class S>
V3<S> rimPoint(const V3<S>& c, const RimBasis<S>& b, double radius, const S& theta) {
  using std::cos;
  using std::sin;
  return rimPointAt(c, b, radius, S(sin(theta)), S(cos(theta)));
}

// The angles of a sampling grid over [centre - half, centre + half] and their sines and
// cosines; sin_c and cos_c of the centre itself.
struct GridTrig {
  std::vector<double> theta, sin, cos;
  double sin_c = 0, cos_c = 1;
};

// The grid of (centre, half, samples), computed once per thread and kept: every evaluation's
// contact search samples the same grids (the coarse one about θ = 0 and the fine ones about its
// points), and their 2 × 49 or more sines and cosines were the search's largest cost. The values
// are those std::sin and std::cos give for the grid's angles, so the search is unchanged bit for
// bit. At most 4096 grids are kept (a road whose grids keep changing starts the cache afresh).
inline const GridTrig& gridTrig(double centre, double half, int samples) {
  struct Key {
    std::uint64_t centre, half;
    int samples;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      std::uint64_t h = k.centre * 0x9E3779B97F4A7C15ull;
      h ^= (k.half + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2));
      h ^= (static_cast<std::uint64_t>(k.samples) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2));
      return static_cast<size_t>(h);
    }
  };
  thread_local std::unordered_map<Key, GridTrig, KeyHash> cache;
  const Key key{std::bit_cast<std::uint64_t>(centre), std::bit_cast<std::uint64_t>(half), samples};
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  if (cache.size() >= 4096) cache.clear();
  GridTrig g;
  g.sin_c = std::sin(centre);
  g.cos_c = std::cos(centre);
  const size_t n = static_cast<size_t>(std::max(samples, 0));
  g.theta.resize(n);
  g.sin.resize(n);
  g.cos.resize(n);
  for (int i = 0; i < samples; ++i) {
    const double th = centre - half + 2.0 * half * i / (samples - 1);
    const size_t k = static_cast<size_t>(i);
    g.theta[k] = th;
    g.sin[k] = std::sin(th);
    g.cos[k] = std::cos(th);
  }
  return cache.emplace(key, std::move(g)).first->second;
}

// Vertical penetration of the road into the disk at the rim angle of sine sn and cosine cs
// (double, for sampling).
inline double penetrationAt(const V3<double>& c, const RimBasis<double>& b, double radius,
                            const Road& road, double sn, double cs) {
  const V3<double> r = rimPointAt(c, b, radius, sn, cs);
  return road.height(r(0), r(1)) - r(2);
}

// Best rim angle on a grid over [centre - half, centre + half] (double precision).
inline double sampleDeepest(const V3<double>& c, const RimBasis<double>& b, double radius,
                            const Road& road, double centre, double half, int samples) {
  const GridTrig& g = gridTrig(centre, half, samples);
  double best_theta = centre, best = penetrationAt(c, b, radius, road, g.sin_c, g.cos_c);
  for (size_t i = 0; i < g.theta.size(); ++i) {
    const double p = penetrationAt(c, b, radius, road, g.sin[i], g.cos[i]);
    if (p > best) {
      best = p;
      best_theta = g.theta[i];
    }
  }
  return best_theta;
}

// Coarse grid size: at least `samples`, and at least 16 points per shortest road feature (bump
// length, the profile's shortest wavelength) along the rim.
inline int coarseSamples(const Road& road, double radius, double theta_max, int samples) {
  const double shortest = road.shortestFeature();
  const double arc = 2.0 * theta_max * radius;
  const double needed = std::ceil(16.0 * arc / shortest) + 1.0;
  return static_cast<int>(std::min(4001.0, std::max(static_cast<double>(samples), needed)));
}

// Newton step on dg/dθ = 0 for g(θ) = h(rim(θ)) - rim_z(θ); returns the step (0 if g'' >= 0).
template <class S>
S newtonStep(const V3<S>& c, const RimBasis<S>& b, double radius, const Road& road,
             const S& theta) {
  using std::cos;
  using std::sin;
  const S sn = S(sin(theta)), cs = S(cos(theta));
  const V3<S> r = rimPointAt(c, b, radius, sn, cs);
  const RoadLocal<S> h = road.local(r(0), r(1));
  const S s = S(radius * sn), co = S(radius * cs);
  // Rim tangent r' and curvature vector r''
  V3<S> t1, t2;
  for (int i = 0; i < 3; ++i) {
    t1(i) = S(co * b.f(i) - s * b.d(i));
    t2(i) = S(-s * b.f(i) - co * b.d(i));
  }
  const S g1 = S(h.hx * t1(0) + h.hy * t1(1) - t1(2));
  const S g2 = S(h.hxx * t1(0) * t1(0) + 2.0 * h.hxy * t1(0) * t1(1) + h.hyy * t1(1) * t1(1) +
                 h.hx * t2(0) + h.hy * t2(1) - t2(2));
  if (value(g2) >= 0) return S(0.0);
  return S(g1 / g2);
}

}  // namespace contact_detail

// Contact of a rigid disk (centre c, unit spin axis a, radius R) with the road.
// Precondition: a is a unit vector (a vertical a, a wheel lying flat, is reported as no contact
// with depth -R). theta_max: half-width of the rim arc
// searched around the bottom point [rad]; samples: points of the fine grid and minimum of the
// coarse grid, which also gets at least 16 points per shortest bump length (odd keeps θ = 0 on
// the grid); Newton steps larger than the fine grid spacing are rejected.
template <class S>
ContactGeometry<S> diskContact(const Eigen::Matrix<S, 3, 1>& c, const Eigen::Matrix<S, 3, 1>& a,
                               double radius, const Road& road, double theta_max = 1.2,
                               int samples = 49, int newton_iterations = 8) {
  using namespace contact_detail;
  using std::asin;
  ContactGeometry<S> g;
  // Degenerate wheel lying flat (spin axis vertical): reported as no contact
  const V3<double> ad = values(a);
  if (std::hypot(ad(0), ad(1)) < 1e-9) {
    g.point = g.rim = c;
    g.normal = V3<S>(S(0.0), S(0.0), S(1.0));
    g.ex = V3<S>(S(1.0), S(0.0), S(0.0));
    g.ey = V3<S>(S(0.0), S(1.0), S(0.0));
    g.depth = S(-radius);
    g.gamma = S(0.0);
    return g;
  }

  const V3<double> cd = values(c);
  const RimBasis<S> b = rimBasis(a);
  S theta = S(0.0);
  // On the flat part of the road (no bump under the disk's x extent) the deepest rim point is
  // the bottom point θ = 0 exactly (f is horizontal, d points down in the wheel plane), for
  // every value of the inputs, so its derivatives vanish too; no search is needed.
  const bool flat = road.flatBetween(cd(0) - radius, cd(0) + radius);
  // Otherwise: deepest point of a coarse grid over the lower rim, then of a fine grid around it
  const RimBasis<double> bd = rimBasis(ad);
  const int n = flat ? 0 : coarseSamples(road, radius, theta_max, samples);
  const double coarse = flat ? 0.0 : 2.0 * theta_max / (n - 1);
  const double spacing = 2.0 * coarse / (samples - 1);
  if (!flat) {
    const double start = sampleDeepest(cd, bd, radius, road, 0.0, theta_max, n);
    theta = S(sampleDeepest(cd, bd, radius, road, start, coarse, samples));
  }

  // Newton refinement of the stationary point, steps limited to one grid spacing
  for (int it = 0; !flat && it < newton_iterations; ++it) {
    const S step = newtonStep(c, b, radius, road, theta);
    const double sv = value(step);
    if (std::fabs(sv) > spacing) break;
    theta = S(theta - step);
    if (std::fabs(sv) < 1e-15) break;
  }

  // Rim point, surface point below it, normal, depth
  g.rim = rimPoint(c, b, radius, theta);
  g.point = g.rim;
  g.point(2) = road.height(g.rim(0), g.rim(1));
  g.normal = road.normal(g.rim(0), g.rim(1));
  g.depth = S((g.point(2) - g.rim(2)) * g.normal(2));
  g.in_contact = value(g.depth) > 0;

  // W axes and inclination
  g.ex = normalized(cross(a, g.normal));
  g.ey = cross(g.normal, g.ex);
  g.gamma = S(asin(dot(a, g.normal)));
  return g;
}

// Slip from the contact-point velocity v (world; for a rigid wheel carrier the wheel-centre
// velocity is the usual approximation), spin rate omega about a [rad/s] and effective rolling
// radius re [m]. Low-speed safeguard: |vx| is replaced by sqrt(vx² + v_eps²) (smooth, > 0).
template <class S>
SlipState<S> slipState(const ContactGeometry<S>& g, const Eigen::Matrix<S, 3, 1>& v,
                       const S& omega, const S& re, double v_eps = 0.1) {
  using contact_detail::dot;
  using std::atan;
  using std::sqrt;
  SlipState<S> s;
  s.vx = dot(v, g.ex);
  s.vy = dot(v, g.ey);
  const S den = S(sqrt(s.vx * s.vx + v_eps * v_eps));
  s.kappa = S((omega * re - s.vx) / den);
  s.alpha = S(atan(s.vy / den));
  return s;
}

// Effective rolling radius. With DREFF/BREFF/FREFF in the file (MF-Tyre 5.2):
//   Re = R0 - ρFz0 (DREFF atan(BREFF ρd) + FREFF ρd), ρFz0 = FNOMIN / Cz, ρd = ρ / ρFz0;
// otherwise the rigid-disk rule Re = R0 - ρ/3. ρ = max(depth, 0).
template <class S>
S effectiveRollingRadius(const TireProperties& p, const S& depth) {
  using std::atan;
  const S rho = value(depth) > 0 ? S(depth) : S(0.0);
  if (p.DREFF == 0 && p.BREFF == 0 && p.FREFF == 0)
    return S(p.UNLOADED_RADIUS - rho / 3.0);
  const double rho_fz0 = p.FNOMIN / (p.VERTICAL_STIFFNESS * p.LCZ);
  const S rd = S(rho / rho_fz0);
  return S(p.UNLOADED_RADIUS - rho_fz0 * (p.DREFF * atan(p.BREFF * rd) + p.FREFF * rd));
}

// Penetration rate for a fixed road and a translating wheel: d(depth)/dt = -n · v_centre.
template <class S>
S penetrationRate(const ContactGeometry<S>& g, const Eigen::Matrix<S, 3, 1>& v_centre) {
  return S(-contact_detail::dot(g.normal, v_centre));
}

// Vertical force Fz = LCZ Cz depth + Cd depth_rate (VERTICAL_STIFFNESS, VERTICAL_DAMPING),
// zero without contact and clipped at 0 (the road never pulls).
template <class S>
S verticalForce(const TireProperties& p, const S& depth, const S& depth_rate) {
  if (value(depth) <= 0) return S(0.0);
  const S f = S(p.LCZ * p.VERTICAL_STIFFNESS * depth + p.VERTICAL_DAMPING * depth_rate);
  if (value(f) < 0) return S(0.0);
  return f;
}

// W-axis forces and moments to world axes (applied at g.point).
template <class S>
TireWrench<S> tireWrenchWorld(const ContactGeometry<S>& g, const TireForces<S>& t) {
  TireWrench<S> w;
  for (int i = 0; i < 3; ++i) {
    w.force(i) = S(t.fx * g.ex(i) + t.fy * g.ey(i) + t.fz * g.normal(i));
    w.moment(i) = S(t.mx * g.ex(i) + t.my * g.ey(i) + t.mz * g.normal(i));
  }
  return w;
}

}  // namespace camber
