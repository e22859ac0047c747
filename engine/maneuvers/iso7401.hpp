#pragma once
// ISO 7401 step-steer metrics from the time histories of a run: the reference time (the steering
// input at 50 % of its final value), the steady state (the mean over the last `steady_window`
// seconds), response times (from the reference time to 90 % of the steady value), the yaw rate's
// peak response time and overshoot, the steady-state gains per steering-wheel angle and the roll
// gradient. Crossing times are interpolated linearly between samples.
//
// Response and peak times are not smooth functions of the design (a crossing moves from sample
// interval to sample interval, a peak can change which local maximum it is), so they have no
// gradients here; the steady-state gains and the roll gradient are means of smooth channels.
#include <string>
#include <vector>

namespace camber {

struct StepSteerMetrics {
  double t_ref = 0;            // [s] steering input at 50 % of its final value
  double steer_final = 0;      // [rad] final steering-wheel angle (actuator angle × ratio)
  double yaw_rate_ss = 0;      // [rad/s] steady-state yaw rate
  double ay_ss = 0;            // [m/s²] steady-state lateral acceleration
  double roll_ss = 0;          // [rad] steady-state roll angle
  double yaw_rate_gain = 0;    // [(rad/s)/rad] yaw_rate_ss / steer_final
  double ay_gain = 0;          // [(m/s²)/rad] ay_ss / steer_final
  double yaw_response_time = 0;  // [s] t(r = 0.9 r_ss) - t_ref
  double ay_response_time = 0;   // [s] t(a_y = 0.9 a_y,ss) - t_ref
  double yaw_peak_time = 0;      // [s] t(r = r_max) - t_ref
  double yaw_overshoot = 0;      // [-] r_max / r_ss - 1
  double roll_gradient = 0;      // [rad/(m/s²)] roll_ss / ay_ss
};

// t and the channels sampled together; steer is the steering-wheel angle (or the actuator's,
// with its ratio folded in by the caller). Throws std::invalid_argument when the record is too
// short, the input never reaches 50 % or a response never reaches 90 % of its steady value.
StepSteerMetrics stepSteerMetrics(const std::vector<double>& t, const std::vector<double>& steer,
                                  const std::vector<double>& yaw_rate, const std::vector<double>& ay,
                                  const std::vector<double>& roll, double steady_window = 1.0);

}  // namespace camber
