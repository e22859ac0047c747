#include "engine/maneuvers/maneuver.hpp"

#include <cmath>
#include <memory>

#include "engine/core/errors.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/tires/pac2002.hpp"

namespace camber {

// More bump pairs than any test track holds: refused rather than converted past int's range.
constexpr int kMaxBumps = 10000;

Maneuver loadManeuver(const std::string& path) { return parseManeuver(JsonIn::parseFile(path), path, ""); }

Maneuver parseManeuver(const nlohmann::json& doc, const std::string& path, const std::string& pointer) {
  const JsonIn j(doc, path, pointer);
  j.allowKeys({"name", "description", "type", "speed", "t_end", "dt_out", "steering", "transient", "road",
               "bumps", "integrator", "comfort", "analysis", "tires", "path", "driver"});
  Maneuver m;
  m.file = path;
  m.name = j.has("name") ? j["name"].string() : path;
  const std::string type = j["type"].string();
  if (type == "step_steer") m.kind = Maneuver::Kind::StepSteer;
  else if (type == "speed_bumps") m.kind = Maneuver::Kind::SpeedBumps;
  else if (type == "straight") m.kind = Maneuver::Kind::Straight;
  else if (type == "steady_state") m.kind = Maneuver::Kind::SteadyState;
  else if (type == "lane_change") m.kind = Maneuver::Kind::LaneChange;
  else j["type"].fail("unknown maneuver type \"" + type + "\" (expected step_steer, speed_bumps, straight, steady_state or lane_change)");
  m.speed = j["speed"].number();
  if (m.speed < 0) j["speed"].fail("speed must not be negative [m/s]");
  m.t_end = j["t_end"].positive();
  m.dt_out = j.has("dt_out") ? j["dt_out"].positive() : 0.01;
  if (j.has("road")) m.road = parseRoadJson(j["road"].json(), path, pointer + "/road");
  if (j.has("tires")) {
    const JsonIn tj = j["tires"];
    tj.allowKeys({"relaxation", "description"});
    m.tire_relaxation = tj["relaxation"].boolean() ? 1 : 0;
  }
  if (j.has("integrator")) {
    const JsonIn in = j["integrator"];
    in.allowKeys({"rtol", "atol", "max_step"});
    if (in.has("rtol")) m.integrator.rtol = in["rtol"].positive();
    if (in.has("atol")) m.integrator.atol = in["atol"].positive();
    if (in.has("max_step")) m.integrator.max_step = in["max_step"].positive();
  }
  const bool steered = m.kind == Maneuver::Kind::StepSteer || m.kind == Maneuver::Kind::SteadyState;
  if (steered) {
    const JsonIn s = j["steering"];
    s.allowKeys({"t0", "rate", "amplitude", "wheel_rate", "wheel_amplitude", "description"});
    m.steer_t0 = s["t0"].number();
    m.steer_wheel = s.has("wheel_amplitude");
    if (m.steer_wheel == s.has("amplitude"))
      s.fail("give the actuator's \"amplitude\" and \"rate\", or the steering wheel's \"wheel_amplitude\" and "
             "\"wheel_rate\" (divided by the vehicle's steering_ratio), one pair");
    const char* amp = m.steer_wheel ? "wheel_amplitude" : "amplitude";
    m.steer_rate = s[m.steer_wheel ? "wheel_rate" : "rate"].positive();
    m.steer_amplitude = s[amp].number();
    if (m.steer_amplitude == 0) s[amp].fail("the steering input needs a non-zero amplitude [rad]");
    if (m.steer_t0 < 0 || m.steer_t0 >= m.t_end) s["t0"].fail("the steering input must start inside [0, t_end)");
  }
  if (m.kind == Maneuver::Kind::SteadyState) {
    if (!(m.speed > 0)) j["speed"].fail("steady-state circular driving needs a positive speed [m/s]");
    if (j.has("transient")) j["transient"].fail("a steady-state run has no transient interval (that is a step steer's)");
    if (j.has("analysis")) {
      const JsonIn a = j["analysis"];
      a.allowKeys({"ay_min", "ay_max", "description"});
      if (a.has("ay_min")) m.ay_min = a["ay_min"].number();
      if (a.has("ay_max")) m.ay_max = a["ay_max"].positive();
      if (!(m.ay_min >= 0) || !(m.ay_max > m.ay_min))
        a.fail("the lateral-acceleration window needs 0 <= ay_min < ay_max [m/s²]");
    }
  } else if (j.has("analysis")) {
    j["analysis"].fail("\"analysis\" (the a_y window of the ISO 4138 gradients) belongs to steady_state runs");
  }
  if (m.kind == Maneuver::Kind::LaneChange) {
    if (!(m.speed > 0)) j["speed"].fail("a lane change needs a positive speed [m/s]");
    const JsonIn p = j["path"];
    p.allowKeys({"x_start", "offset", "sections", "vehicle_width", "vehicle_front", "vehicle_rear", "description"});
    m.path.x0 = p["x_start"].number();
    if (p.has("offset")) m.path.offset = p["offset"].number();
    if (p.has("sections")) {
      const JsonIn sec = p["sections"];
      if (!sec.json().is_array() || sec.size() != 5) sec.fail("expected the five section lengths [m] (entry lane, change, side lane, change back, exit lane)");
      double* l[5] = {&m.path.l1, &m.path.l2, &m.path.l3, &m.path.l4, &m.path.l5};
      for (size_t i = 0; i < 5; ++i) *l[i] = sec.at(i).positive();
    }
    m.vehicle_width = p["vehicle_width"].positive();
    m.vehicle_front = p["vehicle_front"].positive();
    m.vehicle_rear = p["vehicle_rear"].positive();
    const JsonIn dj = j["driver"];
    dj.allowKeys({"preview_time", "gain", "near_preview_time", "near_gain", "actuator_frequency", "actuator_damping",
                  "eye_x", "description"});
    m.driver_preview_time = dj["preview_time"].positive();
    m.driver_gain = dj["gain"].positive();
    if (dj.has("actuator_frequency")) m.driver_frequency = dj["actuator_frequency"].positive();
    if (dj.has("actuator_damping")) m.driver_damping = dj["actuator_damping"].positive();
    if (dj.has("eye_x")) m.driver_eye_x = dj["eye_x"].number();
    if (dj.has("near_preview_time") || dj.has("near_gain")) {
      // A two-point driver: both keys, the near point nearer than the far one.
      m.driver_near_preview_time = dj["near_preview_time"].positive();
      m.driver_near_gain = dj["near_gain"].positive();
      if (!(m.driver_near_preview_time < m.driver_preview_time))
        dj["near_preview_time"].fail("expected a near preview time [s] shorter than preview_time (" +
                                     formatNumber(m.driver_preview_time) + " s)");
    }
    const double end = m.path.x0 + m.path.l1 + m.path.l2 + m.path.l3 + m.path.l4 + m.path.l5;
    if (m.speed * m.t_end < end - m.path.x0)
      j["t_end"].fail("the run covers " + formatNumber(m.speed * m.t_end) + " m at " + formatNumber(m.speed) +
                      " m/s: too short for the course's " + formatNumber(end - m.path.x0) + " m");
  } else if (j.has("path") || j.has("driver")) {
    j[j.has("path") ? "path" : "driver"].fail("the path and the driver belong to lane_change maneuvers");
  }
  if (m.kind == Maneuver::Kind::StepSteer) {
    const JsonIn tr = j["transient"];
    tr.allowKeys({"t0", "t1"});
    m.transient_t0 = tr["t0"].number();
    m.transient_t1 = tr["t1"].number();
    if (!(m.transient_t1 > m.transient_t0)) tr["t1"].fail("the transient interval needs t1 > t0 [s]");
    if (m.transient_t1 > m.t_end) tr["t1"].fail("the transient interval must end before t_end");
    const double ramp_end = m.steer_t0 + std::abs(m.steer_amplitude) / m.steer_rate;
    if (ramp_end + 2.0 > m.t_end)
      j["t_end"].fail("the run ends " + formatNumber(m.t_end - ramp_end) +
                      " s after the steering ramp: too short to reach a steady state (give at least 2 s)");
  }
  if (m.kind == Maneuver::Kind::SpeedBumps) {
    if (!(m.speed > 0)) j["speed"].fail("a bump run needs a positive speed [m/s]");
    const JsonIn b = j["bumps"];
    b.allowKeys({"first_x", "spacing", "count", "length", "height", "description"});
    const double x0 = b["first_x"].number(), sp = b["spacing"].positive(), len = b["length"].positive();
    const double h = b["height"].positive();
    const double count = b["count"].positive();
    if (count != std::floor(count) || count > kMaxBumps)
      b["count"].fail("expected a whole number of bump pairs from 1 to " + std::to_string(kMaxBumps) + ", found " +
                      formatNumber(count));
    if (sp <= len) b["spacing"].fail("bumps overlap: spacing must exceed the bump length [m]");
    for (int i = 0; i < static_cast<int>(count); ++i) m.road.bumps.push_back(SpeedBump{x0 + i * sp, len, h});
    validateRoad(m.road, path, pointer + "/bumps");
  }
  if (j.has("comfort")) {
    const JsonIn c = j["comfort"];
    m.comfort.given = true;
    if (m.kind == Maneuver::Kind::LaneChange) c.fail("a lane change's objective is the path error; \"comfort\" belongs to speed_bumps and straight runs");
    if (m.kind == Maneuver::Kind::StepSteer || m.kind == Maneuver::Kind::SteadyState)
      c.fail(std::string("a ") + (m.kind == Maneuver::Kind::StepSteer ? "step steer's objective is handling" : "steady-state run's objective is the understeer gradient") +
             "; \"comfort\" belongs to speed_bumps and straight runs");
    c.allowKeys({"measure", "point", "axis", "description"});
    const std::string measure = c["measure"].string();
    if (measure == "paper") m.comfort.measure = Maneuver::Comfort::Measure::Paper;
    else if (measure == "iso2631_rms") m.comfort.measure = Maneuver::Comfort::Measure::Iso2631Rms;
    else if (measure == "iso2631_vdv") m.comfort.measure = Maneuver::Comfort::Measure::Iso2631Vdv;
    else c["measure"].fail("unknown comfort measure \"" + measure + "\" (expected paper, iso2631_rms or iso2631_vdv)");
    if (m.comfort.measure != Maneuver::Comfort::Measure::Paper) {
      m.comfort.point = c["point"].string();
      const std::string axis = c.has("axis") ? c["axis"].string() : "z";
      if (axis == "x") m.comfort.axis = 0;
      else if (axis == "y") m.comfort.axis = 1;
      else if (axis == "z") m.comfort.axis = 2;
      else c["axis"].fail("expected \"x\", \"y\" or \"z\" (intermediate axes), found \"" + axis + "\"");
    } else if (c.has("point") || c.has("axis")) {
      c.fail("the paper's comfort measure is the bodywork's vertical acceleration: it takes no point or axis");
    }
  }
  return m;
}

std::string Maneuver::objective() const {
  if (kind == Kind::StepSteer) return "handling";
  if (kind == Kind::SteadyState) return "understeer";
  if (kind == Kind::LaneChange) return "path_error";
  if (kind == Kind::SpeedBumps || comfort.given) return "comfort";
  return "";
}

Model applyManeuver(const Model& vehicle, const Maneuver& man) {
  Model m = vehicle;
  if (!m.vehicle.present)
    throw InputError(m.file, "/vehicle", "a maneuver needs a vehicle model (a \"vehicle\" block naming the bodywork)");
  m.road = man.road;
  for (SpeedController& c : m.controllers) c.target = Real{man.speed, -1};
  if (man.tire_relaxation >= 0) {
    for (ForceElement& e : m.forces) {
      if (e.kind != ForceElement::Kind::Tire) continue;
      e.relaxation = man.tire_relaxation == 1;
      if (e.relaxation && !hasRelaxationLengths(*e.tire))
        throw InputError(man.file, "/tires/relaxation",
                         "the tire \"" + e.name + "\" of " + m.file +
                             " has no relaxation lengths in its property file (PTX1 and PTY1 must be positive)");
    }
    m.indexTireStates();
  }
  if (man.kind == Maneuver::Kind::LaneChange) {
    if (m.vehicle.steering_coord < 0 || !(m.vehicle.steering_ratio > 0))
      throw InputError(m.file, "/vehicle/steering_ratio",
                       "a lane change's driver steers the steering wheel: the vehicle needs its steering coordinate and steering_ratio");
    const int body = m.vehicle.bodywork;
    const Joint* free = nullptr;
    for (const Joint& jt : m.joints)
      if (jt.child == body && jt.parent < 0 && jt.type == JointType::Free) free = &jt;
    if (!free || !free->frame.isIdentity(1e-12))
      throw InputError(m.file, "/joints", "a lane change's driver reads the bodywork's pose from a free joint to ground "
                                          "with the ground's axes: the bodywork has none");
    auto f = std::make_shared<PathFollower>();
    f->path = man.path;
    f->preview = man.speed * man.driver_preview_time;
    f->gain = man.driver_gain / m.vehicle.steering_ratio;
    f->eye_x = man.driver_eye_x;
    f->near_preview = man.speed * man.driver_near_preview_time;
    f->near_gain = man.driver_near_gain / m.vehicle.steering_ratio;
    f->vehicle_width = man.vehicle_width;
    f->wn = 2.0 * M_PI * man.driver_frequency;
    f->zeta = man.driver_damping;
    f->cx = free->coords[0];
    f->cy = free->coords[1];
    f->cyaw = free->coords[3];
    f->joint_point = free->point;
    Driver& dr = m.drivers[static_cast<size_t>(m.driven[static_cast<size_t>(m.vehicle.steering_coord)])];
    dr.follower = f;
    m.indexTireStates();
  }
  if (man.kind == Maneuver::Kind::StepSteer || man.kind == Maneuver::Kind::SteadyState) {
    if (m.vehicle.steering_coord < 0)
      throw InputError(m.file, "/vehicle/steering", "a steered maneuver needs the steering coordinate of the vehicle");
    Driver& dr = m.drivers[static_cast<size_t>(m.driven[static_cast<size_t>(m.vehicle.steering_coord)])];
    dr.f = TimeFunction{};
    dr.f.kind = TimeFunction::Kind::Ramp;
    dr.f.a = Real{0.0, -1};
    double amplitude = man.steer_amplitude;
    if (man.steer_wheel) {
      if (!(m.vehicle.steering_ratio > 0))
        throw InputError(m.file, "/vehicle/steering_ratio",
                         "the maneuver " + man.file + " gives a steering-wheel angle: the vehicle needs its steering_ratio");
      amplitude /= m.vehicle.steering_ratio;
    }
    dr.f.b = Real{amplitude, -1};
    dr.f.t0 = Real{man.steer_t0, -1};
    dr.f.duration = Real{std::abs(man.steer_amplitude) / man.steer_rate, -1};
    if (man.kind == Maneuver::Kind::SteadyState) {
      // A linear ramp at constant rate (the response's lag is then a constant offset).
      dr.f = TimeFunction{};
      dr.f.kind = TimeFunction::Kind::Table;
      dr.f.times = {man.steer_t0, man.steer_t0 + std::abs(man.steer_amplitude) / man.steer_rate};
      dr.f.values = {0.0, amplitude};
    }
  }
  return m;
}

SimulationOptions maneuverOptions(const Maneuver& man) {
  SimulationOptions o;
  o.t_end = man.t_end;
  o.dt_out = man.dt_out;
  o.integrator = man.integrator;
  o.equilibrium_speed = man.speed;
  o.start_in_equilibrium = true;
  return o;
}

}  // namespace camber
