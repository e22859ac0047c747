#include "engine/optimization/objectives.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/core/errors.hpp"
#include "engine/model/lane_path.hpp"
#include "engine/optimization/iso2631.hpp"
#include "engine/core/forward_ad.hpp"
#include "engine/tires/pac2002.hpp"

namespace camber {
namespace {

const std::vector<double>& channelOf(const SimulationResult& r, const std::string& name) {
  const Channel* c = r.find(name);
  if (!c) throw InputError("", name, "the run has no channel " + name + " (not a vehicle model?)");
  return c->values;
}

const std::vector<double>& sensOf(const SensitivityResult& s, size_t j, const std::string& name) {
  const std::vector<double>* v = s.find(j, name);
  if (!v) throw InputError("", name, "no sensitivity channel " + name);
  return *v;
}

// Trapezoid weights of the samples for ∫_{t0}^{t1} (samples outside get 0).
std::vector<double> trapezoid(const std::vector<double>& t, double t0, double t1) {
  std::vector<double> w(t.size(), 0.0);
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    const double a = std::max(t[k], t0), b = std::min(t[k + 1], t1);
    if (b <= a) continue;
    // Linear interpolation inside the interval [t_k, t_k+1] restricted to [a, b].
    const double h = t[k + 1] - t[k];
    const double wa = (t[k + 1] - a) / h, wb = (t[k + 1] - b) / h;  // weight of sample k at a, b
    const double len = b - a;
    w[k] += 0.5 * len * (wa + wb);
    w[k + 1] += 0.5 * len * ((1 - wa) + (1 - wb));
  }
  return w;
}

// KS aggregate of the constraint samples g[i] with their gradients dg[j][i].
void aggregate(Criterion& c, const std::vector<double>& g, const std::vector<std::vector<double>>& dg, double rho) {
  double gmax = -1e300;
  for (double x : g) gmax = std::max(gmax, x);
  double sum = 0;
  std::vector<double> w(g.size());
  for (size_t i = 0; i < g.size(); ++i) sum += (w[i] = std::exp(rho * (g[i] - gmax)));
  c.value = gmax + std::log(sum) / rho;
  c.exact_max = gmax;
  for (size_t j = 0; j < dg.size(); ++j) {
    double s = 0;
    for (size_t i = 0; i < g.size(); ++i) s += w[i] / sum * dg[j][i];
    c.gradient[j] = s;
  }
}

// ISO 4138 constant-speed steady state: the gradients, the understeer objective K' with its
// exact gradient, and the bicycle model of the same vehicle.
void steadyState(const Model& m, const Maneuver& man, const SimulationResult& run, const SensitivityResult* sens,
                 Evaluation& ev) {
  if (m.vehicle.steering_coord < 0 || !(m.vehicle.steering_ratio > 0))
    throw InputError(m.file, "/vehicle/steering_ratio",
                     "ISO 4138 reads the steering-wheel angle: the vehicle needs its steering coordinate and steering_ratio");
  // Axles by the wheel centres' x at the start (straight running along x).
  struct TireAt {
    const ForceElement* e;
    double x;
  };
  std::vector<TireAt> tires;
  double xmax = -1e300;
  for (const ForceElement& e : m.forces) {
    if (e.kind != ForceElement::Kind::Tire) continue;
    const double x = channelOf(run, "pos." + m.bodies[static_cast<size_t>(e.body_a)].name + ".x").front();
    tires.push_back({&e, x});
    xmax = std::max(xmax, x);
  }
  Evaluation::Bicycle& bi = ev.bicycle;
  double xf = 0, xr = 0;
  for (const TireAt& ta : tires) {
    const bool front = ta.x > xmax - 0.5;
    (front ? bi.front_tires : bi.rear_tires).push_back(ta.e->name);
    (front ? xf : xr) += ta.x;
    // dFy/dα and dMz/dα at the static load and camber, straight running (α = κ = 0), by forward
    // AD of the same Magic Formula the run uses.
    const double fz = channelOf(run, "tire." + ta.e->name + ".fz").front();
    const double gamma = channelOf(run, "tire." + ta.e->name + ".camber").front();
    const double vx0 = channelOf(run, "vehicle.cg.vx").front();
    FwdNarrow alpha(0.0);
    alpha.derivatives() = Eigen::Matrix<double, kForwardDirectionsNarrow, 1>::Unit(0);
    const TireForces<FwdNarrow> f = pac2002Forces<FwdNarrow>(*ta.e->tire, FwdNarrow(fz), FwdNarrow(0.0), alpha,
                                                             FwdNarrow(gamma), FwdNarrow(vx0), m.road.mu, ta.e->side);
    const double c = f.fy.derivatives()(0), cm = f.mz.derivatives()(0);
    (front ? bi.front_load : bi.rear_load) += fz;
    (front ? bi.front_cornering_stiffness : bi.rear_cornering_stiffness) += std::abs(c);
    (front ? bi.front_aligning_stiffness : bi.rear_aligning_stiffness) += c > 0 ? -cm : cm;
  }
  if (bi.front_tires.empty() || bi.rear_tires.empty())
    throw InputError(m.file, "/forces", "ISO 4138 needs tires on a front and a rear axle (wheel centres more than 0.5 m apart in x)");
  xf /= static_cast<double>(bi.front_tires.size());
  xr /= static_cast<double>(bi.rear_tires.size());
  const double L = xf - xr, g = 9.81;
  bi.understeer_gradient = (bi.front_load / bi.front_cornering_stiffness - bi.rear_load / bi.rear_cornering_stiffness) / g;
  {
    const double mass = (bi.front_load + bi.rear_load) / g, b = L * bi.front_load / (bi.front_load + bi.rear_load);
    const double a = L - b, Cf = bi.front_cornering_stiffness, Cr = bi.rear_cornering_stiffness;
    const double Mf = bi.front_aligning_stiffness, Mr = bi.rear_aligning_stiffness;
    bi.understeer_gradient_aligning = mass * (Cr * b + Mr - Cf * a + Mf) / (Cf * Cr * L + Cf * Mr - Cr * Mf);
  }

  // The channels of the analysis.
  const size_t n = run.find("t")->values.size();
  SteadyStateChannels c;
  c.t = channelOf(run, "t");
  c.ay = channelOf(run, "vehicle.cg.ay");
  c.yaw_rate = channelOf(run, "vehicle.yaw_rate");
  c.roll = channelOf(run, "vehicle.sprung.roll");
  c.sideslip = channelOf(run, "vehicle.cg.sideslip");
  const auto& vx = channelOf(run, "vehicle.cg.vx");
  const auto& vy = channelOf(run, "vehicle.cg.vy");
  c.speed.resize(n);
  for (size_t k = 0; k < n; ++k) c.speed[k] = std::hypot(vx[k], vy[k]);
  auto axleMean = [&](const std::vector<std::string>& names, auto&& get) {
    std::vector<double> out(n, 0.0);
    for (const std::string& tn : names) {
      const auto& v = get("steer." + tn);
      for (size_t k = 0; k < n; ++k) out[k] += v[k] / static_cast<double>(names.size());
    }
    return out;
  };
  auto runChannel = [&](const std::string& name) -> const std::vector<double>& { return channelOf(run, name); };
  c.steer_front = axleMean(bi.front_tires, runChannel);
  c.steer_rear = axleMean(bi.rear_tires, runChannel);
  const std::string steer_ch = "q." + m.coordName(m.vehicle.steering_coord);
  c.steer_wheel = channelOf(run, steer_ch);
  for (double& s : c.steer_wheel) s *= m.vehicle.steering_ratio;
  try {
    ev.iso4138 = steadyStateMetrics(c, L, man.ay_min, man.ay_max);
  } catch (const std::invalid_argument& e) {
    throw NumericalError(c.t.back(), std::string("ISO 4138 analysis of ") + man.file + ": " + e.what() +
                                         " (/analysis: ay_min, ay_max; /steering: a larger amplitude)");
  }
  ev.has_iso4138 = true;
  const SteadyStateMetrics& k = ev.iso4138;
  ev.objective.name = "understeer";
  ev.objective.unit = "rad/(m/s^2)";
  ev.objective.description = "ISO 4138 understeer gradient d(steering-wheel angle / overall ratio - L/R)/d a_y over " +
                             formatNumber(man.ay_min) + " <= |a_y| <= " + formatNumber(man.ay_max) + " m/s^2";
  ev.objective.value = k.understeer_gradient_sw;
  if (!sens) return;
  const std::vector<size_t> idx = steadyStateWindow(c, man.ay_min, man.ay_max);
  const std::vector<double> y = understeerAngleSw(c, L, k.overall_ratio);
  const size_t kr = overallRatioSample(c);  // the sample that defines the overall ratio
  for (size_t j = 0; j < ev.params.size(); ++j) {
    auto sensChannel = [&](const std::string& name) -> const std::vector<double>& { return sensOf(*sens, j, name); };
    const std::vector<double> dsf = axleMean(bi.front_tires, sensChannel);
    const auto& day = sensOf(*sens, j, "vehicle.cg.ay");
    const auto& dr = sensOf(*sens, j, "vehicle.yaw_rate");
    const auto& dvx = sensOf(*sens, j, "vehicle.cg.vx");
    const auto& dvy = sensOf(*sens, j, "vehicle.cg.vy");
    const auto& dsw = sensOf(*sens, j, steer_ch);
    const double i = k.overall_ratio;
    // i = δ_sw / δ_f at sample kr.
    const double di = (dsw[kr] * m.vehicle.steering_ratio) / c.steer_front[kr] -
                      c.steer_wheel[kr] * dsf[kr] / (c.steer_front[kr] * c.steer_front[kr]);
    std::vector<double> dy(n);
    for (size_t q = 0; q < n; ++q) {
      const double V = c.speed[q], dV = (vx[q] * dvx[q] + vy[q] * dvy[q]) / V;
      dy[q] = dsw[q] * m.vehicle.steering_ratio / i - c.steer_wheel[q] * di / (i * i) -
              L * (dr[q] / V - c.yaw_rate[q] * dV / (V * V));
    }
    ev.objective.gradient[j] = slopeDerivative(c.ay, y, day, dy, idx);
  }
}

}  // namespace

Evaluation evaluateRun(const Model& m, const Maneuver& man, const SimulationResult& run,
                       const SensitivityResult* sens, const ObjectiveOptions& o) {
  Evaluation ev;
  ev.maneuver = man.name;
  ev.params = sens ? sens->params : std::vector<int>{};
  ev.steps = run.stats.steps;
  const size_t np = ev.params.size();
  for (Criterion* c : {&ev.objective, &ev.grip, &ev.contact}) c->gradient.assign(np, 0.0);
  const auto& t = channelOf(run, "t");

  if (man.kind == Maneuver::Kind::StepSteer) {
    ev.objective.name = "handling";
    ev.objective.unit = "m/s";
    ev.objective.description = "psi_h = -integral of a_y dt over the transient [" + formatNumber(man.transient_t0) +
                               ", " + formatNumber(man.transient_t1) + "] s (paper eq. 10)";
    const std::vector<double> w = trapezoid(t, man.transient_t0, man.transient_t1);
    const auto& ay = channelOf(run, "vehicle.ay");
    for (size_t k = 0; k < t.size(); ++k) ev.objective.value -= w[k] * ay[k];
    for (size_t j = 0; j < np; ++j) {
      const auto& day = sensOf(*sens, j, "vehicle.ay");
      for (size_t k = 0; k < t.size(); ++k) ev.objective.gradient[j] -= w[k] * day[k];
    }
    if (m.vehicle.steering_coord >= 0) {
      ev.steer_is_wheel = m.vehicle.steering_ratio > 0;
      std::vector<double> steer = channelOf(run, "q." + m.coordName(m.vehicle.steering_coord));
      if (ev.steer_is_wheel)
        for (double& s : steer) s *= m.vehicle.steering_ratio;
      try {
        ev.iso7401 = stepSteerMetrics(t, steer, channelOf(run, "vehicle.yaw_rate"), channelOf(run, "vehicle.cg.ay"),
                                      channelOf(run, "vehicle.sprung.roll"));
        ev.has_iso7401 = true;
      } catch (const std::invalid_argument&) {
        // A run too short for a steady state, or a response that never settles: no metrics.
      }
    }
  } else if (man.kind == Maneuver::Kind::SteadyState) {
    steadyState(m, man, run, sens, ev);
  } else if (man.kind == Maneuver::Kind::LaneChange) {
    const auto& x = channelOf(run, "vehicle.cg.x");
    const auto& y = channelOf(run, "vehicle.cg.y");
    std::vector<double> steer = channelOf(run, "q." + m.coordName(m.vehicle.steering_coord));
    for (double& s : steer) s *= m.vehicle.steering_ratio;
    ev.iso3888 = laneChangeMetrics(t, x, y, channelOf(run, "vehicle.yaw"), channelOf(run, "vehicle.cg.ay"),
                                   channelOf(run, "vehicle.yaw_rate"), steer, man.path, man.vehicle_width,
                                   man.vehicle_front, man.vehicle_rear);
    ev.has_iso3888 = true;
    ev.objective.name = "path_error";
    ev.objective.unit = "m";
    ev.objective.description = "r.m.s. over the run of the centre of mass's lateral deviation from the ISO 3888-1 "
                               "reference path";
    std::vector<double> e(t.size()), slope(t.size());
    for (size_t k = 0; k < t.size(); ++k) {
      const PathValue<double> r = laneOffset(man.path, x[k]);
      e[k] = y[k] - r.y;
      slope[k] = r.dy;
    }
    ev.objective.value = rmsOver(t, e);
    for (size_t j = 0; j < np; ++j) {
      const auto& dx = sensOf(*sens, j, "vehicle.cg.x");
      const auto& dy = sensOf(*sens, j, "vehicle.cg.y");
      std::vector<double> de(t.size());
      for (size_t k = 0; k < t.size(); ++k) de[k] = dy[k] - slope[k] * dx[k];
      ev.objective.gradient[j] = rmsDerivative(t, e, de);
    }
  } else if (man.comfort.measure != Maneuver::Comfort::Measure::Paper) {
    // ISO 2631-1 at a measuring point: the weighted signal of the point's acceleration, and of its
    // sensitivities through the same (linear) filter.
    const Maneuver::Comfort& cf = man.comfort;
    bool known = false;
    std::string declared;
    for (const MeasuringPoint& p : m.points) {
      known = known || p.name == cf.point;
      declared += (declared.empty() ? "" : ", ") + p.name;
    }
    if (!known)
      throw InputError(man.file, "/comfort/point", "the model " + m.file + " has no measuring point \"" + cf.point +
                                                       "\" (declared: " + (declared.empty() ? "none" : declared) + ")");
    const char* axes[3] = {"x", "y", "z"};
    const iso2631::Weighting wt = cf.axis == 2 ? iso2631::Weighting::Wk : iso2631::Weighting::Wd;
    const std::string ch = "point." + cf.point + ".a" + axes[cf.axis];
    iso2631::Filter filter(wt);
    const std::vector<double> aw = filter.apply(t, channelOf(run, ch));
    const bool vdv = cf.measure == Maneuver::Comfort::Measure::Iso2631Vdv;
    ev.objective.name = "comfort";
    ev.objective.unit = vdv ? "m/s^1.75" : "m/s^2";
    ev.objective.description = std::string(vdv ? "vibration dose value (ISO 2631-1)" : "weighted r.m.s. acceleration (ISO 2631-1)") +
                               " of " + ch + ", weighting " + iso2631::name(wt) + ", over the run";
    ev.objective.value = vdv ? iso2631::vdv(t, aw) : iso2631::rms(t, aw);
    for (size_t j = 0; j < np; ++j) {
      const std::vector<double> daw = filter.apply(t, sensOf(*sens, j, ch));
      ev.objective.gradient[j] = vdv ? iso2631::vdvDerivative(t, aw, daw) : iso2631::rmsDerivative(t, aw, daw);
    }
  } else {
    ev.objective.name = "comfort";
    ev.objective.unit = "m/s^1.5";
    ev.objective.description = "psi_c = sqrt(integral of z'' ^2 dt) over the run, z'' the bodywork vertical "
                               "acceleration (paper eq. 12)";
    const std::vector<double> w = trapezoid(t, t.front(), t.back());
    const auto& az = channelOf(run, "vehicle.az");
    double I = 0;
    for (size_t k = 0; k < t.size(); ++k) I += w[k] * az[k] * az[k];
    ev.objective.value = std::sqrt(I);
    for (size_t j = 0; j < np; ++j) {
      const auto& daz = sensOf(*sens, j, "vehicle.az");
      double s = 0;
      for (size_t k = 0; k < t.size(); ++k) s += w[k] * az[k] * daz[k];
      ev.objective.gradient[j] = ev.objective.value > 0 ? s / ev.objective.value : 0.0;
    }
  }

  // Constraints over every tire and sample.
  std::vector<double> gg, gc;
  std::vector<std::vector<double>> dgg(np), dgc(np);
  for (const ForceElement& e : m.forces) {
    if (e.kind != ForceElement::Kind::Tire) continue;
    const std::string p = "tire." + e.name + ".";
    const auto& u = channelOf(run, p + "grip");
    const auto& fz = channelOf(run, p + "fz");
    const double fn = e.tire->FNOMIN;
    for (size_t k = 0; k < t.size(); ++k) {
      gg.push_back(u[k] - o.grip_limit);
      gc.push_back((o.min_load - fz[k]) / fn);
    }
    for (size_t j = 0; j < np; ++j) {
      const auto& du = sensOf(*sens, j, p + "grip");
      const auto& dfz = sensOf(*sens, j, p + "fz");
      for (size_t k = 0; k < t.size(); ++k) {
        dgg[j].push_back(du[k]);
        dgc[j].push_back(-dfz[k] / fn);
      }
    }
  }
  if (gg.empty()) throw InputError(m.file, "/forces", "the model has no tires: grip and contact constraints need them");
  ev.grip.name = "grip";
  ev.grip.unit = "-";
  ev.grip.description = "KS aggregate over tires and time of (friction utilisation - " + formatNumber(o.grip_limit) +
                        "); feasible when <= 0";
  ev.contact.name = "contact";
  ev.contact.unit = "-";
  ev.contact.description = "KS aggregate over tires and time of (" + formatNumber(o.min_load) +
                           " N - Fz) / FNOMIN; feasible when <= 0";
  aggregate(ev.grip, gg, dgg, o.ks_rho);
  aggregate(ev.contact, gc, dgc, o.ks_rho);
  for (Criterion* c : {&ev.objective, &ev.grip, &ev.contact}) {
    c->gradient_normalised.resize(np);
    for (size_t j = 0; j < np; ++j) {
      const Parameter& p = m.parameters[static_cast<size_t>(ev.params[j])];
      c->gradient_normalised[j] = (p.upper - p.lower) * c->gradient[j];
    }
  }
  ev.wall_seconds = run.wall_seconds;
  return ev;
}

Evaluation evaluateManeuver(const Model& m, const Maneuver& man, const std::vector<int>& params,
                            const ObjectiveOptions& o) {
  const SimulationOptions opt = maneuverOptions(man);
  if (params.empty()) return evaluateRun(m, man, simulate(m, opt), nullptr, o);
  const SensitivityResult s = simulateWithSensitivities(m, opt, params);
  return evaluateRun(m, man, s.simulation, &s, o);
}

}  // namespace camber
