#pragma once
// Vehicle channels (ISO 8855) of a model with a vehicle block, and the channels of measuring
// points, for any scalar type (double for the recorded channels, the forward AD types for their
// sensitivities): bodywork speed, accelerations of its centre of mass in its own axes (kinematic,
// without gravity), attitude (yaw-pitch-roll of its frame), yaw rate, sideslip, road-wheel steer
// angles relative to the bodywork; the whole vehicle's centre of mass and the sprung mass's
// attitude; the measuring points. Needs a full evaluation (accelerations in d.zdd).
#include <cmath>
#include <string>

#include "engine/core/scalar.hpp"
#include "engine/multibody/data.hpp"
#include "engine/multibody/semi_recursive.hpp"
#include "engine/tires/pac2002.hpp"

namespace camber {

// Acceleration of node n: A0_n + Σ_{j on its path} b_j z̈_j.
template <class S>
Vec6<S> nodeAcceleration(const Data<S>& d, int n) {
  Vec6<S> A = d.A0[static_cast<size_t>(n)];
  for (int j : d.model->nodes[static_cast<size_t>(n)].path) A += d.b[static_cast<size_t>(j)] * d.zdd(j);
  return A;
}

// Motion of a point fixed to node n whose current position is p (ground axes): velocity
// v = ṡ + ω × p and acceleration a = A_s + α × p + ω × v (Z = [ṡ; ω] is the velocity of the node's
// frame point at the ground origin, A its derivative).
template <class S>
struct PointMotion {
  Vec3<S> p, v, a;
};
template <class S>
PointMotion<S> pointMotion(const Data<S>& d, int n, const Vec3<S>& p) {
  const Vec6<S>& Z = d.Z[static_cast<size_t>(n)];
  const Vec6<S> A = nodeAcceleration(d, n);
  const Vec3<S> w = Z.template tail<3>();
  PointMotion<S> m;
  m.p = p;
  m.v = Z.template head<3>() + w.cross(p);
  m.a = A.template head<3>() + A.template tail<3>().cross(p) + w.cross(m.v);
  return m;
}

// The ISO 8855 intermediate axes as columns in ground axes: x the bodywork's x axis projected on
// the horizontal plane, z vertical up, y = z × x (a rotation by the bodywork's yaw angle; smooth,
// no angle is formed). Ground axes when the model has no vehicle block.
template <class S>
Mat3<S> intermediateAxes(const Model& m, const Data<S>& d) {
  using std::sqrt;
  Mat3<S> E = Mat3<S>::Identity();
  if (!m.vehicle.present) return E;
  const Mat3<S>& R = d.R[static_cast<size_t>(m.bodies[static_cast<size_t>(m.vehicle.bodywork)].node)];
  const S h = sqrt(R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0));
  const S c = R(0, 0) / h, s = R(1, 0) / h;
  E(0, 0) = c; E(0, 1) = -s;
  E(1, 0) = s; E(1, 1) = c;
  return E;
}

// Roll and pitch of a body's frame relative to the intermediate axes (yaw-pitch-roll angles).
template <class S>
S bodyRoll(const Mat3<S>& R) {
  using std::atan2;
  return atan2(R(2, 1), R(2, 2));
}
template <class S>
S bodyPitch(const Mat3<S>& R) {
  using std::asin;
  // |R(2,0)| < 1 except for a vertical x axis; asin is taken unclamped otherwise.
  return std::abs(value(R(2, 0))) < 1.0 ? S(-asin(R(2, 0))) : S(value(R(2, 0)) > 0 ? -M_PI / 2 : M_PI / 2);
}

// Sideslip angle atan(v_y / |v_x|) of a velocity in vehicle axes (|v_x| kept at least 1e-9 m/s).
template <class S>
S sideslip(const Vec3<S>& v) {
  using std::atan2;
  const S vx = value(v.x()) >= 1e-9 ? v.x() : (value(v.x()) <= -1e-9 ? S(-v.x()) : S(1e-9));
  return S(atan2(v.y(), vx));
}

// Measuring points (Model::points), for any model: add(name, unit, value) per channel, in a
// fixed order. Position in ground axes; velocity and acceleration (kinematic, without gravity)
// in the intermediate axes (ground axes without a vehicle block); with `accelerometer` also the
// specific force a - g in the body's own axes, what a body-fixed accelerometer reads (+9.81 m/s²
// on z at rest). Needs a full evaluation (accelerations in d.zdd). add(name, unit, value) takes
// the name as a callable returning it.
template <class S, class Add>
void pointChannels(const Model& m, const Data<S>& d, Add& add) {
  if (m.points.empty()) return;
  const Mat3<S> E = intermediateAxes(m, d);
  const char* xyz[3] = {"x", "y", "z"};
  for (const MeasuringPoint& mp : m.points) {
    const int n = m.bodies[static_cast<size_t>(mp.body)].node;
    const Vec3<S> p = worldPoint(d, n, mp.position);
    const PointMotion<S> pm = pointMotion(d, n, p);
    const Vec3<S> v = E.transpose() * pm.v, a = E.transpose() * pm.a;
    // Names as callables: the recorder builds them at the first sample only.
    auto name = [&mp](const char* what, const char* axis) {
      return [&mp, what, axis] { return "point." + mp.name + "." + what + axis; };
    };
    for (int i = 0; i < 3; ++i) add(name("", xyz[i]), "m", pm.p(i));
    for (int i = 0; i < 3; ++i) add(name("v", xyz[i]), "m/s", v(i));
    for (int i = 0; i < 3; ++i) add(name("a", xyz[i]), "m/s²", a(i));
    if (mp.accelerometer) {
      const Vec3<S> f = d.R[static_cast<size_t>(n)].transpose() * (pm.a - d.gravity);
      for (int i = 0; i < 3; ++i) add(name("sensor.", xyz[i]), "m/s²", f(i));
    }
  }
}

// Friction utilisation of tire element k from its forces (output channel and grip constraint;
// not needed by the equations of motion, so computed only when recorded).
template <class S>
S tireGrip(const Model& m, size_t k, const TireReport<S>& t) {
  const ForceElement& e = m.forces[k];
  return frictionUtilisation<S>(*e.tire, t.fz, t.fx, t.fy, t.gamma, m.road.mu, e.side);
}

// add(name, unit, value) for each channel, in a fixed order.
template <class S, class Add>
void vehicleChannels(const Model& m, const Data<S>& d, Add& add) {
  using std::atan2;
  const int b = m.vehicle.bodywork;
  const int n = m.bodies[static_cast<size_t>(b)].node;
  const Mat3<S>& R = d.R[static_cast<size_t>(n)];
  const Vec3<S> w = d.Z[static_cast<size_t>(n)].template tail<3>();
  const PointMotion<S> com = pointMotion(d, n, d.c[static_cast<size_t>(b)]);
  const Vec3<S> vb = R.transpose() * com.v, ab = R.transpose() * com.a;
  add("vehicle.speed", "m/s", vb.x());
  add("vehicle.ax", "m/s²", ab.x());
  add("vehicle.ay", "m/s²", ab.y());
  add("vehicle.az", "m/s²", ab.z());
  add("vehicle.roll", "rad", bodyRoll(R));
  add("vehicle.pitch", "rad", bodyPitch(R));
  add("vehicle.yaw", "rad", S(atan2(R(1, 0), R(0, 0))));
  add("vehicle.yaw_rate", "rad/s", w.z());
  add("vehicle.sideslip", "rad", sideslip(vb));
  for (const ForceElement& e : m.forces) {
    if (e.kind != ForceElement::Kind::Tire) continue;
    const int wn = m.bodies[static_cast<size_t>(e.body_a)].node;
    if (wn < 0) continue;
    const Vec3<S> axis = R.transpose() * (d.R[static_cast<size_t>(wn)] * e.axis.cast<S>());
    const bool left = value(axis.y()) >= 0;
    add("steer." + e.name, "rad", left ? S(atan2(S(-axis.x()), axis.y())) : S(-atan2(S(-axis.x()), S(-axis.y()))));
  }
  // The whole vehicle: centre of mass of every moving body (position in ground axes, velocity
  // and acceleration Σ m a / Σ m in the intermediate axes), sideslip at it, and the sprung mass's
  // roll and pitch (mass-weighted means over VehicleInfo::sprung, relative to the intermediate axes).
  const Mat3<S> E = intermediateAxes(m, d);
  S mass(0.0);
  Vec3<S> pc = Vec3<S>::Zero(), vc = Vec3<S>::Zero(), ac = Vec3<S>::Zero();
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    const int bn = m.bodies[i].node;
    if (bn < 0) continue;
    const PointMotion<S> pm = pointMotion(d, bn, d.c[i]);
    mass += d.mass[i];
    pc += d.mass[i] * pm.p;
    vc += d.mass[i] * pm.v;
    ac += d.mass[i] * pm.a;
  }
  pc /= mass;
  const Vec3<S> vi = E.transpose() * (vc / mass), ai = E.transpose() * (ac / mass);
  const char* xyz[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) add(std::string("vehicle.cg.") + xyz[i], "m", pc(i));
  add("vehicle.cg.vx", "m/s", vi.x());
  add("vehicle.cg.vy", "m/s", vi.y());
  for (int i = 0; i < 3; ++i) add(std::string("vehicle.cg.a") + xyz[i], "m/s²", ai(i));
  add("vehicle.cg.sideslip", "rad", sideslip(vi));
  S ms(0.0), roll(0.0), pitch(0.0);
  for (int sb : m.vehicle.sprung) {
    const Mat3<S>& Rs = d.R[static_cast<size_t>(m.bodies[static_cast<size_t>(sb)].node)];
    ms += d.mass[static_cast<size_t>(sb)];
    roll += d.mass[static_cast<size_t>(sb)] * bodyRoll(Rs);
    pitch += d.mass[static_cast<size_t>(sb)] * bodyPitch(Rs);
  }
  add("vehicle.sprung.roll", "rad", S(roll / ms));
  add("vehicle.sprung.pitch", "rad", S(pitch / ms));
}

}  // namespace camber
