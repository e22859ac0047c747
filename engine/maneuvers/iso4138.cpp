#include "engine/maneuvers/iso4138.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace camber {

double slope(const std::vector<double>& x, const std::vector<double>& y, const std::vector<size_t>& idx) {
  double mx = 0, my = 0;
  for (size_t k : idx) {
    mx += x[k];
    my += y[k];
  }
  mx /= static_cast<double>(idx.size());
  my /= static_cast<double>(idx.size());
  double sxy = 0, sxx = 0;
  for (size_t k : idx) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
  }
  return sxy / sxx;
}

// slope = Sxy / Sxx: d slope = (dSxy - slope dSxx) / Sxx with dSxy = Σ (dx - dx̄)(y - ȳ) + (x - x̄)(dy - dȳ)
// and dSxx = 2 Σ (x - x̄)(dx - dx̄).
double slopeDerivative(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& dx,
                       const std::vector<double>& dy, const std::vector<size_t>& idx) {
  const double n = static_cast<double>(idx.size());
  double mx = 0, my = 0, mdx = 0, mdy = 0;
  for (size_t k : idx) {
    mx += x[k];
    my += y[k];
    mdx += dx[k];
    mdy += dy[k];
  }
  mx /= n;
  my /= n;
  mdx /= n;
  mdy /= n;
  double sxy = 0, sxx = 0, dsxy = 0, dsxx = 0;
  for (size_t k : idx) {
    const double ex = x[k] - mx, ey = y[k] - my, edx = dx[k] - mdx, edy = dy[k] - mdy;
    sxy += ex * ey;
    sxx += ex * ex;
    dsxy += edx * ey + ex * edy;
    dsxx += 2 * ex * edx;
  }
  return (dsxy - sxy / sxx * dsxx) / sxx;
}

std::vector<size_t> steadyStateWindow(const SteadyStateChannels& c, double ay_min, double ay_max) {
  if (!(ay_max > ay_min) || ay_min < 0)
    throw std::invalid_argument("the a_y window needs 0 <= ay_min < ay_max [m/s²]");
  // The ramp's sign: that of the largest |a_y|.
  double peak = 0;
  for (double a : c.ay)
    if (std::abs(a) > std::abs(peak)) peak = a;
  const double sgn = peak < 0 ? -1.0 : 1.0;
  std::vector<size_t> idx;
  for (size_t k = 0; k < c.ay.size(); ++k) {
    const double a = sgn * c.ay[k];
    if (a >= ay_min && a <= ay_max) idx.push_back(k);
  }
  if (idx.size() < 5) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%zu samples with %.3g <= |a_y| <= %.3g m/s² (the run reaches %.3g m/s²): the slopes need at least 5",
                  idx.size(), ay_min, ay_max, std::abs(peak));
    throw std::invalid_argument(buf);
  }
  return idx;
}

std::vector<double> understeerAngle(const SteadyStateChannels& c, double wheelbase) {
  std::vector<double> y(c.t.size());
  for (size_t k = 0; k < y.size(); ++k)
    y[k] = c.steer_front[k] - c.steer_rear[k] - wheelbase * c.yaw_rate[k] / c.speed[k];
  return y;
}

std::vector<double> understeerAngleSw(const SteadyStateChannels& c, double wheelbase, double ratio) {
  std::vector<double> y(c.t.size());
  for (size_t k = 0; k < y.size(); ++k) y[k] = c.steer_wheel[k] / ratio - wheelbase * c.yaw_rate[k] / c.speed[k];
  return y;
}

size_t overallRatioSample(const SteadyStateChannels& c) {
  double top = 0;
  for (double s : c.steer_wheel) top = std::max(top, std::abs(s));
  if (!(top > 0)) throw std::invalid_argument("the steering-wheel angle never moves: no overall steering ratio");
  for (size_t k = 0; k < c.steer_wheel.size(); ++k)
    if (std::abs(c.steer_wheel[k]) > 0.02 * top) {
      if (c.steer_front[k] == 0) break;
      return k;
    }
  throw std::invalid_argument("the front road wheels do not steer with the steering wheel: no overall steering ratio");
}

double overallSteeringRatio(const SteadyStateChannels& c) {
  const size_t k = overallRatioSample(c);
  return c.steer_wheel[k] / c.steer_front[k];
}

SteadyStateMetrics steadyStateMetrics(const SteadyStateChannels& c, double wheelbase, double ay_min, double ay_max) {
  SteadyStateMetrics m;
  m.ay_min = ay_min;
  m.ay_max = ay_max;
  m.wheelbase = wheelbase;
  for (double a : c.ay) m.ay_reached = std::max(m.ay_reached, std::abs(a));
  const std::vector<size_t> idx = steadyStateWindow(c, ay_min, ay_max);
  m.samples = idx.size();
  m.overall_ratio = overallSteeringRatio(c);
  m.understeer_gradient = slope(c.ay, understeerAngle(c, wheelbase), idx);
  m.understeer_gradient_sw = slope(c.ay, understeerAngleSw(c, wheelbase, m.overall_ratio), idx);
  m.steer_gradient = slope(c.ay, c.steer_wheel, idx);
  m.roll_gradient = slope(c.ay, c.roll, idx);
  m.sideslip_gradient = slope(c.ay, c.sideslip, idx);
  return m;
}

}  // namespace camber
