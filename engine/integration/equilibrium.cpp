#include "engine/integration/equilibrium.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "engine/core/errors.hpp"
#include "engine/forces/force_elements.hpp"

namespace camber {
namespace {

struct Layout {
  std::vector<int> pos, spin, eq;  // coordinates: position unknowns, spin-rate unknowns, equations
  int forward = -1;                // cyclic coordinate whose rate is the forward speed
  Eigen::Index size() const;
  Eigen::Index nc = 0;
};
Eigen::Index Layout::size() const {
  return static_cast<Eigen::Index>(pos.size() + spin.size()) + (forward >= 0 ? 1 : 0) + nc;
}

bool contains(const std::vector<int>& v, int k) { return std::find(v.begin(), v.end(), k) != v.end(); }

// Unknowns and equations by coordinate (see equilibrium.hpp).
Layout makeLayout(const Data<double>& d) {
  const Model& m = *d.model;
  const VehicleInfo& vi = m.vehicle;
  Layout L;
  L.nc = d.xc.size();
  for (int k : vi.cyclic)
    if (!contains(d.part.indep, k))
      throw InputError(m.file, "/vehicle/cyclic", "coordinate " + m.coordName(k) +
                                                      " is not an independent coordinate (it takes part in a loop)");
  L.forward = vi.cyclic.empty() ? -1 : vi.cyclic.front();
  for (int k : d.part.indep) {
    if (!contains(vi.cyclic, k)) L.pos.push_back(k);
    if (contains(vi.spin, k)) L.spin.push_back(k);
    // Lateral position and yaw (the other non-spin cyclic coordinates) stay free.
    const bool free_cyclic = contains(vi.cyclic, k) && !contains(vi.spin, k) && k != L.forward;
    if (!free_cyclic) L.eq.push_back(k);
  }
  return L;
}

// The equilibrium equations r(u) = 0 (components of ẏ) as a function of the unknowns u.
class Equations {
 public:
  Equations(Data<double>& d, const Layout& L) : d_(d), L_(L), ode_(d, SolverOptions{}) {}

  VecX<double> pack() const {
    VecX<double> u(L_.size());
    Eigen::Index i = 0;
    for (int k : L_.pos) u(i++) = d_.z(k);
    for (int k : L_.spin) u(i++) = d_.zd(k);
    if (L_.forward >= 0) u(i++) = d_.zd(L_.forward);
    for (Eigen::Index c = 0; c < L_.nc; ++c) u(i++) = d_.xc(c);
    return u;
  }

  // Sets the state to u and evaluates the equations of motion there (the workspace keeps that
  // state). Throws NumericalError when the position problem fails at u.
  VecX<double> residual(const VecX<double>& u) {
    Eigen::Index i = 0;
    for (int k : L_.pos) d_.z(k) = u(i++);
    for (int k : L_.spin) d_.zd(k) = u(i++);
    if (L_.forward >= 0) d_.zd(L_.forward) = u(i++);
    for (Eigen::Index c = 0; c < L_.nc; ++c) d_.xc(c) = u(i++);
    ode_.stateVector(y_);
    ode_.evaluate(0.0, y_.data());
    ode_.accept();
    VecX<double> r(static_cast<Eigen::Index>(L_.eq.size()) + L_.nc);
    Eigen::Index j = 0;
    for (int k : L_.eq) r(j++) = d_.zdd(k);
    for (Eigen::Index c = 0; c < L_.nc; ++c) r(j++) = d_.xc_dot(c);
    ++evaluations;
    return r;
  }

  // The whole workspace state (dependent coordinates too), to start again from it.
  struct State {
    VecX<double> z, zd, xc;
  };
  State state() const { return State{d_.z, d_.zd, d_.xc}; }
  void restart(const State& st) {
    d_.z = st.z;
    d_.zd = st.zd;
    d_.xc = st.xc;
    ode_.accept();
  }

  // Jacobian by central differences of the residual.
  MatX<double> jacobian(const VecX<double>& u) {
    const Eigen::Index nu = u.size();
    MatX<double> J(nu, nu);
    for (Eigen::Index c = 0; c < nu; ++c) {
      const double h = 1e-6 * std::max(1.0, std::abs(u(c)));
      VecX<double> up = u, um = u;
      up(c) += h;
      um(c) -= h;
      J.col(c) = (residual(up) - residual(um)) / (2 * h);
    }
    return J;
  }

  long evaluations = 0;

 private:
  Data<double>& d_;
  const Layout& L_;
  MultibodyOde ode_;
  std::vector<double> y_;
};

// Largest magnitude; NaN when any entry is NaN (Eigen's maxCoeff would skip it and let a
// non-finite residual pass the convergence test).
double maxAbs(const VecX<double>& v) {
  if (!v.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  return v.size() ? v.cwiseAbs().maxCoeff() : 0.0;
}

// Three significant digits (for explanations; formatNumber gives six).
std::string short3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// A limit point of the load path (continuation below): the state there and the collapse mode.
struct LimitPoint {
  double lambda = 0;
  VecX<double> u, mode;  // unknowns at the limit point; null vector of ∂r/∂u there (unscaled)
};

// Why a limit point is one, in the model's terms: the spring elements that move most in the
// collapse mode (their length, relaxed length and force at the limit point) and the unknowns
// that do; second, what would help (empty when nothing obvious).
std::pair<std::string, std::string> describeLimitPoint(Data<double>& d, Equations& eq, const LimitPoint& lp,
                               const std::vector<std::string>& unknowns, Eigen::Index positions) {
  const Model& m = *d.model;
  std::vector<size_t> springs;
  for (size_t k = 0; k < m.forces.size(); ++k)
    if (m.forces[k].kind == ForceElement::Kind::PointSpringDamper && d.val(m.forces[k].stiffness) != 0.0)
      springs.push_back(k);
  // The mode normalised on the position unknowns (largest 1 m or rad); rates and controller
  // states follow the positions but are not part of the collapse.
  const Eigen::Index np = std::min<Eigen::Index>(positions, lp.mode.size());
  const double scale = std::max(np > 0 ? maxAbs(lp.mode.head(np)) : maxAbs(lp.mode), 1e-300);
  const VecX<double> mode = lp.mode / scale;
  const double eps = 1e-5;
  std::vector<double> L0, L1, F0;
  try {
    eq.residual(lp.u + eps * mode);
    for (size_t k : springs) L1.push_back(elementState(d, k).length);
  } catch (const NumericalError&) {
    L1.clear();
  }
  eq.residual(lp.u);  // leaves the workspace at the limit point
  for (size_t k : springs) {
    L0.push_back(elementState(d, k).length);
    F0.push_back(elementState(d, k).force);
  }
  std::string what, advice;
  double most = 0;
  if (L1.size() == springs.size())
    for (size_t i = 0; i < springs.size(); ++i) most = std::max(most, std::abs(L1[i] - L0[i]));
  if (most > 0) {
    std::vector<std::string> names;
    double len = 0, free = 0, force = 0;
    int n = 0;
    for (size_t i = 0; i < springs.size(); ++i) {
      if (std::abs(L1[i] - L0[i]) < 0.5 * most) continue;
      names.push_back(m.forces[springs[i]].name);
      len += L0[i];
      free += d.val(m.forces[springs[i]].free_length);
      force += F0[i];
      ++n;
    }
    len /= n;
    free /= n;
    force /= n;
    std::string list;
    for (size_t i = 0; i < names.size(); ++i) list += (i ? (i + 1 == names.size() ? " and " : ", ") : "") + names[i];
    what = list + (names.size() > 1 ? " are" : " is") + (force < 0 ? " compressed to " : " extended to ") +
           short3(len) + " m (relaxed length " + short3(free) + " m) under " +
           short3(std::abs(force) / 1000.0) + " kN" +
           (force < 0 ? ", and compressing" : ", and extending") + std::string(names.size() > 1 ? " them" : " it") +
           " further loses more leverage than it adds spring force";
    if (force < 0) advice = ": longer relaxed lengths or stiffer springs would carry the load";
  }
  // The unknowns that move most in the collapse mode.
  std::vector<Eigen::Index> idx(static_cast<size_t>(np));
  for (Eigen::Index i = 0; i < np; ++i) idx[static_cast<size_t>(i)] = i;
  std::sort(idx.begin(), idx.end(), [&](Eigen::Index a, Eigen::Index b) { return std::abs(mode(a)) > std::abs(mode(b)); });
  std::string coords;
  for (size_t i = 0; i < std::min<size_t>(3, idx.size()); ++i) {
    if (std::abs(mode(idx[i])) < 0.1) break;
    coords += (i ? ", " : "") + unknowns[static_cast<size_t>(idx[i])];
  }
  if (what.empty()) what = "no spring element moves in the collapse mode";
  return {what + " (collapse mode mainly " + coords + ")", advice};
}

}  // namespace

EquilibriumLayout equilibriumLayout(const Data<double>& d) {
  const Layout L = makeLayout(d);
  const auto& ind = d.part.indep;
  const int ni = static_cast<int>(ind.size());
  auto at = [&](int k) { return static_cast<int>(std::find(ind.begin(), ind.end(), k) - ind.begin()); };
  EquilibriumLayout out;
  for (int k : L.pos) out.unknowns.push_back(at(k));
  for (int k : L.spin) out.unknowns.push_back(ni + at(k));
  if (L.forward >= 0) out.unknowns.push_back(ni + at(L.forward));
  for (Eigen::Index c = 0; c < L.nc; ++c) out.unknowns.push_back(2 * ni + static_cast<int>(c));
  for (int k : L.eq) out.equations.push_back(ni + at(k));
  for (Eigen::Index c = 0; c < L.nc; ++c) out.equations.push_back(2 * ni + static_cast<int>(c));
  return out;
}

EquilibriumReport solveEquilibrium(Data<double>& d, const EquilibriumOptions& o) {
  const Model& m = *d.model;
  const Layout L = makeLayout(d);
  const Eigen::Index nu = L.size();
  const Eigen::Index ne = static_cast<Eigen::Index>(L.eq.size()) + L.nc;
  if (nu != ne)
    throw InputError(m.file, "/vehicle", "equilibrium is ill-posed: " + std::to_string(nu) + " unknowns for " +
                                             std::to_string(ne) + " equations (check the cyclic and spin lists)");

  // Initial rates: forward speed (a speed controller's target when there is one: the steady
  // state must have zero speed error), wheel spins rolling at that speed, everything else at rest.
  double speed = o.speed;
  if (!m.controllers.empty()) speed = d.val(m.controllers.front().target);
  for (int k : d.part.indep) d.zd(k) = 0;
  if (L.forward >= 0) d.zd(L.forward) = speed;
  for (Eigen::Index c = 0; c < L.nc; ++c) d.xc(c) = 0;
  for (int k : L.spin) {
    double R = 0.5;
    for (const ForceElement& e : m.forces)
      if (e.kind == ForceElement::Kind::Tire && m.bodies[static_cast<size_t>(e.body_a)].node == k)
        R = e.tire->UNLOADED_RADIUS * 0.97;
    // Spin axis +y (left): rolling forward is a positive rotation about it (ω × r_contact = -v).
    const Eigen::Vector3d axis = m.nodes[static_cast<size_t>(k)].axis;
    d.zd(k) = speed / R * (axis.y() >= 0 ? 1.0 : -1.0);
  }
  Equations eq(d, L);
  EquilibriumReport rep;
  for (int k : L.pos) rep.unknowns.push_back("q." + m.coordName(k));
  for (int k : L.spin) rep.unknowns.push_back("qd." + m.coordName(k));
  if (L.forward >= 0) rep.unknowns.push_back("qd." + m.coordName(L.forward));
  for (const auto& c : m.controllers) rep.unknowns.push_back("controller." + c.name + ".integral");

  // Scale of the unknowns for step limits and the arclength: positions in m or rad as they are,
  // rates and controller states relative to their initial size.
  const VecX<double> u0 = eq.pack();
  const Equations::State start = eq.state();
  VecX<double> s = VecX<double>::Ones(nu);
  for (Eigen::Index i = static_cast<Eigen::Index>(L.pos.size()); i < nu; ++i) s(i) = std::max(1.0, std::abs(u0(i)));
  auto scaledMax = [&](const VecX<double>& du) { return maxAbs(du.cwiseQuotient(s)); };
  const std::string at_speed = "static equilibrium at " + formatNumber(speed) + " m/s";

  // 1. Newton from the initial guess, full steps only, as long as it behaves: each step within
  //    the trust radius and decreasing ‖r‖₂. Near the reference design it converges in a few
  //    iterations; otherwise the continuation below starts afresh from the initial guess.
  VecX<double> u = u0;
  const VecX<double> r0 = eq.residual(u0);
  if (!r0.allFinite() || !u0.allFinite())
    throw NumericalError(0.0, at_speed + ": the equilibrium equations are not finite (NaN or infinite) at the initial "
                                         "guess: a speed or parameter far outside what the model can represent");
  VecX<double> r = r0;
  bool newton_ok = false;
  for (rep.iterations = 0; rep.iterations < o.max_iterations; ++rep.iterations) {
    rep.residual = maxAbs(r);
    if (rep.residual <= o.tolerance) {
      newton_ok = true;
      break;
    }
    VecX<double> du;
    try {
      du = eq.jacobian(u).fullPivLu().solve(-r);
    } catch (const NumericalError&) {
      break;
    }
    if (!du.allFinite() || scaledMax(du) > o.trust_radius) break;
    VecX<double> rn;
    try {
      rn = eq.residual(u + du);
    } catch (const NumericalError&) {
      break;
    }
    if (!(rn.norm() < r.norm())) break;
    u = u + du;
    r = eq.residual(u);
  }
  if (newton_ok) return rep;
  eq.restart(start);

  // 2. Continuation on the load path H(u, λ) = r(u) - (1 - λ) r(u0) = 0 from (u0, 0) to λ = 1
  //    (the imbalance of the initial guess removed gradually), by pseudo-arclength in the
  //    scaled unknowns w = u / s: predictor along the tangent, chord-Newton corrector on the
  //    arclength hyperplane. The path stops at λ = 1 (then Newton on r = 0), or at a limit
  //    point, where dλ/ds changes sign: the static stiffness along the path vanishes and no
  //    equilibrium on it carries the full load.
  const Eigen::Index nx = nu + 1;
  VecX<double> x(nx), t(nx), t_prev = VecX<double>::Zero(nx);
  x.head(nu) = u0.cwiseQuotient(s);
  x(nu) = 0.0;
  t_prev(nu) = 1.0;
  auto unknownsOf = [&](const VecX<double>& xx) { return VecX<double>(xx.head(nu).cwiseProduct(s)); };
  auto H = [&](const VecX<double>& xx) { return VecX<double>(eq.residual(unknownsOf(xx)) - (1.0 - xx(nu)) * r0); };
  auto augmented = [&](const MatX<double>& J, const VecX<double>& row) {
    MatX<double> A(nx, nx);
    A.topLeftCorner(nu, nu) = J * s.asDiagonal();
    A.topRightCorner(nu, 1) = r0;
    A.row(nu) = row.transpose();
    return A;
  };
  auto tangent = [&](const MatX<double>& J, const VecX<double>& prev) {
    VecX<double> e = VecX<double>::Zero(nx);
    e(nu) = 1.0;
    VecX<double> tt = augmented(J, prev).fullPivLu().solve(e);
    return VecX<double>(tt / tt.norm());
  };
  MatX<double> J;
  try {
    J = eq.jacobian(u0);
  } catch (const NumericalError& e) {
    throw NumericalError(0.0, at_speed + " not found: the equations cannot be evaluated near the initial guess (" +
                                  e.what() + ")");
  }
  t = tangent(J, t_prev);
  double h = 0.05;
  const double h_min = 1e-7, h_max = 0.5;
  LimitPoint best;
  best.lambda = 0.0;
  best.u = u0;
  for (rep.continuation_steps = 0;; ++rep.continuation_steps) {
    if (rep.continuation_steps >= o.max_continuation_steps)
      throw NumericalError(0.0, at_speed + " not found: the continuation from the initial guess took " +
                                    std::to_string(rep.continuation_steps) + " steps and reached only " +
                                    formatNumber(x(nu)) + " of the load");
    // Predictor, with the change of any unknown limited to the trust radius (scaled).
    h = std::min(h, 0.5 * o.trust_radius / std::max(maxAbs(t.head(nu)), 1e-12));
    const VecX<double> xp = x + h * t;
    const MatX<double> A = augmented(J, t);
    const Eigen::FullPivLU<MatX<double>> lu(A);
    VecX<double> xc = xp;
    bool converged = false;
    int k = 0;
    double prev_norm = std::numeric_limits<double>::infinity();
    try {
      for (k = 0; k < 8; ++k) {
        VecX<double> G(nx);
        G.head(nu) = H(xc);
        G(nu) = t.dot(xc - xp);
        const VecX<double> dx = lu.solve(-G);
        if (!dx.allFinite()) break;
        const double dn = maxAbs(dx);
        if (dn > 1e-9 && k > 0 && dn > 0.5 * prev_norm) break;  // chord Newton not contracting: shorter step
        xc += dx;
        ++rep.iterations;
        prev_norm = dn;
        if (dn <= 1e-9) {
          converged = true;
          break;
        }
      }
    } catch (const NumericalError&) {
      converged = false;
    }
    if (!converged) {
      h *= 0.5;
      if (h < h_min)
        throw NumericalError(0.0, at_speed + " not found: the continuation from the initial guess stalls at " +
                                      formatNumber(x(nu)) + " of the load (the equations are not smooth there, or "
                                      "the position problem fails)");
      continue;
    }
    // Accepted: Jacobian and tangent at the new point.
    MatX<double> Jn;
    try {
      Jn = eq.jacobian(unknownsOf(xc));
    } catch (const NumericalError&) {
      h *= 0.5;
      if (h < h_min)
        throw NumericalError(0.0, at_speed + " not found: the continuation from the initial guess stalls at " +
                                      formatNumber(x(nu)) + " of the load (the position problem fails nearby)");
      continue;
    }
    const VecX<double> tn = tangent(Jn, t);
    if (xc(nu) > best.lambda) {
      best.lambda = xc(nu);
      best.u = unknownsOf(xc);
      best.mode = VecX<double>(tn.head(nu).cwiseProduct(s));
    }
    if (tn(nu) <= 0.0 && t(nu) > 0.0 && xc(nu) < 1.0) {
      // Limit point: λ stopped growing along the path. Report the state where λ was largest.
      if (best.mode.size() == 0) best.mode = VecX<double>(tn.head(nu).cwiseProduct(s));
      const auto [why, advice] =
          describeLimitPoint(d, eq, best, rep.unknowns, static_cast<Eigen::Index>(L.pos.size()));
      throw NumericalError(0.0, "no static equilibrium at " + formatNumber(speed) +
                                    " m/s: the vehicle cannot carry its static load. Released gradually from the "
                                    "assembled (reference) configuration (the accelerations there scaled down from "
                                    "100 % to 0), it reaches a limit point, where its static stiffness vanishes, with " +
                                    short3(100.0 * (1.0 - best.lambda)) + " % of the imbalance still to go: " + why +
                                    ". No equilibrium lies beyond it on that path" + advice);
    }
    x = xc;
    t = tn;
    J = Jn;
    if (x(nu) >= 1.0) break;
    h = std::min(h_max, k <= 2 ? 2.0 * h : (k >= 5 ? 0.5 * h : h));
    // Do not step far beyond λ = 1.
    if (t(nu) > 0) h = std::min(h, std::max(1.05 * (1.0 - x(nu)) / t(nu), h_min));
  }

  // 3. Newton on r(u) = 0 from the end of the path (λ slightly beyond 1, so close).
  u = unknownsOf(x);
  r = eq.residual(u);
  for (int it = 0;; ++it) {
    rep.residual = maxAbs(r);
    if (rep.residual <= o.tolerance) return rep;
    if (it >= o.max_iterations) break;
    VecX<double> du;
    try {
      du = eq.jacobian(u).fullPivLu().solve(-r);
    } catch (const NumericalError&) {
      break;
    }
    if (!du.allFinite()) break;
    double step = 1.0;
    VecX<double> un, rn;
    bool better = false;
    for (int ls = 0; ls < 12 && !better; ++ls, step *= 0.5) {
      un = u + step * std::min(1.0, o.trust_radius / std::max(scaledMax(du), 1e-300)) * du;
      try {
        rn = eq.residual(un);
      } catch (const NumericalError&) {
        continue;
      }
      better = rn.norm() < r.norm();
    }
    ++rep.iterations;
    if (!better) break;
    u = un;
    r = eq.residual(u);
  }
  r = eq.residual(u);
  rep.residual = maxAbs(r);
  Eigen::Index worst = 0;
  r.cwiseAbs().maxCoeff(&worst);
  const std::string what = worst < static_cast<Eigen::Index>(L.eq.size())
                               ? "acceleration of " + m.coordName(L.eq[static_cast<size_t>(worst)])
                               : "speed error of a controller";
  throw NumericalError(0.0, at_speed + " not found after " + std::to_string(rep.iterations) +
                                " Newton iterations (" + std::to_string(rep.continuation_steps) +
                                " continuation steps): largest residual " + formatNumber(rep.residual) + " (" + what + ")");
}

}  // namespace camber
