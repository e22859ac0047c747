#include "engine/kinematics/suspension.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/errors.hpp"
#include "engine/core/forward_ad.hpp"
#include "engine/multibody/partition.hpp"
#include "engine/multibody/semi_recursive.hpp"

namespace camber {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The wheel's geometry at the current configuration, in bodywork axes relative to its origin:
// centre, spin axis (unit, pointing left), the disk's lowest point (radius R0), and their
// rates per unit rate of the swept coordinate (d.zd set accordingly, body velocities computed).
// In the scalar type: double for the curves, Fwd for their derivatives with respect to
// parameters (hardpoints) at the design position.
template <class S>
struct WheelState {
  Vec3<S> c, a, p, dc, da, dp;
};

template <class S>
WheelState<S> wheelState(const Data<S>& d, int wheel_node, int body_node, const ForceElement& e) {
  using std::sqrt;
  const Mat3<S> Rb = d.R[static_cast<size_t>(body_node)];
  const Vec3<S> ob = worldPoint(d, body_node, Eigen::Vector3d(Eigen::Vector3d::Zero()));
  const Vec3<S> C = worldPoint(d, wheel_node, e.pa);
  Vec3<S> a = worldVector(d, wheel_node, e.axis);
  a /= S(sqrt(a.dot(a)));
  // The lowest point of the disk: down the wheel plane's steepest direction by R0.
  const Vec3<S> up = Rb.col(2);
  Vec3<S> w = up - a * up.dot(a);
  w /= S(sqrt(w.dot(w)));
  const double R0 = e.tire->UNLOADED_RADIUS;
  const Vec3<S> P = C - w * R0;
  const Vec3<S> omega = angularVelocity(d, wheel_node);
  WheelState<S> s;
  s.c = Rb.transpose() * (C - ob);
  s.a = Rb.transpose() * a;
  s.p = Rb.transpose() * (P - ob);
  // The bodywork does not move (its coordinates are independent and held): world rates are
  // bodywork rates. The lowest point moves with the wheel as a material point at this instant
  // (the spin rate is zero), plus the sliding of w along the rim, which stays in the wheel plane
  // and along w: its front-view direction is the material point's to first order in camber.
  s.dc = Rb.transpose() * pointVelocity(d, wheel_node, C);
  s.da = Rb.transpose() * Vec3<S>(omega.cross(a));
  s.dp = Rb.transpose() * pointVelocity(d, wheel_node, P);
  return s;
}

// What one sweep needs besides the workspace.
struct Sweep {
  int body_node = -1, wheel_node = -1, carrier_node = -1;
  double side = 1.0;
  const ForceElement* tire = nullptr;
  const Joint* balls[2] = {nullptr, nullptr};  // set when the carrier has a kingpin
};

template <class S>
struct PointValues {
  S travel_abs, steer, camber, half_track, contact_x, roll_centre, dsteer, dcamber, kingpin, caster, offset;
  S dtravel;  // the travel's rate per unit rate of the swept coordinate
  S dx;       // the wheel centre's fore-aft motion per unit travel
};

// The characteristics at the current configuration (positions and rates solved). travel_abs:
// the wheel centre's height in bodywork axes (the caller takes it relative to the reference).
template <class S>
PointValues<S> measure(const Data<S>& d, const Sweep& w) {
  using std::asin;
  using std::atan2;
  using std::sqrt;
  const WheelState<S> s = wheelState(d, w.wheel_node, w.body_node, *w.tire);
  PointValues<S> pt;
  const double side = w.side;
  pt.travel_abs = s.c.z();
  // Steer about the bodywork's z (as the steer.<tire> channel) and camber from the axis.
  const S ax = s.a.x(), ay = s.a.y(), az = s.a.z();
  pt.steer = atan2(S(-ax), ay);
  pt.camber = S(-side * asin(az));
  pt.half_track = S(side * s.p.y());
  pt.contact_x = s.p.x();
  const S dtravel = s.dc.z();
  pt.dtravel = dtravel;
  const S dsteer = (-s.da.x() * ay + ax * s.da.y()) / (ax * ax + ay * ay);
  const S dcamber = -side * s.da.z() / S(sqrt(S(1.0 - az * az)));
  pt.dsteer = value(dtravel) != 0 ? S(dsteer / dtravel) : S(kNaN);
  pt.dcamber = value(dtravel) != 0 ? S(dcamber / dtravel) : S(kNaN);
  pt.dx = value(dtravel) != 0 ? S(s.dc.x() / dtravel) : S(kNaN);
  // Roll centre: the line through the contact point perpendicular to its front-view path.
  pt.roll_centre = value(s.dp.z()) != 0 ? S(s.p.y() * s.dp.y() / s.dp.z()) : S(kNaN);
  pt.kingpin = pt.caster = pt.offset = S(kNaN);
  if (w.balls[0]) {
    const Mat3<S> Rb = d.R[static_cast<size_t>(w.body_node)];
    const Vec3<S> ob = worldPoint(d, w.body_node, Eigen::Vector3d(Eigen::Vector3d::Zero()));
    // The ball joints' points (hardpoints in the scalar type) on the carrier.
    Vec3<S> A = Rb.transpose() * (worldPoint(d, w.carrier_node, Vec3<S>(d.val(w.balls[0]->point_r))) - ob);
    Vec3<S> B = Rb.transpose() * (worldPoint(d, w.carrier_node, Vec3<S>(d.val(w.balls[1]->point_r))) - ob);
    if (value(A.z()) > value(B.z())) std::swap(A, B);  // A lower, B upper
    const Vec3<S> u = B - A;
    pt.kingpin = atan2(S(-side * u.y()), u.z());
    pt.caster = atan2(S(-u.x()), u.z());
    const Vec3<S> G = A + u * S((s.p.z() - A.z()) / u.z());
    pt.offset = S(side * (s.p.y() - G.y()));
  }
  return pt;
}

// The characteristics as numbers: their values (get = identity) or one direction's derivatives.
template <class S, class Get>
KinematicsPoint asPoint(const PointValues<S>& v, Get get) {
  KinematicsPoint pt;
  pt.travel = get(v.travel_abs);
  pt.steer = get(v.steer);
  pt.camber = get(v.camber);
  pt.half_track = get(v.half_track);
  pt.contact_x = get(v.contact_x);
  pt.roll_centre = get(v.roll_centre);
  pt.dsteer_dtravel = get(v.dsteer);
  pt.dcamber_dtravel = get(v.dcamber);
  pt.dx_dtravel = get(v.dx);
  pt.kingpin = get(v.kingpin);
  pt.caster = get(v.caster);
  pt.kingpin_offset = get(v.offset);
  return pt;
}

}  // namespace

KinematicsResult suspensionKinematics(const Model& m, const KinematicsOptions& o) {
  if (!m.vehicle.present) throw InputError(m.file, "/vehicle", "kinematics needs a vehicle model (a \"vehicle\" block)");
  KinematicsResult out;
  out.coordinate = o.coordinate;
  out.tire = o.tire;
  int k = -1;
  for (int c = 0; c < m.nq(); ++c)
    if (m.coordName(c) == o.coordinate) k = c;
  if (k < 0) throw InputError(m.file, "--coordinate " + o.coordinate, "no joint coordinate of that name (JOINT.COORDINATE, as camber check lists them)");
  if (m.driven[static_cast<size_t>(k)] >= 0)
    throw InputError(m.file, "--coordinate " + o.coordinate, "the coordinate is driven: it cannot be swept");
  out.coordinate_unit = m.nodes[static_cast<size_t>(k)].kind == Node::Kind::Revolute ? "rad" : "m";
  const ForceElement* tire = nullptr;
  for (const ForceElement& e : m.forces)
    if (e.kind == ForceElement::Kind::Tire && e.name == o.tire) tire = &e;
  if (!tire) throw InputError(m.file, "--tire " + o.tire, "no tire of that name");
  if (!(o.points >= 2)) throw InputError("", "--points", "at least 2 points");
  if (!(o.to > o.from)) throw InputError("", "--range", "expected FROM:TO with FROM < TO");

  Sweep w;
  w.body_node = m.bodies[static_cast<size_t>(m.vehicle.bodywork)].node;
  w.wheel_node = m.bodies[static_cast<size_t>(tire->body_a)].node;
  w.side = tire->side == TireSide::Left ? 1.0 : -1.0;
  w.tire = tire;
  const int body_node = w.body_node;
  // The ball joints of the wheel carrier (the spin joint's parent), if it hangs on two.
  int carrier = -1;
  for (const Joint& j : m.joints)
    if (j.child == tire->body_a && !j.cut) carrier = j.parent;
  std::vector<const Joint*> balls;
  for (const Joint& j : m.joints)
    if (carrier >= 0 && j.type == JointType::Spherical && (j.child == carrier || j.parent == carrier)) balls.push_back(&j);
  // A steering axis is near vertical: two ball joints of a rigid axle's links (left and right)
  // are not one (their line within 45 degrees of the vertical at the reference configuration).
  out.has_kingpin = balls.size() == 2 && std::abs((balls[1]->point - balls[0]->point).normalized().z()) > std::sqrt(0.5);
  if (out.has_kingpin) {
    out.kingpin_joints[0] = balls[0]->name;
    out.kingpin_joints[1] = balls[1]->name;
    w.balls[0] = balls[0];
    w.balls[1] = balls[1];
    w.carrier_node = m.bodies[static_cast<size_t>(carrier)].node;
  }

  Data<double> d(m);
  assemble(d, 0.0);
  // Keep the bodywork's coordinates and the swept one independent.
  std::vector<bool> prefer(static_cast<size_t>(m.nq()), false);
  for (int n : m.nodes[static_cast<size_t>(body_node)].path) prefer[static_cast<size_t>(n)] = true;
  prefer[static_cast<size_t>(body_node)] = true;
  prefer[static_cast<size_t>(k)] = true;
  positionKinematics(d);
  evaluateConstraints(d, true);
  d.part = choosePartition(m, d.phi_z, static_cast<int>(d.part.rows.size()), 1e-9, &prefer);
  auto independent = [&](int c) {
    for (int i : d.part.indep)
      if (i == c) return true;
    return false;
  };
  if (!independent(k))
    throw InputError(m.file, "--coordinate " + o.coordinate,
                     "the loops fix this coordinate from others: sweep an independent one (a wishbone or arm angle)");
  for (int n : m.nodes[static_cast<size_t>(body_node)].path)
    if (!independent(n))
      throw InputError(m.file, "/vehicle/bodywork", "the bodywork's pose cannot be held while " + o.coordinate + " moves");
  const Eigen::VectorXd z_ref = d.z;  // the reference configuration (the assembled design position)
  solvePosition(d, 0.0);
  auto rates = [&] {
    d.zd.setZero();
    d.zd(k) = 1.0;
    solveVelocity(d);
  };
  rates();
  const double travel_ref = measure(d, w).travel_abs;

  std::vector<Eigen::VectorXd> z_points;  // each point's configuration (the AD passes start there)
  std::vector<double> dtravel_dq;
  for (int i = 0; i < o.points; ++i) {
    const double q = o.from + (o.to - o.from) * i / (o.points - 1);
    d.z(k) = q;
    try {
      solvePosition(d, 0.0);
    } catch (const NumericalError& e) {
      throw NumericalError(0.0, "the loops cannot be closed at " + o.coordinate + " = " + formatNumber(q) + " " +
                                    out.coordinate_unit + ": " + e.what());
    }
    rates();
    const PointValues<double> values = measure(d, w);
    z_points.push_back(d.z);
    dtravel_dq.push_back(values.dtravel);
    KinematicsPoint pt = asPoint(values, [](double x) { return x; });
    pt.q = q;
    pt.travel -= travel_ref;
    out.points.push_back(pt);
  }

  // Derivatives at the design position with respect to parameters (hardpoints): the same
  // computation in forward AD with one direction per parameter, in chunks of the type's width.
  // At the reference configuration every loop is closed whatever the hardpoints (the model's
  // points are given there), so the design position stays the reference and travel there is 0.
  for (size_t c0 = 0; c0 < o.params.size(); c0 += kForwardDirections) {
    const size_t nc = std::min(o.params.size() - c0, static_cast<size_t>(kForwardDirections));
    Data<Fwd> f(m);
    f.part = d.part;
    for (size_t j = 0; j < nc; ++j) f.params[static_cast<size_t>(o.params[c0 + j])].derivatives()(static_cast<Eigen::Index>(j)) = 1.0;
    resolveConstants(f);
    // The characteristics in AD from a configuration z (its swept coordinate replaced by zk).
    auto pass = [&](const Eigen::VectorXd& z, const Fwd& zk, const std::string& where) {
      for (Eigen::Index c = 0; c < z.size(); ++c) f.z(c) = Fwd(z(c));
      f.z(k) = zk;
      try {
        solvePosition(f, 0.0);
      } catch (const NumericalError& e) {
        throw NumericalError(0.0, "the loops cannot be closed " + where + " for the derivatives: " + e.what());
      }
      f.zd.setZero();
      f.zd(k) = Fwd(1.0);
      solveVelocity(f);
      return measure(f, w);
    };
    Fwd zk(z_ref(k));  // no derivatives: the swept coordinate held
    const PointValues<Fwd> v = pass(z_ref, zk, "at the design position");
    for (size_t j = 0; j < nc; ++j) {
      const Eigen::Index jj = static_cast<Eigen::Index>(j);
      // travel: of the absolute height (0, see above)
      out.derivatives.push_back(asPoint(v, [jj](const Fwd& x) { return x.derivatives()(jj); }));
      out.params.push_back(o.params[c0 + j]);
      out.curve_derivatives.emplace_back();
    }
    // Along the curve at fixed travel: at each point, ∂travel/∂b with q held, then the swept
    // coordinate carries dq/db = -(∂travel/∂b) / (∂travel/∂q) into a second pass.
    for (size_t i = 0; i < z_points.size(); ++i) {
      const double q = out.points[i].q;
      const std::string where = "at " + o.coordinate + " = " + formatNumber(q) + " " + out.coordinate_unit;
      if (!(dtravel_dq[i] != 0))
        throw NumericalError(0.0, "the travel does not move with the swept coordinate " + where +
                                      ": no derivative at fixed travel there");
      zk = Fwd(q);
      const PointValues<Fwd> held = pass(z_points[i], zk, where);
      zk.derivatives() = -held.travel_abs.derivatives() / dtravel_dq[i];
      const PointValues<Fwd> at = pass(z_points[i], zk, where);
      for (size_t j = 0; j < nc; ++j) {
        const Eigen::Index jj = static_cast<Eigen::Index>(j);
        KinematicsPoint pt = asPoint(at, [jj](const Fwd& x) { return x.derivatives()(jj); });
        pt.q = zk.derivatives()(jj);  // pt.travel: 0 to rounding (the condition, linearised)
        out.curve_derivatives[c0 + j].push_back(pt);
      }
    }
  }
  return out;
}

}  // namespace camber
