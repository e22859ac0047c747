// Road validation (see road.hpp).
#include "engine/road/road.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <sstream>

#include "engine/core/errors.hpp"

namespace camber {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string bumpWhere(const std::string& where, std::size_t i, const char* field) {
  return where + "/bumps/" + std::to_string(i) + "/" + field;
}

// One bump on its own: finite start, positive length, non-negative height.
void validateBump(const SpeedBump& b, std::size_t i, const std::string& file,
                  const std::string& where) {
  if (!std::isfinite(b.x_start))
    throw InputError(file, bumpWhere(where, i, "x_start"), "bump start must be a finite number");
  if (!std::isfinite(b.length) || !(b.length > 0))
    throw InputError(file, bumpWhere(where, i, "length"),
                     "bump length must be a finite number > 0 m, got " + num(b.length));
  if (!std::isfinite(b.height) || b.height < 0)
    throw InputError(file, bumpWhere(where, i, "height"),
                     "bump height must be a finite number >= 0 m, got " + num(b.height));
}

}  // namespace

double iso8608ClassGd0(const std::string& road_class) {
  const std::string classes = "ABCDEFGH";
  const size_t k = road_class.size() == 1 ? classes.find(road_class[0]) : std::string::npos;
  if (k == std::string::npos) throw std::invalid_argument("ISO 8608 road classes are A to H");
  return 16e-6 * std::pow(4.0, static_cast<double>(k));
}

namespace {
// Quintic smoothstep 10 s³ - 15 s⁴ + 6 s⁵ on [0, 1] (0 below, 1 above) and its derivatives in s.
void smoothstep(double s, double& w, double& w1, double& w2) {
  if (s <= 0) {
    w = w1 = w2 = 0;
  } else if (s >= 1) {
    w = 1;
    w1 = w2 = 0;
  } else {
    w = s * s * s * (10 - 15 * s + 6 * s * s);
    w1 = 30 * s * s * (1 - s) * (1 - s);
    w2 = 60 * s * (1 - s) * (1 - 2 * s);
  }
}
}  // namespace

RoadProfile::RoadProfile(const RoadProfileSpec& spec) : spec_(spec) {
  const RoadProfileSpec& p = spec_;
  if (!(p.n_min > 0 && p.n_max > p.n_min) || p.components < 1 || !(p.length > 2 * p.ramp) || !(p.ramp > 0) ||
      !(p.half_track > 0) || !(p.gd0 >= 0))
    throw std::invalid_argument("RoadProfile: invalid specification");
  const double n0 = 0.1, span = std::log(p.n_max / p.n_min);
  const size_t N = static_cast<size_t>(p.components);
  std::mt19937_64 gen(p.seed);
  // A uniform phase in [0, 2π) from 53 random bits (no distribution object, whose algorithm the
  // standard leaves to the library).
  auto phase = [&gen] { return 2.0 * M_PI * static_cast<double>(gen() >> 11) * 0x1.0p-53; };
  double var = 0;
  for (size_t i = 0; i < N; ++i) {
    const double n = p.n_min * std::exp(span * (static_cast<double>(i) + 0.5) / static_cast<double>(N));
    const double dn = n * span / static_cast<double>(N);
    const double a = std::sqrt(2.0 * p.gd0 * std::pow(n / n0, -p.waviness) * dn);
    n_.push_back(n);
    amp_.push_back(a);
    var += 0.5 * a * a;
  }
  rms_ = std::sqrt(var);
  for (auto& ph : phase_)
    for (size_t i = 0; i < N; ++i) ph.push_back(phase());
  dx_ = 1.0 / (20.0 * p.n_max);
  const size_t nodes = static_cast<size_t>(std::ceil(p.length / dx_)) + 1;
  dx_ = p.length / static_cast<double>(nodes - 1);
  hm_.resize(3 * nodes);
  hd_.resize(3 * nodes);
  for (size_t k = 0; k < nodes; ++k) {
    const double x = x0() + static_cast<double>(k) * dx_;
    double l[3], r[3];
    exact(0, x, l[0], l[1], l[2]);
    exact(1, x, r[0], r[1], r[2]);
    for (int j = 0; j < 3; ++j) {
      hm_[3 * k + static_cast<size_t>(j)] = 0.5 * (l[j] + r[j]);
      hd_[3 * k + static_cast<size_t>(j)] = 0.5 * (l[j] - r[j]);
    }
  }
}

void RoadProfile::exact(int track, double x, double& h, double& hx, double& hxx) const {
  h = hx = hxx = 0;
  if (!(x > x0() && x < x1())) return;
  double s = 0, s1 = 0, s2 = 0;
  const std::vector<double>& ph = phase_[track == 0 ? 0 : 1];
  for (size_t i = 0; i < n_.size(); ++i) {
    const double k = 2.0 * M_PI * n_[i], arg = k * x + ph[i];
    const double c = std::cos(arg), sn = std::sin(arg);
    s += amp_[i] * c;
    s1 -= amp_[i] * k * sn;
    s2 -= amp_[i] * k * k * c;
  }
  // Fade in and out: window W(x) = S((x - x0) / ramp) S((x1 - x) / ramp).
  const double R = spec_.ramp;
  double a, a1, a2, b, b1, b2;
  smoothstep((x - x0()) / R, a, a1, a2);
  smoothstep((x1() - x) / R, b, b1, b2);
  const double W = a * b, W1 = (a1 * b - a * b1) / R, W2 = (a2 * b - 2 * a1 * b1 + a * b2) / (R * R);
  h = W * s;
  hx = W1 * s + W * s1;
  hxx = W2 * s + 2 * W1 * s1 + W * s2;
}

void validateRoad(const Road& road, const std::string& file, const std::string& where) {
  // Friction
  if (!std::isfinite(road.mu) || !(road.mu > 0))
    throw InputError(file, where + "/mu", "road friction mu must be > 0, got " + num(road.mu));

  // Each bump
  for (std::size_t i = 0; i < road.bumps.size(); ++i) validateBump(road.bumps[i], i, file, where);

  // No overlap: sort indices by start, each bump must start at or after the previous end
  std::vector<std::size_t> order(road.bumps.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return road.bumps[a].x_start < road.bumps[b].x_start;
  });
  for (std::size_t j = 1; j < order.size(); ++j) {
    const SpeedBump& prev = road.bumps[order[j - 1]];
    const SpeedBump& cur = road.bumps[order[j]];
    const double prev_end = prev.x_start + prev.length;
    if (cur.x_start < prev_end)
      throw InputError(file, bumpWhere(where, order[j], "x_start"),
                       "bump " + std::to_string(order[j]) + " starts at x = " + num(cur.x_start) +
                           " m, inside bump " + std::to_string(order[j - 1]) + " (x = " +
                           num(prev.x_start) + " .. " + num(prev_end) +
                           " m); bumps must not overlap");
  }
}

}  // namespace camber
