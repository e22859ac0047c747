#include "engine/kinematics/suspension.hpp"

#include <cmath>
#include <limits>

#include "engine/core/errors.hpp"
#include "engine/multibody/partition.hpp"
#include "engine/multibody/semi_recursive.hpp"

namespace camber {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The wheel's geometry at the current configuration, in bodywork axes relative to its origin:
// centre, spin axis (unit, pointing left), the disk's lowest point (radius R0), and their
// rates per unit rate of the swept coordinate (d.zd set accordingly, body velocities computed).
struct WheelState {
  Eigen::Vector3d c, a, p, dc, da, dp;
};

WheelState wheelState(const Data<double>& d, int wheel_node, int body_node, const ForceElement& e) {
  const Eigen::Matrix3d Rb = d.R[static_cast<size_t>(body_node)];
  const Eigen::Vector3d ob = worldPoint(d, body_node, Eigen::Vector3d(Eigen::Vector3d::Zero()));
  const Eigen::Vector3d C = worldPoint(d, wheel_node, e.pa);
  const Eigen::Vector3d a = worldVector(d, wheel_node, e.axis).normalized();
  // The lowest point of the disk: down the wheel plane's steepest direction by R0.
  const Eigen::Vector3d up = Rb.col(2);
  const Eigen::Vector3d w = (up - up.dot(a) * a).normalized();
  const double R0 = e.tire->UNLOADED_RADIUS;
  const Eigen::Vector3d P = C - R0 * w;
  const Eigen::Vector3d omega = angularVelocity(d, wheel_node);
  WheelState s;
  s.c = Rb.transpose() * (C - ob);
  s.a = Rb.transpose() * a;
  s.p = Rb.transpose() * (P - ob);
  // The bodywork does not move (its coordinates are independent and held): world rates are
  // bodywork rates. The lowest point moves with the wheel as a material point at this instant
  // (the spin rate is zero), plus the sliding of w along the rim, which stays in the wheel plane
  // and along w: its front-view direction is the material point's to first order in camber.
  s.dc = Rb.transpose() * pointVelocity(d, wheel_node, C);
  s.da = Rb.transpose() * omega.cross(a);
  s.dp = Rb.transpose() * pointVelocity(d, wheel_node, P);
  return s;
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

  const int body_node = m.bodies[static_cast<size_t>(m.vehicle.bodywork)].node;
  const int wheel_node = m.bodies[static_cast<size_t>(tire->body_a)].node;
  const double side = tire->side == TireSide::Left ? 1.0 : -1.0;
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
  solvePosition(d, 0.0);
  auto rates = [&] {
    d.zd.setZero();
    d.zd(k) = 1.0;
    solveVelocity(d);
  };
  rates();
  const WheelState ref = wheelState(d, wheel_node, body_node, *tire);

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
    const WheelState s = wheelState(d, wheel_node, body_node, *tire);
    KinematicsPoint pt;
    pt.q = q;
    pt.travel = s.c.z() - ref.c.z();
    // Steer about the bodywork's z (as the steer.<tire> channel) and camber from the axis.
    const double ax = s.a.x(), ay = s.a.y(), az = s.a.z();
    pt.steer = std::atan2(-ax, ay);
    pt.camber = -side * std::asin(std::clamp(az, -1.0, 1.0));
    pt.half_track = side * s.p.y();
    pt.contact_x = s.p.x();
    const double dtravel = s.dc.z();
    const double dsteer = (-s.da.x() * ay + ax * s.da.y()) / (ax * ax + ay * ay);
    const double dcamber = -side * s.da.z() / std::sqrt(std::max(1e-300, 1.0 - az * az));
    pt.dsteer_dtravel = dtravel != 0 ? dsteer / dtravel : kNaN;
    pt.dcamber_dtravel = dtravel != 0 ? dcamber / dtravel : kNaN;
    // Roll centre: the line through the contact point perpendicular to its front-view path.
    pt.roll_centre = s.dp.z() != 0 ? s.p.y() * s.dp.y() / s.dp.z() : kNaN;
    pt.kingpin = pt.caster = pt.kingpin_offset = kNaN;
    if (out.has_kingpin) {
      const Eigen::Matrix3d Rb = d.R[static_cast<size_t>(body_node)];
      const Eigen::Vector3d ob = worldPoint(d, body_node, Eigen::Vector3d(Eigen::Vector3d::Zero()));
      const int cn = m.bodies[static_cast<size_t>(carrier)].node;
      Eigen::Vector3d A = Rb.transpose() * (worldPoint(d, cn, balls[0]->point) - ob);
      Eigen::Vector3d B = Rb.transpose() * (worldPoint(d, cn, balls[1]->point) - ob);
      if (A.z() > B.z()) std::swap(A, B);  // A lower, B upper
      const Eigen::Vector3d u = B - A;
      pt.kingpin = std::atan2(-side * u.y(), u.z());
      pt.caster = std::atan2(-u.x(), u.z());
      const Eigen::Vector3d G = A + u * ((s.p.z() - A.z()) / u.z());
      pt.kingpin_offset = side * (s.p.y() - G.y());
    }
    out.points.push_back(pt);
  }
  return out;
}

}  // namespace camber
