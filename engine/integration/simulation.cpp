#include "engine/integration/simulation.hpp"

#include "engine/core/run_control.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <cstdio>
#include <cstdlib>

#include "engine/core/errors.hpp"
#include "engine/forces/force_elements.hpp"
#include "engine/integration/augmented_lagrangian.hpp"
#include "engine/integration/equilibrium.hpp"
#include "engine/integration/vehicle_channels.hpp"

namespace camber {

void MultibodyOde::predict(double t, const double* y) {
  // Dependent coordinates start Newton from a first-order prediction, which keeps the solution
  // on its assembly branch and needs one or two corrections. The first evaluation at a time
  // predicts off the last accepted state along its rates. Further evaluations at that time (the
  // corrector iterations of the step and the difference quotients of CVODES's Jacobian, half of
  // a run's evaluations) differ from the last solution by a small change of the independent
  // coordinates only: the constraints linearised there, Δz_d = −Φ_d⁻¹ Φ_i Δz_i with Φ_z and the
  // factorisation of that solution, leave an error of the order of |Δz_i|², and the position
  // problem is mostly converged at its first residual. (The chain at one time starts from the
  // accepted state, so it cannot wander onto another branch.)
  const auto& ind = d_.part.indep;
  const auto& dep = d_.part.dep;
  const bool linearise = !dep.empty() && evaluatedAt(t) && d_.lu_dep.rows() == static_cast<Eigen::Index>(dep.size());
  if (linearise) {
    const auto& rows = d_.part.rows;
    const Eigen::Index nr = static_cast<Eigen::Index>(rows.size());
    VecX<double> r = VecX<double>::Zero(nr);
    for (size_t i = 0; i < ind.size(); ++i) {
      const double dz = y[i] - d_.z(ind[i]);
      if (dz != 0.0)
        for (Eigen::Index j = 0; j < nr; ++j) r(j) += d_.phi_z(rows[static_cast<size_t>(j)], ind[i]) * dz;
    }
    d_.lu_dep.solveInPlace(r);
    for (size_t j = 0; j < dep.size(); ++j) d_.z(dep[j]) -= r(static_cast<Eigen::Index>(j));
  } else if (have_zdd_acc_) {
    // Second order when the accepted state's accelerations are known (the corrector's last
    // evaluation at the step's end computed them): one correction instead of two.
    const double dt = t - t_acc_;
    for (int k : dep) d_.z(k) = z_acc_(k) + (zd_acc_(k) + 0.5 * zdd_acc_(k) * dt) * dt;
  } else {
    const double dt = t - t_acc_;
    for (int k : dep) d_.z(k) = z_acc_(k) + zd_acc_(k) * dt;
  }
}

void MultibodyOde::kinematics(double t, const double* y) {
  const auto& ind = d_.part.indep;
  const size_t ni = ind.size();
  predict(t, y);
  for (size_t i = 0; i < ni; ++i) {
    d_.z(ind[i]) = y[i];
    d_.zd(ind[i]) = y[ni + i];
  }
  for (Eigen::Index c = 0; c < d_.xc.size(); ++c) d_.xc(c) = y[2 * ni + static_cast<size_t>(c)];
  solvePosition(d_, t, so_);
  dynamics_last_ = false;
  z_last_ = d_.z;
  dep_last_ = d_.part.dep;
  rows_last_ = d_.part.rows;
  t_last_ = t;
  have_last_ = true;
  solveVelocity(d_);
}

void MultibodyOde::evaluate(double t, const double* y) {
  kinematics(t, y);
  last_y_.assign(y, y + size());
  biasAccelerations(d_);
  computeForces(d_);
  solveDynamics(d_);
  dynamics_last_ = true;
  ++evals_;
}

void MultibodyOde::output(const double* y, double* ydot) const {
  const size_t ni = d_.part.indep.size();
  for (size_t i = 0; i < ni; ++i) {
    ydot[i] = y[ni + i];
    ydot[ni + i] = d_.zdd_i(static_cast<Eigen::Index>(i));
  }
  for (Eigen::Index c = 0; c < d_.xc.size(); ++c) ydot[2 * ni + static_cast<size_t>(c)] = d_.xc_dot(c);
}

void MultibodyOde::rhs(double t, const double* y, double* ydot) {
  evaluate(t, y);
  output(y, ydot);
}

void MultibodyOde::velocityRhs(double t, const double* y, double* ydot) {
  (void)t;
  const auto& ind = d_.part.indep;
  for (size_t i = 0; i < ind.size(); ++i) d_.zd(ind[i]) = y[ind.size() + i];
  dynamics_last_ = false;  // `d` no longer holds the evaluation of last_y_
  solveVelocity(d_);
  biasAccelerations(d_);
  computeForces(d_);
  forceStage(d_);
  ++velocity_evals_;
  output(y, ydot);
}

void MultibodyOde::jacobian(double t, const double* y, double* jac, const JacobianContext& ctx) {
  const int n = size();
  const int ni = static_cast<int>(d_.part.indep.size());
  const size_t nn = static_cast<size_t>(n);
  std::fill(jac, jac + nn * nn, 0.0);
  // Increments as cvLsDenseDQJac: max(√u |y_j|, minInc / w_j), minInc = 1000 |h| u n ‖f‖_wrms.
  const double u = std::numeric_limits<double>::epsilon(), srur = std::sqrt(u);
  double fnorm = 0;
  if (ctx.fy && ctx.ewt) {
    for (size_t i = 0; i < nn; ++i) fnorm += (ctx.fy[i] * ctx.ewt[i]) * (ctx.fy[i] * ctx.ewt[i]);
    fnorm = std::sqrt(fnorm / static_cast<double>(n));
  }
  const double min_inc = fnorm != 0 ? 1000.0 * std::abs(ctx.h) * u * static_cast<double>(n) * fnorm : 1.0;
  auto increment = [&](size_t j) {
    const double w = ctx.ewt ? ctx.ewt[j] : 1.0;
    return std::max(srur * std::abs(y[j]), min_inc / w);
  };
  jac_y_.assign(y, y + n);
  jac_f0_.resize(nn);
  jac_f_.resize(nn);
  // The unperturbed state: positions, Φ_z, Rᵀ, M̂ and its factor for the velocity columns
  // (CVODES has just evaluated f there, for the predicted state: then `d` holds it already).
  if (holdsEvaluation(t, y)) output(y, jac_f0_.data());
  else rhs(t, y, jac_f0_.data());
  auto column = [&](size_t j, double inc) {
    for (size_t i = static_cast<size_t>(ni); i < nn; ++i) jac[j * nn + i] = (jac_f_[i] - jac_f0_[i]) / inc;
  };
  for (int i = 0; i < ni; ++i) jac[static_cast<size_t>(ni + i) * nn + static_cast<size_t>(i)] = 1.0;  // ∂ż_i/∂ż_i
  for (int c = 0; c < ni; ++c) {
    const size_t j = static_cast<size_t>(ni + c);
    const double inc = increment(j);
    jac_y_[j] = y[j] + inc;
    velocityRhs(t, jac_y_.data(), jac_f_.data());
    jac_y_[j] = y[j];
    column(j, (y[j] + inc) - y[j]);
  }
  // Coordinates, then controller states: full evaluations.
  auto full_column = [&](size_t j) {
    const double inc = increment(j);
    jac_y_[j] = y[j] + inc;
    rhs(t, jac_y_.data(), jac_f_.data());
    jac_y_[j] = y[j];
    column(j, (y[j] + inc) - y[j]);
  };
  for (size_t j = 0; j < static_cast<size_t>(ni); ++j) full_column(j);
  for (size_t j = static_cast<size_t>(2 * ni); j < nn; ++j) full_column(j);
}

bool MultibodyOde::holdsEvaluation(double t, const double* y) const {
  return dynamics_last_ && evaluatedAt(t) && last_y_.size() == static_cast<size_t>(size()) &&
         std::equal(last_y_.begin(), last_y_.end(), y);
}

bool MultibodyOde::evaluatedAt(double t) const {
  return have_last_ && t == t_last_ && d_.part.dep == dep_last_ && d_.part.rows == rows_last_ && d_.z == z_last_;
}

void MultibodyOde::accept() {
  z_acc_ = d_.z;
  zd_acc_ = d_.zd;
  t_acc_ = d_.t;
  have_zdd_acc_ = dynamics_last_ && evaluatedAt(d_.t);
  if (have_zdd_acc_) zdd_acc_ = d_.zdd;
  have_last_ = false;  // a new step (or a restart on a new partition) predicts off this state
}

MultibodyOde::BranchCheck MultibodyOde::branchCheck() const {
  BranchCheck worst;
  const double h = d_.t - t_acc_;
  for (int k : d_.part.dep) {
    const double r = std::abs(d_.z(k) - z_acc_(k) - zd_acc_(k) * h - 0.5 * (d_.zd(k) - zd_acc_(k)) * h);
    const double motion = (std::abs(zd_acc_(k)) + std::abs(d_.zd(k))) * std::abs(h);
    if (r > motion && r > worst.remainder) worst = {k, r, motion};
  }
  return worst;
}

std::vector<double> angleErrorCaps(const Model& m, const std::vector<int>& coords, int n_controller) {
  const double none = std::numeric_limits<double>::infinity();
  std::vector<double> caps(2 * coords.size() + static_cast<size_t>(n_controller), none);
  for (size_t i = 0; i < coords.size(); ++i)
    if (m.nodes[static_cast<size_t>(coords[i])].kind == Node::Kind::Revolute) caps[i] = 1.0;
  return caps;
}

void MultibodyOde::errorScaleCaps(std::vector<double>& caps) const {
  caps = angleErrorCaps(*d_.model, d_.part.indep, static_cast<int>(d_.xc.size()));
}

void MultibodyOde::stateVector(std::vector<double>& y) const {
  const auto& ind = d_.part.indep;
  y.resize(2 * ind.size() + static_cast<size_t>(d_.xc.size()));
  for (size_t i = 0; i < ind.size(); ++i) {
    y[i] = d_.z(ind[i]);
    y[ind.size() + i] = d_.zd(ind[i]);
  }
  for (Eigen::Index c = 0; c < d_.xc.size(); ++c) y[2 * ind.size() + static_cast<size_t>(c)] = d_.xc(c);
}

const Channel* SimulationResult::find(const std::string& name) const {
  for (const Channel& c : channels)
    if (c.name == name) return &c;
  return nullptr;
}

ChannelRecorder::ChannelRecorder(const Model& m, size_t samples) : m_(&m), samples_(samples) {}


// Every channel in a fixed order: add(name, unit, value) with `name` a callable that builds the
// name. The first sample of a run takes the names; the others only the values, so that a sample
// costs no string building or allocation (it was 9 % of a coach run's instructions).
template <class Add>
void ChannelRecorder::visit(const Data<double>& d, Add&& add) const {
  const Model& m = *m_;
  auto unit = [&](int k, bool rate) {
    const bool rot = m.nodes[static_cast<size_t>(k)].kind == Node::Kind::Revolute;
    return rot ? (rate ? "rad/s" : "rad") : (rate ? "m/s" : "m");
  };
  add([] { return std::string("t"); }, "s", d.t);
  for (int k = 0; k < m.nq(); ++k) add([&] { return "q." + m.coordName(k); }, unit(k, false), d.z(k));
  for (int k = 0; k < m.nq(); ++k) add([&] { return "qd." + m.coordName(k); }, unit(k, true), d.zd(k));
  const char* ax[3] = {"x", "y", "z"};
  for (size_t b = 0; b < m.bodies.size(); ++b)
    for (int i = 0; i < 3; ++i) add([&] { return "pos." + m.bodies[b].name + "." + ax[i]; }, "m", d.c[b](i));
  for (size_t e = 0; e < m.forces.size(); ++e) {
    const ForceElement& fe = m.forces[e];
    if (fe.kind == ForceElement::Kind::Tire) {
      const TireReport<double>& t = d.tires[e];
      auto tire = [&](const char* what) { return [&fe, what] { return "tire." + fe.name + "." + what; }; };
      add(tire("fx"), "N", t.fx); add(tire("fy"), "N", t.fy); add(tire("fz"), "N", t.fz);
      add(tire("mz"), "N m", t.mz); add(tire("slip"), "-", t.kappa); add(tire("alpha"), "rad", t.alpha);
      add(tire("camber"), "rad", t.gamma); add(tire("grip"), "-", tireGrip(m, e, t));
      continue;
    }
    elementChannels(d, e, add);
  }
  // Total linear and angular momentum (about the ground origin), ground axes.
  Vec6<double> H = Vec6<double>::Zero();
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const int n = m.bodies[b].node;
    if (n >= 0) H += bodyInertia(d.mass[b], d.c[b], d.J[b]) * d.Z[static_cast<size_t>(n)];
  }
  for (int i = 0; i < 3; ++i) add([&] { return std::string("momentum.linear.") + ax[i]; }, "kg m/s", H(i));
  for (int i = 0; i < 3; ++i) add([&] { return std::string("momentum.angular.") + ax[i]; }, "kg m²/s", H(3 + i));
  if (m.vehicle.present) {
    // (Shared with the sensitivity channels, which pass names as strings: a few per sample.)
    auto named = [&](const std::string& name, const char* u, double v) { add([&] { return name; }, u, v); };
    vehicleChannels(m, d, named);
  }
  pointChannels(m, d, add);
  const double T = kineticEnergy(d), V = potentialEnergy(d);
  add([] { return std::string("energy.kinetic"); }, "J", T);
  add([] { return std::string("energy.potential"); }, "J", V);
  add([] { return std::string("energy.total"); }, "J", T + V);
  double res = 0;
  for (Eigen::Index i = 0; i < d.phi.size(); ++i) res += d.phi(i) * d.phi(i);
  add([] { return std::string("residual.position"); }, "m", std::sqrt(res));
}

void ChannelRecorder::record(const Data<double>& d, std::vector<Channel>& out) const {
  const bool first = out.empty();
  std::vector<Channel> named;
  vals_.clear();
  visit(d, [&](auto&& name, const char* unit, double v) {
    if (first) {
      named.push_back(Channel{name(), unit, {}});
      named.back().values.reserve(samples_);
    }
    vals_.push_back(v);
  });
  const std::vector<Channel>& names = first ? named : out;
  if (vals_.size() != names.size()) throw std::logic_error("ChannelRecorder: the channel list changed during a run");
  // A NaN or an infinity anywhere in the state, a force or an output ends the run (exit 3 from
  // the command line) with the time and the first quantity that went non-finite.
  for (size_t i = 0; i < vals_.size(); ++i)
    if (!std::isfinite(vals_[i]))
      throw NumericalError(d.t, "output channel " + names[i].name + " is " + (std::isnan(vals_[i]) ? "NaN" : "infinite") +
                                    " (the state, a force or a derived quantity went non-finite)");
  if (first) out = std::move(named);
  for (size_t i = 0; i < vals_.size(); ++i) out[i].values.push_back(vals_[i]);
}

// Tire contact lost or regained since the last output: an event with the time.
void noteContactChanges(const Model& m, const Data<double>& d, std::vector<char>& state,
                        std::vector<std::string>& events) {
  for (size_t e = 0; e < m.forces.size(); ++e) {
    if (m.forces[e].kind != ForceElement::Kind::Tire) continue;
    const char now = d.tires[e].contact ? 1 : 0;
    if (now != state[e])
      events.push_back("t = " + formatNumber(d.t) + " s: tire " + m.forces[e].name +
                       (now ? " regained contact" : " lost contact with the road (lift-off)"));
    state[e] = now;
  }
}

SimulationResult simulate(const Model& m, const SimulationOptions& opt) { return simulate(m, opt, nullptr); }

double outputSamples(const SimulationOptions& opt) { return (opt.t_end - opt.t_start) / opt.dt_out + 2; }

namespace {
// Counters of one integrator run added to a total (CVODES restarts its counters at a re-initialisation).
void addStats(IntegratorStats& a, const IntegratorStats& b) {
  a.steps += b.steps;
  a.rhs_evals += b.rhs_evals;
  a.jac_evals += b.jac_evals;
  a.newton_iters += b.newton_iters;
  a.newton_fails += b.newton_fails;
  a.error_test_fails += b.error_test_fails;
  a.sens_rhs_evals += b.sens_rhs_evals;
  a.sens_newton_iters += b.sens_newton_iters;
  a.sens_error_test_fails += b.sens_error_test_fails;
}
}  // namespace

SimulationResult simulate(const Model& m, const SimulationOptions& opt, SimulationHooks* hooks) {
  if (!(opt.t_end > opt.t_start)) throw InputError("", "--t-end", "end time must be after the start time");
  if (!(opt.dt_out > 0)) throw InputError("", "--dt-out", "output interval must be positive [s]");
  // The number of samples is known before the run: refuse what cannot be held (and what a
  // float-to-integer conversion could not even count).
  const double samples = outputSamples(opt);
  if (!(samples <= opt.max_samples))
    throw InputError("", "--dt-out", "the run would record " + formatNumber(samples) + " samples per channel ((t_end - t_start) / dt_out); at most " +
                                         formatNumber(opt.max_samples) + " (--max-samples) are allowed: use a larger output interval");
  const auto wall0 = std::chrono::steady_clock::now();
  SimulationResult res;
  Data<double> d(m);
  res.info = assemble(d, opt.t_start, opt.solver);
  if (opt.start_in_equilibrium) {
    EquilibriumOptions eo;
    eo.speed = opt.equilibrium_speed;
    res.equilibrium_iterations = solveEquilibrium(d, eo).iterations;
  }
  std::unique_ptr<MultibodyOde> ode_ptr =
      hooks ? hooks->makeOde(d, opt.solver) : std::make_unique<MultibodyOde>(d, opt.solver);
  MultibodyOde& ode = *ode_ptr;
  ode.setStructuredJacobian(opt.structured_jacobian);
  ChannelRecorder rec(m, static_cast<size_t>(samples));
  // Initial output (positions and velocities consistent after assembly).
  ode.evaluate(opt.t_start, [&] { std::vector<double> y; ode.stateVector(y); return y; }().data());
  rec.record(d, res.channels);
  std::vector<char> contact(m.forces.size(), 1);
  noteContactChanges(m, d, contact, res.events);
  double ref_rcond = d.part.rcond;
  // The partition quality at assembly: the scale of "near a singular position" below.
  const double rc0 = std::max(d.part.rcond, 1e-300);

  std::vector<double> y, yout(static_cast<size_t>(ode.size()));
  ode.stateVector(y);
  auto cv = std::make_unique<CvodesIntegrator>(ode, opt.integrator);
  cv->init(opt.t_start, y.data(), opt.t_end);
  if (hooks) {
    hooks->started(*cv, d, ode);
    hooks->output(opt.t_start, *cv, d, ode);
  }
  // While the mechanism passes a singular position (no partition has a regular dependent block):
  // the augmented Lagrangian formulation in all coordinates and its own integrator.
  std::unique_ptr<AugmentedLagrangianOde> al;
  std::unique_ptr<CvodesIntegrator> cv_al;
  IntegratorStats done;  // of the integrators (or integrator runs before a re-initialisation) finished
  auto finish = [&](const CvodesIntegrator& c) { addStats(done, c.stats()); };
  double singular_entered = 0;
  long al_evaluations = 0;
  long out_index = 1;
  const long n_out = static_cast<long>(std::floor((opt.t_end - opt.t_start) / opt.dt_out + 1e-9));
  auto out_time = [&](long i) { return std::min(opt.t_end, opt.t_start + static_cast<double>(i) * opt.dt_out); };
  auto evaluateOutput = [&](double to) {
    if (al) {
      std::vector<double> ya(static_cast<size_t>(al->size()));
      cv_al->interpolate(to, ya.data());
      al->evaluateProjected(to, ya.data());  // the sample on the constraints
    } else {
      cv->interpolate(to, yout.data());
      ode.evaluate(to, yout.data());
    }
  };
  // A conservative mechanism (no force elements, drivers or controllers) keeps its energy; a jump
  // of it between two samples far beyond what the tolerance allows means the motion left its
  // assembly branch (at a singular position) or the integration broke down: a numerical failure,
  // never a result.
  const bool conservative = m.forces.empty() && m.drivers.empty() && d.xc.size() == 0;
  // The energy scale starts at the work gravity does on each body turning about its joint,
  // Σ m |g| |c - joint point| (reference configuration): a mechanism released at rest with E = 0
  // (A01) has a scale from its first sample, not the kinetic energy of one output interval.
  double energy_scale = 0;
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const int j = m.bodies[b].joint;
    const Eigen::Vector3d pivot = j >= 0 ? m.joints[static_cast<size_t>(j)].point : Eigen::Vector3d::Zero();
    energy_scale += d.mass[b] * d.gravity.norm() * (d.com_local[b] - pivot).norm();
  }
  auto checkEnergy = [&]() {
    if (!conservative) return;
    const Channel* E = res.find("energy.total");
    const Channel* T = res.find("energy.kinetic");
    const size_t n = E->values.size();
    energy_scale = std::max({energy_scale, std::abs(E->values.back()), T->values.back()});
    if (n < 2) return;
    const double jump = std::abs(E->values[n - 1] - E->values[n - 2]);
    const double band = std::max(opt.energy_jump_factor * opt.integrator.rtol, opt.energy_jump_floor) * energy_scale;
    if (jump > band)
      throw NumericalError(res.channels[0].values.back(),
                           "the total energy of this conservative mechanism (no force elements, drivers or controllers) "
                           "jumped by " + formatNumber(jump) + " J since the previous sample, more than " +
                           "max(" + formatNumber(opt.energy_jump_factor) + " x rtol, " + formatNumber(opt.energy_jump_floor) + ") x " +
                           formatNumber(energy_scale) + " J = " +
                           formatNumber(band) + " J: the motion is not to be trusted (it may have left its assembly "
                           "branch at a singular position); a finer --rtol or a --max-step may pass");
  };
  // The partitioned formulation re-started at t on partition np (positions and rates re-solved).
  auto restartOn = [&](const Partition& np, double t) {
    d.part = np;
    solvePosition(d, t, opt.solver);
    solveVelocity(d);
    ode.accept();
    ode.stateVector(y);
    finish(*cv);
    cv->reinit(t, y.data());
  };
  double q_prev = -1;
  int collapsed = 0;
  while (true) {
    pollCancel();  // a front end's Cancel (engine/core/run_control.hpp): a step is milliseconds
    CvodesIntegrator& active = al ? *cv_al : *cv;
    const double t = active.step();
    if (progressWanted())
      reportProgress((t - opt.t_start) / (opt.t_end - opt.t_start),
                     "t = " + formatNumber(std::min(t, opt.t_end)) + " s of " + formatNumber(opt.t_end) + " s");
    // Guard against a collapsed step size (CVODES keeps stepping in place near a configuration
    // where the equations are singular to working precision).
    const double h = active.stats().last_step;
    collapsed = h < 1e-12 * std::max(1.0, std::abs(t)) ? collapsed + 1 : 0;
    if (collapsed > 200)
      throw NumericalError(t, "integrator step size collapsed to " + formatNumber(h) +
                                  " s; the reciprocal condition number of the dependent constraint block is " +
                                  formatNumber(al ? 0.0 : partitionQuality(d)) +
                                  " (a singular configuration of the mechanism, or tolerances finer than "
                                  "its equations can be evaluated there: loosen --rtol)");
    // Accept the step on the partitioned formulation, before the outputs change `d`: predictor
    // base for the dependent coordinates, branch check, partition quality. The corrector's last
    // evaluation was at t, at a state within the corrector's tolerance of the accepted one: a
    // good enough base, and a position solve saved.
    double q_now = -1;
    auto atStepEnd = [&] {
      if (!ode.evaluatedAt(t)) {
        cv->interpolate(t, yout.data());
        ode.kinematics(t, yout.data());
      }
    };
    if (!al) {
      atStepEnd();
      if (const MultibodyOde::BranchCheck b = ode.branchCheck(); b.coord >= 0 && b.remainder > opt.branch_jump_limit)
        throw NumericalError(t, "the position problem converged " + formatNumber(b.remainder) + " " +
                                    (m.nodes[static_cast<size_t>(b.coord)].kind == Node::Kind::Revolute ? "rad" : "m") +
                                    " away from the motion of the last step on coordinate " + m.coordName(b.coord) +
                                    " (more than " + formatNumber(opt.branch_jump_limit) + " and more than it moved in the step, " +
                                    formatNumber(b.motion) +
                                    "): the mechanism changed its assembly branch; a --max-step or a finer --rtol may pass");
      ode.accept();
      if (!d.part.rows.empty()) q_now = partitionQuality(d);
    }
    // Outputs inside the step just taken, by dense interpolation.
    while (out_index <= n_out && out_time(out_index) <= t + 1e-12) {
      evaluateOutput(out_time(out_index));
      rec.record(d, res.channels);
      checkEnergy();
      noteContactChanges(m, d, contact, res.events);
      if (hooks) hooks->output(out_time(out_index), *cv, d, ode);
      ++out_index;
    }
    if (t >= opt.t_end - 1e-12) {
      // A final output at t_end when dt_out does not divide the interval.
      if (std::abs(res.channels[0].values.back() - opt.t_end) > 1e-9) {
        evaluateOutput(opt.t_end);
        rec.record(d, res.channels);
        checkEnergy();
        if (hooks) hooks->output(opt.t_end, *cv, d, ode);
      }
      break;
    }
    if (al) {
      // Passing a singular position: back to the partitioned (Maggi) formulation as soon as a
      // partition is well away from singular again.
      std::vector<double> ya(static_cast<size_t>(al->size()));
      cv_al->interpolate(t, ya.data());
      al->project(t, ya.data());  // the partition is chosen on the projected configuration
      const int rank = static_cast<int>(d.part.rows.size());
      const Partition np = choosePartition(m, d.phi_z, rank);
      if (np.rcond >= opt.singular_exit_ratio * rc0) {
        restartOn(np, t);
        finish(*cv_al);
        al_evaluations += al->evaluations();
        cv_al.reset();
        al.reset();
        ref_rcond = np.rcond;
        q_prev = -1;
        res.singular_seconds += t - singular_entered;
      }
      continue;
    }
    if (!d.part.rows.empty()) {
      const double q = q_now;
      // The quality one step ahead, extrapolated linearly: a step must not jump over a singular
      // position on the partitioned formulation. (Sensitivity runs keep to re-partitions: their
      // equations are those of the partitioned formulation.)
      const double q_next = q_prev >= 0 ? q + (q - q_prev) : q;
      q_prev = q;
      const bool singular_ahead = !hooks && std::min(q, q_next) < opt.singular_enter_ratio * rc0;
      if (q < opt.repartition_ratio * ref_rcond || singular_ahead) {
        atStepEnd();  // `d` at the step's end again (the outputs moved it)
        Partition np = choosePartition(m, d.phi_z, static_cast<int>(d.part.rows.size()));
        const bool regular = hooks || np.rcond >= opt.singular_enter_ratio * rc0;
        if (np.rcond > 2.0 * q && regular && (np.dep != d.part.dep || np.rows != d.part.rows)) {
          if (hooks) hooks->aboutToRepartition(t, *cv, d, ode);
          restartOn(np, t);
          if (hooks) hooks->repartitioned(t, *cv, d, ode);
          ++res.repartitions;
          ref_rcond = np.rcond;
          q_prev = -1;
        } else if (singular_ahead) {
          // No partition is regular here: a singular position of the mechanism is ahead.
          al = std::make_unique<AugmentedLagrangianOde>(d);
          std::vector<double> ya;
          al->stateVector(ya);
          cv_al = std::make_unique<CvodesIntegrator>(*al, opt.integrator);
          cv_al->init(t, ya.data(), opt.t_end);
          ++res.singular_passes;
          singular_entered = t;
        } else {
          ref_rcond = np.rcond;
        }
      }
    }
  }
  if (al) res.singular_seconds += opt.t_end - singular_entered;
  finish(*cv);
  if (cv_al) finish(*cv_al);
  for (double r : res.find("residual.position")->values) res.max_position_residual = std::max(res.max_position_residual, r);
  res.stats = done;
  res.stats.reinits = cv->stats().reinits;
  res.stats.last_step = cv->stats().last_step;
  res.stats.exact_jacobian = cv->stats().exact_jacobian;
  res.rhs_evaluations = ode.evaluations() + (al ? al->evaluations() : 0) + al_evaluations;
  res.velocity_evaluations = ode.velocityEvaluations();
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace camber
