// camber evaluate MODEL.json --maneuver M.json [--set NAME=VALUE ...] [--gradient] [--params ...]
// The maneuver's objective and the grip and contact constraints as JSON, with exact gradients.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/options.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/optimization/objectives.hpp"

namespace camber::app {

namespace {

nlohmann::json criterionJson(const Model& m, const Evaluation& ev, const Criterion& c, bool constraint) {
  nlohmann::json j = {{"name", c.name}, {"value", c.value}, {"unit", c.unit}, {"description", c.description}};
  if (constraint) j["max_over_samples"] = c.exact_max;
  if (!ev.params.empty()) {
    nlohmann::json g = nlohmann::json::object(), gn = nlohmann::json::object();
    for (size_t k = 0; k < ev.params.size(); ++k) {
      const Parameter& p = m.parameters[static_cast<size_t>(ev.params[k])];
      g[p.name] = c.gradient[k];
      gn[p.name] = c.gradient_normalised[k];
    }
    j["gradient"] = g;
    j["gradient_unit"] = c.unit + " per unit of each parameter";
    j["gradient_normalised"] = gn;
    j["gradient_normalised_unit"] = c.unit + " per unit of the normalised parameter (eq. 14)";
  }
  return j;
}

}  // namespace

void registerEvaluate(CLI::App& app) {
  auto* cmd = app.add_subcommand("evaluate", "Objective of a maneuver and the grip/contact constraints (JSON), with --gradient their exact derivatives");
  static std::string file, maneuver, params = "design";
  static std::vector<std::string> sets;
  static bool gradient = false;
  static ObjectiveOptions oo;
  cmd->add_option("model", file, "Model file (JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--maneuver", maneuver, "Maneuver file (JSON): step_steer (handling), speed_bumps (comfort), steady_state (understeer) or straight with a comfort block")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", sets, "Override a named parameter: NAME=VALUE (SI units)");
  cmd->add_flag("--gradient", gradient, "Also the derivatives with respect to the chosen parameters (direct differentiation)");
  cmd->add_option("--params", params, "Comma-separated: design (every parameter not marked \"design\": false), all, names, or patterns with '*' (hp_*: the coach's front hardpoints)")->capture_default_str();
  cmd->add_option("--grip-limit", oo.grip_limit, "Largest friction utilisation allowed [-]")->capture_default_str()->check(kFinitePositive);
  cmd->add_option("--min-load", oo.min_load, "Smallest tire vertical load allowed [N]")->capture_default_str()->check(kFinite);
  cmd->add_option("--ks-rho", oo.ks_rho, "Kreisselmeier-Steinhauser aggregation parameter [-]")->capture_default_str()->check(kFinitePositive);
  cmd->callback([] {
    const Maneuver man = loadManeuver(maneuver);
    if (man.objective().empty())
      throw InputError(maneuver, "/type",
                       "a straight run has no objective without a \"comfort\" block: use a step_steer or speed_bumps "
                       "maneuver, or give the run a comfort measure");
    const Model m = applyManeuver(loadModel(file, parseSets(sets)), man);
    const std::vector<int> sel = gradient ? selectParameters(m, splitCommaList(params)) : std::vector<int>{};
    const Evaluation ev = evaluateManeuver(m, man, sel, oo);
    nlohmann::json params_json = nlohmann::json::array();
    for (int p : sel) {
      const Parameter& q = m.parameters[static_cast<size_t>(p)];
      params_json.push_back({{"name", q.name}, {"value", q.value}, {"unit", q.unit}, {"lower", q.lower}, {"upper", q.upper}});
    }
    nlohmann::json out = {{"model", m.name},
                                {"maneuver", man.name},
                                {"objective", criterionJson(m, ev, ev.objective, false)},
                                {"constraints", {criterionJson(m, ev, ev.grip, true), criterionJson(m, ev, ev.contact, true)}},
                                {"ks_rho", oo.ks_rho},
                                {"parameters", params_json},
                                {"steps", ev.steps},
                                {"wall_seconds", ev.wall_seconds}};
    if (ev.has_iso7401) {
      const StepSteerMetrics& k = ev.iso7401;
      const char* in = ev.steer_is_wheel ? "steering-wheel angle" : "steering actuator angle";
      out["iso7401"] = {
          {"input", in},
          {"reference_time_s", k.t_ref},
          {"steer_final_rad", k.steer_final},
          {"yaw_rate_steady_rad_s", k.yaw_rate_ss},
          {"lateral_acceleration_steady_m_s2", k.ay_ss},
          {"roll_steady_rad", k.roll_ss},
          {"yaw_rate_gain_1_s", k.yaw_rate_gain},
          {"lateral_acceleration_gain_m_s2_per_rad", k.ay_gain},
          {"yaw_rate_response_time_s", k.yaw_response_time},
          {"lateral_acceleration_response_time_s", k.ay_response_time},
          {"yaw_rate_peak_response_time_s", k.yaw_peak_time},
          {"yaw_rate_overshoot", k.yaw_overshoot},
          {"roll_gradient_rad_per_m_s2", k.roll_gradient},
          {"roll_gradient_deg_per_g", k.roll_gradient * 180.0 / M_PI * 9.81},
          {"description", "ISO 7401 step-steer metrics: times from the input's 50 % point; steady state = mean of the "
                          "last 1 s; a_y at the vehicle's centre of mass (vehicle.cg.ay), roll of the sprung mass"}};
    }
    if (ev.has_iso3888) {
      const LaneChangeMetrics& k = ev.iso3888;
      out["iso3888"] = {
          {"path_error_max_m", k.path_error_max},
          {"path_error_rms_m", k.path_error_rms},
          {"lateral_acceleration_peak_m_s2", k.ay_peak},
          {"yaw_rate_peak_rad_s", k.yaw_rate_peak},
          {"steering_wheel_angle_peak_rad", k.steer_peak},
          {"min_cone_clearance_m", std::isfinite(k.min_clearance) ? nlohmann::json(k.min_clearance) : nlohmann::json()},
          {"cones_hit", k.cones_hit},
          {"tightest_gate", k.worst_gate},
          {"tightest_at_x_m", k.worst_x},
          {"description", "ISO 3888-1 double lane change with the path-following driver: the centre of mass's lateral "
                          "deviation from the reference path, peaks, and the footprint corners' smallest clearance to "
                          "the cone lanes of sections 1, 3 and 5 (negative: a cone is hit)"}};
    }
    if (ev.has_iso4138) {
      const SteadyStateMetrics& k = ev.iso4138;
      const Evaluation::Bicycle& b = ev.bicycle;
      const double dg = 180.0 / M_PI * 9.81;  // rad/(m/s²) -> deg/g
      out["iso4138"] = {
          {"method", "constant speed, steering-wheel angle increased slowly (linear ramp)"},
          {"ay_window_m_s2", {k.ay_min, k.ay_max}},
          {"samples", k.samples},
          {"ay_reached_m_s2", k.ay_reached},
          {"wheelbase_m", k.wheelbase},
          {"overall_steering_ratio", k.overall_ratio},
          {"understeer_gradient_deg_per_g", k.understeer_gradient_sw * dg},
          {"understeer_gradient_road_wheels_deg_per_g", k.understeer_gradient * dg},
          {"steering_wheel_angle_gradient_deg_per_g", k.steer_gradient * dg},
          {"roll_gradient_deg_per_g", k.roll_gradient * dg},
          {"sideslip_gradient_deg_per_g", k.sideslip_gradient * dg},
          {"description", "least-squares slopes over the a_y window: understeer gradient d(steering-wheel angle / overall "
                          "ratio - L/R)/d a_y (ISO 4138), the same from the road wheels' mean steer angles (front minus "
                          "rear axle), roll of the sprung mass, sideslip at the centre of mass"}};
      out["bicycle_model"] = {
          {"front_tires", b.front_tires},
          {"rear_tires", b.rear_tires},
          {"front_axle_load_N", b.front_load},
          {"rear_axle_load_N", b.rear_load},
          {"front_cornering_stiffness_N_per_rad", b.front_cornering_stiffness},
          {"rear_cornering_stiffness_N_per_rad", b.rear_cornering_stiffness},
          {"understeer_gradient_deg_per_g", b.understeer_gradient * dg},
          {"front_aligning_stiffness_N_m_per_rad", b.front_aligning_stiffness},
          {"rear_aligning_stiffness_N_m_per_rad", b.rear_aligning_stiffness},
          {"understeer_gradient_with_aligning_moments_deg_per_g", b.understeer_gradient_aligning * dg},
          {"description", "linear bicycle model of the same vehicle: (W_f/C_f - W_r/C_r)/g, static axle loads and the "
                          "tires' cornering stiffness dFy/dalpha at their static load and camber; and with the tires' aligning "
                          "moments in the yaw balance (aligning stiffness -dMz/dalpha, pneumatic trails)"}};
    }
    std::printf("%s\n", out.dump(1).c_str());
  });
}

}  // namespace camber::app
