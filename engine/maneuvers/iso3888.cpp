#include "engine/maneuvers/iso3888.hpp"

#include <algorithm>
#include <cmath>

#include "engine/model/lane_path.hpp"

namespace camber {

std::vector<LaneGate> laneGates(const LanePath& p, double W) {
  const double a = p.x0 + p.l1, b = a + p.l2, c = b + p.l3, e = c + p.l4;
  return {{"entry lane (section 1)", p.x0, a, 0.0, 1.1 * W + 0.25},
          {"side lane (section 3)", b, c, p.offset, 1.2 * W + 0.25},
          {"exit lane (section 5)", e, e + p.l5, 0.0, std::max(std::min(1.3 * W + 0.25, 3.0), W)}};
}

double rmsOver(const std::vector<double>& t, const std::vector<double>& e) {
  double s = 0;
  for (size_t k = 0; k + 1 < t.size(); ++k) s += 0.5 * (t[k + 1] - t[k]) * (e[k] * e[k] + e[k + 1] * e[k + 1]);
  return std::sqrt(s / (t.back() - t.front()));
}

double rmsDerivative(const std::vector<double>& t, const std::vector<double>& e, const std::vector<double>& de) {
  const double r = rmsOver(t, e);
  if (!(r > 0)) return 0.0;
  double s = 0;
  for (size_t k = 0; k + 1 < t.size(); ++k) s += 0.5 * (t[k + 1] - t[k]) * (e[k] * de[k] + e[k + 1] * de[k + 1]);
  return s / ((t.back() - t.front()) * r);
}

LaneChangeMetrics laneChangeMetrics(const std::vector<double>& t, const std::vector<double>& x,
                                    const std::vector<double>& y, const std::vector<double>& yaw,
                                    const std::vector<double>& ay, const std::vector<double>& yaw_rate,
                                    const std::vector<double>& steer, const LanePath& p, double W, double front,
                                    double rear) {
  LaneChangeMetrics m;
  std::vector<double> e(t.size());
  for (size_t k = 0; k < t.size(); ++k) {
    e[k] = y[k] - laneOffset(p, x[k]).y;
    m.path_error_max = std::max(m.path_error_max, std::abs(e[k]));
    m.ay_peak = std::max(m.ay_peak, std::abs(ay[k]));
    m.yaw_rate_peak = std::max(m.yaw_rate_peak, std::abs(yaw_rate[k]));
    m.steer_peak = std::max(m.steer_peak, std::abs(steer[k]));
  }
  m.path_error_rms = rmsOver(t, e);
  const std::vector<LaneGate> gates = laneGates(p, W);
  m.min_clearance = 1e300;
  for (size_t k = 0; k < t.size(); ++k) {
    const double c = std::cos(yaw[k]), s = std::sin(yaw[k]);
    for (double lx : {front, -rear})
      for (double ly : {0.5 * W, -0.5 * W}) {
        const double cx = x[k] + c * lx - s * ly, cy = y[k] + s * lx + c * ly;
        for (const LaneGate& g : gates) {
          if (cx < g.x0 || cx > g.x1) continue;
          const double clear = 0.5 * g.width - std::abs(cy - g.yc);
          if (clear < m.min_clearance) {
            m.min_clearance = clear;
            m.worst_gate = g.name;
            m.worst_x = cx;
          }
        }
      }
  }
  if (m.min_clearance == 1e300) m.min_clearance = NAN;  // the run never reached a gate
  m.cones_hit = m.min_clearance < 0;
  return m;
}

}  // namespace camber
