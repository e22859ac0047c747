#pragma once
// ISO 4138 steady-state circular driving, constant-speed method: the speed is held and the
// steering-wheel angle increased slowly (a quasi-steady ramp), and the steady-state quantities
// are read against the lateral acceleration a_y. The gradients are least-squares slopes over the
// samples whose a_y lies in [ay_min, ay_max] (the linear range for the "low a_y" values):
//   understeer gradient (road wheels)  K  = d(δ_f - δ_r - L/R) / d a_y
//   understeer gradient (ISO 4138)     K' = d(δ_sw / i - L/R) / d a_y
//   steering-wheel angle gradient      dδ_sw / d a_y;  roll gradient dφ / d a_y;
//   sideslip gradient                  dβ / d a_y (at the centre of mass)
// with δ_f, δ_r the mean road-wheel steer angles of the front and rear axles (relative to the
// bodywork), L the wheelbase, 1/R = r / V the path curvature of the centre of mass in steady
// turning (r the yaw rate, V its speed) and i the overall steering ratio, δ_sw / δ_f at the
// start of the ramp (a_y, roll and the compliances still zero: the kinematic ratio ISO 4138 asks
// for). K' contains the axle's roll steer and any steering compliance, K only the tires', camber
// and load-transfer effects. With a linear ramp the lag of the response behind the input is a
// constant offset of δ against a_y: it moves the intercept, not the slopes.
//
// The linear bicycle model of the same vehicle gives K_bicycle = (W_f / C_f - W_r / C_r) / g with
// W the static axle loads and C the axle cornering stiffnesses (sums of the tires' dFy/dα at
// their static load and camber): the value the low-a_y gradient K is checked against.
#include <cstddef>
#include <vector>

namespace camber {

struct SteadyStateMetrics {
  double ay_min = 0, ay_max = 0;  // [m/s²] the window of the slopes
  size_t samples = 0;             // samples in the window
  double ay_reached = 0;          // [m/s²] the largest |a_y| of the run
  double wheelbase = 0;           // [m]
  double overall_ratio = 0;       // [-] δ_sw / δ_f at the start of the ramp
  double understeer_gradient = 0;     // [rad/(m/s²)] K, road-wheel angles
  double understeer_gradient_sw = 0;  // [rad/(m/s²)] K', steering-wheel angle / overall ratio
  double steer_gradient = 0;          // [rad/(m/s²)] dδ_sw / d a_y
  double roll_gradient = 0;           // [rad/(m/s²)]
  double sideslip_gradient = 0;       // [rad/(m/s²)]
};

struct SteadyStateChannels {
  std::vector<double> t, ay, yaw_rate, speed, steer_front, steer_rear, steer_wheel, roll, sideslip;
};

// The least-squares slope dy/dx over the samples `idx`, and its derivative along a direction in
// which x and y change by dx and dy (the same samples: the window does not move with the design).
double slope(const std::vector<double>& x, const std::vector<double>& y, const std::vector<size_t>& idx);
double slopeDerivative(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& dx,
                       const std::vector<double>& dy, const std::vector<size_t>& idx);

// The samples with ay_min <= |a_y| <= ay_max (a_y of one sign: the ramp's). Throws
// std::invalid_argument with the reason when fewer than 5 samples are in the window.
std::vector<size_t> steadyStateWindow(const SteadyStateChannels& c, double ay_min, double ay_max);

// y = δ_f - δ_r - L r / V per sample (the understeer angle whose slope is K) and the same with
// δ_sw / i for δ_f - δ_r.
std::vector<double> understeerAngle(const SteadyStateChannels& c, double wheelbase);
std::vector<double> understeerAngleSw(const SteadyStateChannels& c, double wheelbase, double ratio);

// The overall steering ratio δ_sw / δ_f at the first sample where |δ_sw| exceeds 2 % of its
// largest value (overallRatioSample: that sample's index, for the ratio's derivative). Both
// throw std::invalid_argument when the steering never moves or the road wheels do not steer.
size_t overallRatioSample(const SteadyStateChannels& c);
double overallSteeringRatio(const SteadyStateChannels& c);

SteadyStateMetrics steadyStateMetrics(const SteadyStateChannels& c, double wheelbase, double ay_min, double ay_max);

}  // namespace camber
