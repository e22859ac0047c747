#include "engine/optimization/objectives.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/core/errors.hpp"
#include "engine/optimization/iso2631.hpp"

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
