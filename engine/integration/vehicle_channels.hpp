#pragma once
// Vehicle channels (ISO 8855) of a model with a vehicle block, for any scalar type (double for
// the recorded channels, ADOL-C's traceless type for their sensitivities): bodywork speed,
// accelerations of its centre of mass in its own axes (kinematic, without gravity), attitude
// (yaw-pitch-roll of its frame), yaw rate, sideslip, road-wheel steer angles relative to the
// bodywork, and the tire forces. Needs a full evaluation (accelerations in d.zdd).
#include <cmath>
#include <string>

#include "engine/core/scalar.hpp"
#include "engine/multibody/data.hpp"
#include "engine/tires/pac2002.hpp"

namespace camber {

// Acceleration of node n: A0_n + Σ_{j on its path} b_j z̈_j.
template <class S>
Vec6<S> nodeAcceleration(const Data<S>& d, int n) {
  Vec6<S> A = d.A0[static_cast<size_t>(n)];
  for (int j : d.model->nodes[static_cast<size_t>(n)].path) A += d.b[static_cast<size_t>(j)] * d.zdd(j);
  return A;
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
  using std::asin;
  using std::atan2;
  const int b = m.vehicle.bodywork;
  const int n = m.bodies[static_cast<size_t>(b)].node;
  const Mat3<S>& R = d.R[static_cast<size_t>(n)];
  const Vec6<S>& Z = d.Z[static_cast<size_t>(n)];
  const Vec6<S> A = nodeAcceleration(d, n);
  const Vec3<S> c = d.c[static_cast<size_t>(b)];
  const Vec3<S> w = Z.template tail<3>();
  const Vec3<S> v = Z.template head<3>() + w.cross(c);
  const Vec3<S> a = A.template head<3>() + A.template tail<3>().cross(c) + w.cross(v);
  const Vec3<S> vb = R.transpose() * v, ab = R.transpose() * a;
  add("vehicle.speed", "m/s", vb.x());
  add("vehicle.ax", "m/s²", ab.x());
  add("vehicle.ay", "m/s²", ab.y());
  add("vehicle.az", "m/s²", ab.z());
  add("vehicle.roll", "rad", S(atan2(R(2, 1), R(2, 2))));
  // |R(2,0)| < 1 except for a vertical bodywork; asin is taken unclamped otherwise.
  add("vehicle.pitch", "rad", std::abs(value(R(2, 0))) < 1.0 ? S(-asin(R(2, 0))) : S(value(R(2, 0)) > 0 ? -M_PI / 2 : M_PI / 2));
  add("vehicle.yaw", "rad", S(atan2(R(1, 0), R(0, 0))));
  add("vehicle.yaw_rate", "rad/s", w.z());
  const S vx = value(vb.x()) >= 1e-9 ? vb.x() : (value(vb.x()) <= -1e-9 ? S(-vb.x()) : S(1e-9));
  add("vehicle.sideslip", "rad", S(atan2(vb.y(), vx)));
  for (const ForceElement& e : m.forces) {
    if (e.kind != ForceElement::Kind::Tire) continue;
    const int wn = m.bodies[static_cast<size_t>(e.body_a)].node;
    if (wn < 0) continue;
    const Vec3<S> axis = R.transpose() * (d.R[static_cast<size_t>(wn)] * e.axis.cast<S>());
    const bool left = value(axis.y()) >= 0;
    add("steer." + e.name, "rad", left ? S(atan2(S(-axis.x()), axis.y())) : S(-atan2(S(-axis.x()), S(-axis.y()))));
  }
}

}  // namespace camber
