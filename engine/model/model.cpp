#include "engine/model/model.hpp"

#include "engine/model/time_function.hpp"

namespace camber {

int Model::findBody(const std::string& n) const {
  if (n == "ground") return -1;
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == n) return static_cast<int>(i);
  return -2;
}

int Model::findParameter(const std::string& n) const {
  for (size_t i = 0; i < parameters.size(); ++i)
    if (parameters[i].name == n) return static_cast<int>(i);
  return -1;
}

std::string Model::coordName(int k) const {
  const Node& nd = nodes[static_cast<size_t>(k)];
  const Joint& j = joints[static_cast<size_t>(nd.joint)];
  for (size_t i = 0; i < j.coords.size(); ++i)
    if (j.coords[i] == k) return j.name + "." + j.coord_names[i];
  return j.name + ".?";
}

void Model::setParameter(int index, double value) {
  parameters[static_cast<size_t>(index)].value = value;
}

void prepareSpline(TimeFunction& fn) {
  const size_t n = fn.times.size();
  fn.spline_m.assign(n, 0.0);
  if (!fn.cubic || n < 3) return;
  // Tridiagonal system for the interior second derivatives (natural end conditions).
  std::vector<double> c(n, 0.0), d(n, 0.0);
  for (size_t i = 1; i + 1 < n; ++i) {
    const double h0 = fn.times[i] - fn.times[i - 1], h1 = fn.times[i + 1] - fn.times[i];
    const double a = h0 / 6, b = (h0 + h1) / 3, cc = h1 / 6;
    const double r = (fn.values[i + 1] - fn.values[i]) / h1 - (fn.values[i] - fn.values[i - 1]) / h0;
    const double den = b - a * c[i - 1];
    c[i] = cc / den;
    d[i] = (r - a * d[i - 1]) / den;
  }
  for (size_t i = n - 2; i >= 1; --i) {
    fn.spline_m[i] = d[i] - c[i] * fn.spline_m[i + 1];
    if (i == 1) break;
  }
}

int Model::extraStates() const {
  int n = static_cast<int>(controllers.size());
  for (const ForceElement& e : forces)
    if (e.kind == ForceElement::Kind::Tire && e.relaxation) n += 2;
  for (const Driver& d : drivers)
    if (d.follower) n += 2;
  return n;
}

void Model::indexTireStates() {
  int k = static_cast<int>(controllers.size());
  for (ForceElement& e : forces) {
    e.state = -1;
    if (e.kind == ForceElement::Kind::Tire && e.relaxation) {
      e.state = k;
      k += 2;
    }
  }
  for (Driver& d : drivers) {
    d.state = -1;
    if (d.follower) {
      d.state = k;
      k += 2;
    }
  }
}

}  // namespace camber
