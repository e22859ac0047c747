#include "engine/maneuvers/iso7401.hpp"

#include <cmath>
#include <stdexcept>

namespace camber {
namespace {

// First time after index `from` at which x crosses `level` (from below when level > x[from],
// else from above), linear between samples; -1 when it never does.
double crossing(const std::vector<double>& t, const std::vector<double>& x, size_t from, double level) {
  const bool up = level > x[from];
  for (size_t k = from; k + 1 < t.size(); ++k) {
    const double a = x[k] - level, b = x[k + 1] - level;
    if ((up && a < 0 && b >= 0) || (!up && a > 0 && b <= 0)) return t[k] + (t[k + 1] - t[k]) * a / (a - b);
  }
  return -1;
}

double meanAfter(const std::vector<double>& t, const std::vector<double>& x, double t0) {
  double s = 0, w = 0;
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    if (t[k] < t0) continue;
    const double h = t[k + 1] - t[k];
    s += 0.5 * h * (x[k] + x[k + 1]);
    w += h;
  }
  return s / w;
}

}  // namespace

StepSteerMetrics stepSteerMetrics(const std::vector<double>& t, const std::vector<double>& steer,
                                  const std::vector<double>& yaw_rate, const std::vector<double>& ay,
                                  const std::vector<double>& roll, double steady_window) {
  const size_t n = t.size();
  if (n < 4 || steer.size() != n || yaw_rate.size() != n || ay.size() != n || roll.size() != n)
    throw std::invalid_argument("ISO 7401 metrics: the channels need the same four or more samples");
  if (!(t.back() - t.front() > 2 * steady_window))
    throw std::invalid_argument("ISO 7401 metrics: the run is shorter than twice the steady-state window");
  StepSteerMetrics m;
  const double t_ss = t.back() - steady_window;
  m.steer_final = meanAfter(t, steer, t_ss);
  if (m.steer_final == 0) throw std::invalid_argument("ISO 7401 metrics: no steering input");
  m.t_ref = crossing(t, steer, 0, 0.5 * m.steer_final);
  if (m.t_ref < 0) throw std::invalid_argument("ISO 7401 metrics: the steering input never reaches 50 % of its final value");
  m.yaw_rate_ss = meanAfter(t, yaw_rate, t_ss);
  m.ay_ss = meanAfter(t, ay, t_ss);
  m.roll_ss = meanAfter(t, roll, t_ss);
  m.yaw_rate_gain = m.yaw_rate_ss / m.steer_final;
  m.ay_gain = m.ay_ss / m.steer_final;
  m.roll_gradient = m.roll_ss / m.ay_ss;
  size_t k0 = 0;
  while (k0 + 1 < n && t[k0 + 1] <= m.t_ref) ++k0;
  const double tr = crossing(t, yaw_rate, k0, 0.9 * m.yaw_rate_ss);
  const double ta = crossing(t, ay, k0, 0.9 * m.ay_ss);
  if (tr < 0 || ta < 0) throw std::invalid_argument("ISO 7401 metrics: a response never reaches 90 % of its steady value");
  m.yaw_response_time = tr - m.t_ref;
  m.ay_response_time = ta - m.t_ref;
  // The yaw rate's peak: the extreme value (in the direction of the steady state) after t_ref,
  // refined by the parabola through the sample and its neighbours.
  const double sign = m.yaw_rate_ss >= 0 ? 1.0 : -1.0;
  size_t kp = k0;
  for (size_t k = k0; k < n; ++k)
    if (sign * yaw_rate[k] > sign * yaw_rate[kp]) kp = k;
  double tp = t[kp], rp = yaw_rate[kp];
  if (kp > 0 && kp + 1 < n) {
    const double h1 = t[kp] - t[kp - 1], h2 = t[kp + 1] - t[kp];
    if (std::abs(h1 - h2) < 1e-9 * h1) {
      const double a = yaw_rate[kp - 1], b = yaw_rate[kp], c = yaw_rate[kp + 1], den = a - 2 * b + c;
      if (den != 0) {
        const double s = 0.5 * (a - c) / den;  // offset in samples, |s| <= 1/2 at a discrete extremum
        tp = t[kp] + s * h1;
        rp = b - 0.25 * (a - c) * s;
      }
    }
  }
  m.yaw_peak_time = tp - m.t_ref;
  m.yaw_overshoot = rp / m.yaw_rate_ss - 1;
  return m;
}

}  // namespace camber
