#pragma once
// Evaluation of TimeFunction (drivers and applied loads): value and its first two time
// derivatives, templated on the scalar so that parameter-valued amplitudes differentiate.
#include <algorithm>
#include <cmath>

#include "engine/model/model.hpp"

namespace camber {

template <class S>
struct TimeValue {
  S f, df, ddf;
};

// Natural cubic spline second derivatives for a table (done once at load time).
void prepareSpline(TimeFunction& fn);

template <class S, class Resolve>
TimeValue<S> evaluate(const TimeFunction& fn, double t, const Resolve& val) {
  using std::sin;
  using std::cos;
  constexpr double kTwoPi = 6.283185307179586;
  switch (fn.kind) {
    case TimeFunction::Kind::Constant:
      return {val(fn.a), S(0), S(0)};
    case TimeFunction::Kind::Ramp: {
      // Quintic smoothstep s(u) = 10u³ - 15u⁴ + 6u⁵ on u = (t - t0)/T, C2 at both ends.
      const S a = val(fn.a), b = val(fn.b), t0 = val(fn.t0), T = val(fn.duration);
      const S u = (S(t) - t0) / T;
      const double uv = (t - fn.t0.value) / fn.duration.value;
      if (uv <= 0.0) return {a, S(0), S(0)};
      if (uv >= 1.0) return {b, S(0), S(0)};
      const S u2 = u * u, u3 = u2 * u;
      const S s = u3 * (S(10) - S(15) * u + S(6) * u2);
      const S ds = S(30) * u2 * (S(1) - S(2) * u + u2);
      const S dds = S(60) * u * (S(1) - S(3) * u + S(2) * u2);
      return {a + (b - a) * s, (b - a) * ds / T, (b - a) * dds / (T * T)};
    }
    case TimeFunction::Kind::Sine: {
      const S a = val(fn.a), b = val(fn.b), t0 = val(fn.t0), fr = val(fn.frequency);
      if (t < fn.t0.value) return {a, S(0), S(0)};
      const S w = S(kTwoPi) * fr;
      const S ph = w * (S(t) - t0);
      return {a + b * sin(ph), b * w * cos(ph), -b * w * w * sin(ph)};
    }
    case TimeFunction::Kind::Table: {
      const auto& T = fn.times;
      const auto& V = fn.values;
      if (t <= T.front()) return {S(V.front()), S(0), S(0)};
      if (t >= T.back()) return {S(V.back()), S(0), S(0)};
      const size_t i = static_cast<size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin()) - 1;
      const double h = T[i + 1] - T[i];
      const double u = (t - T[i]) / h;
      if (!fn.cubic) return {S(V[i] + u * (V[i + 1] - V[i])), S((V[i + 1] - V[i]) / h), S(0)};
      // Natural cubic spline in the standard second-derivative form.
      const double m0 = fn.spline_m[i], m1 = fn.spline_m[i + 1];
      const double A = 1 - u, B = u;
      const double f = A * V[i] + B * V[i + 1] + ((A * A * A - A) * m0 + (B * B * B - B) * m1) * h * h / 6;
      const double df = (V[i + 1] - V[i]) / h - (3 * A * A - 1) / 6 * h * m0 + (3 * B * B - 1) / 6 * h * m1;
      const double ddf = A * m0 + B * m1;
      return {S(f), S(df), S(ddf)};
    }
  }
  return {S(0), S(0), S(0)};
}

}  // namespace camber
