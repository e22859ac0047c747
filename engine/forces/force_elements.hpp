#pragma once
// Force stage: gravity and the model's force elements, as Cartesian body forces
// F_b = [f; n_O] (force, moment about the ground origin; a force f at point P adds [f; P × f])
// and generalized forces on joint coordinates. Templated on the scalar.
#include <cmath>

#include "engine/core/scalar.hpp"
#include "engine/model/time_function.hpp"
#include "engine/multibody/data.hpp"
#include "engine/tires/contact.hpp"
#include "engine/tires/pac2002.hpp"

namespace camber {

// State of one force element, for output and energy.
template <class S>
struct ElementState {
  S length = S(0);  // spring length [m], joint coordinate [m or rad], torsion angle [rad]
  S rate = S(0);    // its time derivative
  S force = S(0);   // tension [N] or torque [N m] (positive opposes extension)
};

template <class S> void computeForces(Data<S>& d);
template <class S> ElementState<S> elementState(const Data<S>& d, size_t element);
template <class S> S potentialEnergy(const Data<S>& d);

// Piecewise-linear interpolation with linear extrapolation beyond the table (dampers).
template <class S>
S piecewiseLinear(const std::vector<double>& x, const std::vector<double>& y, const S& v) {
  const double vv = value(v);
  size_t i = 0;
  while (i + 2 < x.size() && vv > x[i + 1]) ++i;
  const double slope = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  return S(y[i]) + S(slope) * (v - S(x[i]));
}

// The paper's damper (Fig. 2b): tension force, slopes c1/c2 in rebound (v > 0) with the knee at
// v11 > 0, c3/c4 in compression (v < 0) with the knee at v22 < 0.
// Sharp knees (smoothing 0): the branch is chosen on the value of v, so AD derivatives are the
// one-sided ones of the active segment. With a smoothing band ε > 0 each of the three
// breakpoints v_k (v22, 0, v11; force F_k, slopes c_l left and c_r right) is blended over
// |v - v_k| < ε as F = F_k + (v - v_k)(c_l + (c_r - c_l) σ((v - v_k)/ε)), σ the quintic
// smoothstep on [-1, 1] (σ' = σ'' = 0 at ±1): the curve passes through every F_k (F(0) = 0),
// equals the sharp one outside the bands and is twice continuously differentiable. ε is
// narrowed to half the smaller knee velocity so the bands never overlap.
template <class S>
S kneeDamper(const Data<S>& d, const ForceElement& e, const S& v) {
  const double vv = value(v);
  const S c1 = d.val(e.c1), c2 = d.val(e.c2), c3 = d.val(e.c3), c4 = d.val(e.c4);
  const S v11 = d.val(e.v11), v22 = d.val(e.v22);
  // The band (a parameter like the others: its derivatives are kept), narrowed on its value.
  S eps = d.val(e.knee_smoothing);
  if (0.5 * value(v11) < value(eps)) eps = S(0.5 * v11);
  if (-0.5 * value(v22) < value(eps)) eps = S(-0.5 * v22);
  const double ev = value(eps);
  if (ev > 0) {
    auto blend = [&](const S& vk, const S& fk, const S& cl, const S& cr) -> S {
      const S x = (v - vk) / eps;
      const S x2 = x * x;
      const S sigma = 0.5 + x * (15.0 - x2 * (10.0 - 3.0 * x2)) / 16.0;
      return fk + (v - vk) * (cl + (cr - cl) * sigma);
    };
    if (std::abs(vv) < ev) return blend(S(0), S(0), c3, c1);
    if (std::abs(vv - value(v11)) < ev) return blend(v11, S(c1 * v11), c1, c2);
    if (std::abs(vv - value(v22)) < ev) return blend(v22, S(c3 * v22), c4, c3);
  }
  if (vv >= 0) return vv <= value(v11) ? S(c1 * v) : S(c1 * v11 + c2 * (v - v11));
  return vv >= value(v22) ? S(c3 * v) : S(c3 * v22 + c4 * (v - v22));
}

namespace detail {
template <class S>
void addPointForce(Data<S>& d, int body, const Vec3<S>& P, const Vec3<S>& f) {
  if (body < 0) return;
  Vec6<S>& F = d.F[static_cast<size_t>(body)];
  F.template head<3>() += f;
  F.template tail<3>() += P.cross(f);
}
template <class S>
void addTorque(Data<S>& d, int body, const Vec3<S>& t) {
  if (body < 0) return;
  d.F[static_cast<size_t>(body)].template tail<3>() += t;
}
template <class S>
int nodeOf(const Data<S>& d, int body) {
  return body < 0 ? -1 : d.model->bodies[static_cast<size_t>(body)].node;
}
template <class S>
Vec3<S> bodyPoint(const Data<S>& d, int body, const Eigen::Vector3d& P) {
  return worldPoint(d, nodeOf(d, body), P);
}
// A spring-damper's end a (b: false) or b (true) in ground: a hardpoint in the scalar type when
// the element is parametric, else the model's double geometry.
template <class S>
Vec3<S> springPoint(const Data<S>& d, size_t element, bool b) {
  const ForceElement& e = d.model->forces[element];
  const int n = nodeOf(d, b ? e.body_b : e.body_a);
  if (d.force_live[element]) return worldPoint(d, n, b ? d.force_pb[element] : d.force_pa[element]);
  return worldPoint(d, n, b ? e.pb : e.pa);
}
template <class S>
Vec3<S> bodyVector(const Data<S>& d, int body, const Eigen::Vector3d& u) {
  return worldVector(d, nodeOf(d, body), u);
}
template <class S>
Vec6<S> bodyVelocity(const Data<S>& d, int body) {
  const int n = nodeOf(d, body);
  return n < 0 ? Vec6<S>::Zero() : d.Z[static_cast<size_t>(n)];
}

// Relative rotation of body b with respect to body a about axis u fixed in a:
// θ = atan2(n·(r_a × r_b), r_a·r_b), r_a, r_b reference vectors ⟂ u fixed in a and b.
// Gradients g_a, g_b give δθ = g_a·δφ_a + g_b·δφ_b for small body rotations δφ, so the
// torque τ g acts with exactly the virtual work of the angle.
template <class S>
struct TorsionGeometry {
  S theta;
  Vec3<S> ga, gb;
};
template <class S>
TorsionGeometry<S> torsionGeometry(const Data<S>& d, const ForceElement& e) {
  using std::atan2;
  const Vec3<S> n = bodyVector(d, e.body_a, e.axis);
  const Vec3<S> a = bodyVector(d, e.body_a, e.ref);
  const Vec3<S> b = bodyVector(d, e.body_b, e.ref);
  const S x = a.dot(b);
  const S y = n.dot(a.cross(b));
  const S den = x * x + y * y;
  TorsionGeometry<S> g;
  g.theta = atan2(y, x);
  const Vec3<S> dyb = n * x - a * n.dot(b);
  const Vec3<S> dya = -b.cross(n.cross(a));
  g.gb = (x * dyb - y * b.cross(a)) / den;
  g.ga = (x * dya - y * a.cross(b)) / den;
  return g;
}
}  // namespace detail

template <class S>
ElementState<S> elementState(const Data<S>& d, size_t element) {
  using std::sqrt;
  const ForceElement& e = d.model->forces[element];
  ElementState<S> st;
  switch (e.kind) {
    case ForceElement::Kind::PointSpringDamper: {
      const Vec3<S> Pa = detail::springPoint(d, element, false);
      const Vec3<S> Pb = detail::springPoint(d, element, true);
      const Vec6<S> Za = detail::bodyVelocity(d, e.body_a), Zb = detail::bodyVelocity(d, e.body_b);
      const Vec3<S> va = Za.template head<3>() + Za.template tail<3>().cross(Pa);
      const Vec3<S> vb = Zb.template head<3>() + Zb.template tail<3>().cross(Pb);
      const Vec3<S> dv = Pb - Pa;
      st.length = sqrt(dv.dot(dv));
      st.rate = dv.dot(vb - va) / st.length;
      const S damper = e.knee_damper       ? kneeDamper(d, e, st.rate)
                       : e.damper_v.empty() ? d.val(e.damping) * st.rate
                                            : piecewiseLinear(e.damper_v, e.damper_f, st.rate);
      st.force = d.val(e.stiffness) * (st.length - d.val(e.free_length)) + damper + d.val(e.preload);
      break;
    }
    case ForceElement::Kind::JointSpringDamper: {
      st.length = d.z(e.coord);
      st.rate = d.zd(e.coord);
      st.force = d.val(e.stiffness) * (st.length - d.val(e.free_length)) +
                 d.val(e.damping) * st.rate + d.val(e.preload);
      break;
    }
    case ForceElement::Kind::TorsionSpring: {
      const auto g = detail::torsionGeometry(d, e);
      const Vec6<S> Za = detail::bodyVelocity(d, e.body_a), Zb = detail::bodyVelocity(d, e.body_b);
      st.length = g.theta;
      st.rate = g.ga.dot(Za.template tail<3>()) + g.gb.dot(Zb.template tail<3>());
      st.force = d.val(e.stiffness) * (g.theta - d.val(e.free_length)) + d.val(e.damping) * st.rate +
                 d.val(e.preload);
      break;
    }
    case ForceElement::Kind::AppliedForce:
    case ForceElement::Kind::AppliedTorque:
    case ForceElement::Kind::Tire:
    case ForceElement::Kind::DriveTorque:
      break;
  }
  return st;
}

// Forward speed of a body: its centre-of-mass velocity along its own x axis.
template <class S>
S forwardSpeed(const Data<S>& d, int body) {
  const int n = detail::nodeOf(d, body);
  if (n < 0) return S(0);
  const Vec6<S>& Z = d.Z[static_cast<size_t>(n)];
  const Vec3<S> vG = Z.template head<3>() + Z.template tail<3>().cross(d.c[static_cast<size_t>(body)]);
  return d.R[static_cast<size_t>(n)].col(0).dot(vG);
}

// Pacejka tire on a spinning wheel body: rigid-disk contact with the road, slips from the
// wheel-centre velocity and spin rate, PAC2002 forces and moments applied at the contact point.
// With relaxation (ForceElement::relaxation) the Magic Formula sees the transient slips α', κ'
// (states xc[state], xc[state + 1]) of the first-order model σ dα'/dt + |V_x| α' = |V_x| α
// (the same for κ), σ the PAC2002 relaxation lengths at the current load and camber
// (pac2002RelaxationLengths); out of contact the transient slips hold their values. The report's
// slips are then the transient ones.
template <class S>
void tireForces(Data<S>& d, size_t k) {
  const ForceElement& e = d.model->forces[k];
  const TireProperties& tp = *e.tire;
  TireReport<S>& rep = d.tires[k];
  if (e.state >= 0) {
    d.xc_dot(e.state) = S(0);
    d.xc_dot(e.state + 1) = S(0);
  }
  const int n = detail::nodeOf(d, e.body_a);
  const Vec3<S> C = detail::bodyPoint(d, e.body_a, e.pa);
  const Vec3<S> a = detail::bodyVector(d, e.body_a, e.axis);
  const ContactGeometry<S> g = diskContact<S>(C, a, tp.UNLOADED_RADIUS, d.model->road);
  rep = TireReport<S>{};
  rep.gamma = g.gamma;
  rep.depth = g.depth;
  if (!g.in_contact || n < 0) return;
  const Vec6<S>& Z = d.Z[static_cast<size_t>(n)];
  const Vec3<S> w = Z.template tail<3>();
  const Vec3<S> v = Z.template head<3>() + w.cross(C);
  const S fz = verticalForce(tp, g.depth, penetrationRate(g, v));
  if (value(fz) <= 0) return;
  const S re = effectiveRollingRadius(tp, g.depth);
  const SlipState<S> sl = slipState(g, v, S(w.dot(a)), re);
  S kappa = sl.kappa, alpha = sl.alpha;
  if (e.state >= 0) {
    RelaxationLengths<S> sigma = pac2002RelaxationLengths(tp, fz, g.gamma);
    // Near zero load both lengths vanish with Fz: kept at 1 mm (a rate of |V_x| / 1 mm).
    if (value(sigma.alpha) < 1e-3) sigma.alpha = S(1e-3);
    if (value(sigma.kappa) < 1e-3) sigma.kappa = S(1e-3);
    const S speed = pac2002_detail::absOf(sl.vx);
    alpha = d.xc(e.state);
    kappa = d.xc(e.state + 1);
    d.xc_dot(e.state) = speed / sigma.alpha * (sl.alpha - alpha);
    d.xc_dot(e.state + 1) = speed / sigma.kappa * (sl.kappa - kappa);
  }
  const TireForces<S> f = pac2002Forces<S>(tp, fz, kappa, alpha, g.gamma, sl.vx, d.model->road.mu, e.side);
  const TireWrench<S> wr = tireWrenchWorld(g, f);
  detail::addPointForce(d, e.body_a, Vec3<S>(g.point), Vec3<S>(wr.force));
  detail::addTorque(d, e.body_a, Vec3<S>(wr.moment));
  rep.fx = f.fx; rep.fy = f.fy; rep.fz = f.fz; rep.mx = f.mx; rep.my = f.my; rep.mz = f.mz;
  rep.kappa = kappa;
  rep.alpha = alpha;
  rep.contact = true;
}

// PI speed controllers: torque from the speed error and its integral (state xc), smoothly
// saturated at ±limit (T = L tanh(T_pi / L)); the integral's rate is the speed error.
template <class S>
void controllerTorques(Data<S>& d) {
  using std::tanh;
  const Model& m = *d.model;
  for (size_t c = 0; c < m.controllers.size(); ++c) {
    const SpeedController& sc = m.controllers[c];
    const Eigen::Index ci = static_cast<Eigen::Index>(c);
    const S err = d.val(sc.target) - forwardSpeed(d, sc.body);
    const S L = d.val(sc.limit);
    const S raw = d.val(sc.kp) * err + d.val(sc.ki) * d.xc(ci);
    d.controller_torque(ci) = L * tanh(raw / L);
    d.xc_dot(ci) = err;
  }
}

template <class S>
void computeForces(Data<S>& d) {
  const Model& m = *d.model;
  // Gravity at each centre of mass.
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    d.F[i].setZero();
    const Vec3<S> f = d.mass[i] * d.gravity;
    d.F[i] = stack<S>(f, d.c[i].cross(f));
  }
  d.Qjoint.setZero();
  controllerTorques(d);
  auto resolve = [&](const Real& r) { return d.val(r); };
  for (size_t k = 0; k < m.forces.size(); ++k) {
    const ForceElement& e = m.forces[k];
    switch (e.kind) {
      case ForceElement::Kind::PointSpringDamper: {
        // Tension F along the line from a to b: +F e on a, -F e on b.
        const ElementState<S> st = elementState(d, k);
        const Vec3<S> Pa = detail::springPoint(d, k, false);
        const Vec3<S> Pb = detail::springPoint(d, k, true);
        const Vec3<S> f = (Pb - Pa) * (st.force / st.length);
        detail::addPointForce(d, e.body_a, Pa, f);
        detail::addPointForce(d, e.body_b, Pb, Vec3<S>(-f));
        break;
      }
      case ForceElement::Kind::JointSpringDamper:
        d.Qjoint(e.coord) -= elementState(d, k).force;
        break;
      case ForceElement::Kind::TorsionSpring: {
        const auto g = detail::torsionGeometry(d, e);
        const S tau = -elementState(d, k).force;
        detail::addTorque(d, e.body_a, Vec3<S>(g.ga * tau));
        detail::addTorque(d, e.body_b, Vec3<S>(g.gb * tau));
        break;
      }
      case ForceElement::Kind::AppliedForce:
      case ForceElement::Kind::AppliedTorque: {
        Vec3<S> v(evaluate<S>(e.fx, d.t, resolve).f, evaluate<S>(e.fy, d.t, resolve).f,
                  evaluate<S>(e.fz, d.t, resolve).f);
        if (e.body_axes) {
          const int n = detail::nodeOf(d, e.body_a);
          if (n >= 0) v = d.R[static_cast<size_t>(n)] * v;
        }
        if (e.kind == ForceElement::Kind::AppliedForce)
          detail::addPointForce(d, e.body_a, detail::bodyPoint(d, e.body_a, e.pa), v);
        else
          detail::addTorque(d, e.body_a, v);
        break;
      }
      case ForceElement::Kind::Tire:
        tireForces(d, k);
        break;
      case ForceElement::Kind::DriveTorque: {
        // Equal share of the controller torque about the wheel axis, reacted on the carrier.
        const SpeedController& sc = m.controllers[static_cast<size_t>(e.controller)];
        const S T = d.controller_torque(e.controller) / S(static_cast<double>(sc.outputs.size()));
        const Vec3<S> a = detail::bodyVector(d, e.body_a, e.axis);
        detail::addTorque(d, e.body_a, Vec3<S>(a * T));
        detail::addTorque(d, e.body_b, Vec3<S>(-a * T));
        break;
      }
    }
  }
}

// The channels force.<name>.length and .force of element k when it has a length (springs,
// dampers, bars, joint springs; not tires and applied or drive loads): add(name, unit, value)
// with `name` a callable. Shared by the recorded channels and their sensitivities.
template <class S, class Add>
void elementChannels(const Data<S>& d, size_t k, Add& add) {
  const Model& m = *d.model;
  const ForceElement& fe = m.forces[k];
  using K = ForceElement::Kind;
  if (fe.kind == K::Tire || fe.kind == K::AppliedForce || fe.kind == K::AppliedTorque || fe.kind == K::DriveTorque)
    return;
  const ElementState<S> st = elementState(d, k);
  const bool lin = fe.kind == K::PointSpringDamper ||
                   (fe.kind == K::JointSpringDamper && m.nodes[static_cast<size_t>(fe.coord)].kind == Node::Kind::Prismatic);
  add([&] { return "force." + fe.name + ".length"; }, lin ? "m" : "rad", st.length);
  add([&] { return "force." + fe.name + ".force"; }, lin ? "N" : "N m", st.force);
}

template <class S>
S potentialEnergy(const Data<S>& d) {
  const Model& m = *d.model;
  S V = S(0);
  for (size_t i = 0; i < m.bodies.size(); ++i) V -= d.mass[i] * d.gravity.dot(d.c[i]);
  for (size_t k = 0; k < m.forces.size(); ++k) {
    const ForceElement& e = m.forces[k];
    if (e.kind != ForceElement::Kind::PointSpringDamper && e.kind != ForceElement::Kind::JointSpringDamper &&
        e.kind != ForceElement::Kind::TorsionSpring)
      continue;
    const ElementState<S> st = elementState(d, k);
    const S dl = st.length - d.val(e.free_length);
    V += S(0.5) * d.val(e.stiffness) * dl * dl + d.val(e.preload) * st.length;
  }
  return V;
}

}  // namespace camber
