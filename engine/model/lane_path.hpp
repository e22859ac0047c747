#pragma once
// The reference path of a closed-loop steering driver (Model::LanePath): y_ref(x) and its slope,
// for any scalar type (the driver's command is differentiated with the rest of the model).
#include "engine/core/scalar.hpp"
#include "engine/model/model.hpp"

namespace camber {

template <class S>
struct PathValue {
  S y, dy;  // y_ref [m] and dy_ref/dx [-]
};

// Quintic smoothstep from 0 at u <= 0 to 1 at u >= 1 (C2), with its derivative in u.
template <class S>
PathValue<S> smoothstep(const S& u) {
  if (value(u) <= 0) return {S(0), S(0)};
  if (value(u) >= 1) return {S(1), S(0)};
  const S u2 = u * u, u3 = u2 * u;
  return {S(u3 * (S(10) - S(15) * u + S(6) * u2)), S(S(30) * u2 * (S(1) - S(2) * u + u2))};
}

template <class S>
PathValue<S> laneOffset(const LanePath& p, const S& x) {
  const double a = p.x0 + p.l1, b = a + p.l2, c = b + p.l3, e = c + p.l4;
  if (value(x) < b) {
    const PathValue<S> s = smoothstep(S((x - a) / p.l2));
    return {S(p.offset * s.y), S(p.offset * s.dy / p.l2)};
  }
  const PathValue<S> s = smoothstep(S((x - c) / p.l4));
  (void)e;
  return {S(p.offset * (S(1) - s.y)), S(-p.offset * s.dy / p.l4)};
}

}  // namespace camber
