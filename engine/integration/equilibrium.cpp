#include "engine/integration/equilibrium.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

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
  MultibodyOde ode(d, SolverOptions{});
  auto pack = [&]() {
    VecX<double> u(nu);
    Eigen::Index i = 0;
    for (int k : L.pos) u(i++) = d.z(k);
    for (int k : L.spin) u(i++) = d.zd(k);
    if (L.forward >= 0) u(i++) = d.zd(L.forward);
    for (Eigen::Index c = 0; c < L.nc; ++c) u(i++) = d.xc(c);
    return u;
  };
  std::vector<double> y;
  auto residual = [&](const VecX<double>& u) {
    Eigen::Index i = 0;
    for (int k : L.pos) d.z(k) = u(i++);
    for (int k : L.spin) d.zd(k) = u(i++);
    if (L.forward >= 0) d.zd(L.forward) = u(i++);
    for (Eigen::Index c = 0; c < L.nc; ++c) d.xc(c) = u(i++);
    ode.stateVector(y);
    ode.evaluate(0.0, y.data());
    ode.accept();
    VecX<double> r(ne);
    Eigen::Index j = 0;
    for (int k : L.eq) r(j++) = d.zdd(k);
    for (Eigen::Index c = 0; c < L.nc; ++c) r(j++) = d.xc_dot(c);
    return r;
  };
  EquilibriumReport rep;
  for (int k : L.pos) rep.unknowns.push_back("q." + m.coordName(k));
  for (int k : L.spin) rep.unknowns.push_back("qd." + m.coordName(k));
  if (L.forward >= 0) rep.unknowns.push_back("qd." + m.coordName(L.forward));
  for (const auto& c : m.controllers) rep.unknowns.push_back("controller." + c.name + ".integral");

  VecX<double> u = pack();
  VecX<double> r = residual(u);
  for (rep.iterations = 0; rep.iterations < o.max_iterations; ++rep.iterations) {
    rep.residual = r.cwiseAbs().maxCoeff();
    if (rep.residual <= o.tolerance) break;
    // Jacobian by central differences of the residual.
    MatX<double> J(ne, nu);
    for (Eigen::Index c = 0; c < nu; ++c) {
      const double h = 1e-6 * std::max(1.0, std::abs(u(c)));
      VecX<double> up = u, um = u;
      up(c) += h;
      um(c) -= h;
      J.col(c) = (residual(up) - residual(um)) / (2 * h);
    }
    const VecX<double> du = J.fullPivLu().solve(-r);
    // Backtracking on the residual norm.
    double step = 1.0;
    VecX<double> un, rn;
    for (int ls = 0; ls < 12; ++ls, step *= 0.5) {
      un = u + step * du;
      try {
        rn = residual(un);
      } catch (const NumericalError&) {
        continue;
      }
      if (rn.norm() < r.norm()) break;
    }
    u = un;
    r = residual(u);
  }
  rep.residual = r.cwiseAbs().maxCoeff();
  if (rep.residual > o.tolerance) {
    Eigen::Index worst = 0;
    r.cwiseAbs().maxCoeff(&worst);
    const std::string what = worst < static_cast<Eigen::Index>(L.eq.size())
                                 ? "acceleration of " + m.coordName(L.eq[static_cast<size_t>(worst)])
                                 : "speed error of a controller";
    throw NumericalError(0.0, "static equilibrium at " + formatNumber(speed) + " m/s not found after " +
                                  std::to_string(rep.iterations) + " Newton iterations: largest residual " +
                                  formatNumber(rep.residual) + " (" + what + ")");
  }
  return rep;
}

}  // namespace camber
