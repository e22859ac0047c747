#include "engine/model/model.hpp"

#include "engine/core/errors.hpp"
#include "engine/model/time_function.hpp"

#include <cmath>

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
  if (hasParametricGeometry()) refreshGeometry();
}

bool parametric(const Real3& r) { return r[0].parametric() || r[1].parametric() || r[2].parametric(); }

ExprPtr toExpr(const Real& r) {
  if (r.expr) return r.expr;
  if (r.param >= 0) return exprParam(r.param);
  return exprConst(r.value);
}

Real distanceReal(const Real3& a, const Real3& b) {
  Real out;
  if (!parametric(a) && !parametric(b)) {
    out.value = Eigen::Vector3d(b[0].value - a[0].value, b[1].value - a[1].value, b[2].value - a[2].value).norm();
    return out;
  }
  ExprPtr sum;
  for (int i = 0; i < 3; ++i) {
    ExprPtr d = exprBinary(Expr::Op::Sub, toExpr(b[static_cast<size_t>(i)]), toExpr(a[static_cast<size_t>(i)]));
    auto sq = std::make_shared<Expr>();
    sq->op = Expr::Op::Pow;
    sq->c = 2.0;
    sq->a = d;
    sum = sum ? exprBinary(Expr::Op::Add, sum, sq) : ExprPtr(sq);
  }
  out.expr = exprUnary(Expr::Op::Sqrt, sum);
  double v2 = 0;
  for (size_t i = 0; i < 3; ++i) v2 += (b[i].value - a[i].value) * (b[i].value - a[i].value);
  out.value = std::sqrt(v2);
  return out;
}

double Model::valueOf(const Real& r) const {
  if (r.param >= 0) return parameters[static_cast<size_t>(r.param)].value;
  if (!r.expr) return r.value;
  std::vector<double> v;
  v.reserve(parameters.size());
  for (const Parameter& p : parameters) v.push_back(p.value);
  return evaluate(*r.expr, v);
}

Eigen::Vector3d Model::valueOf(const Real3& r) const { return {valueOf(r[0]), valueOf(r[1]), valueOf(r[2])}; }

Eigen::Matrix3d jointFrameAbout(const Eigen::Vector3d& z, const Eigen::Vector3d* x_hint) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  if (x_hint) x = *x_hint - z * z.dot(*x_hint);
  if (!(x.norm() >= 1e-6)) {
    x = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    x = x - z * z.dot(x);
  }
  x.normalize();
  Eigen::Matrix3d F;
  F.col(0) = x;
  F.col(1) = z.cross(x);
  F.col(2) = z;
  return F;
}

bool Model::hasParametricGeometry() const {
  for (const Joint& j : joints)
    if (j.parametric || j.axis_parametric) return true;
  for (const ConstraintRow& r : rows)
    if (r.parametric) return true;
  for (const ForceElement& e : forces)
    if (e.parametric) return true;
  return false;
}

void Model::refreshGeometry() {
  for (size_t i = 0; i < joints.size(); ++i) {
    Joint& j = joints[i];
    if (j.parametric) j.point = valueOf(j.point_r);
    if (!j.axis_parametric) continue;
    // The frame about the new axis, its x the old one made perpendicular to it.
    const Eigen::Vector3d a = valueOf(j.axis_r);
    if (!(a.norm() > 1e-12))
      throw InputError(file, "/joints/" + std::to_string(i) + "/axis",
                       "the axis of joint \"" + j.name + "\" is the zero vector at the parameters' current values");
    const Eigen::Vector3d x = j.frame.col(0);
    j.frame = jointFrameAbout(a.normalized(), &x);
  }
  for (Node& n : nodes) {
    if (n.parametric) n.point = valueOf(n.point_r);
    // A revolute or prismatic joint's one mobility is about its frame's z.
    if (n.axis_parametric) n.axis = joints[static_cast<size_t>(n.joint)].frame.col(2);
  }
  for (ConstraintRow& r : rows) {
    if (!r.parametric) continue;
    r.pa = valueOf(r.pa_r);
    r.pb = valueOf(r.pb_r);
    if (r.kind == ConstraintRow::Kind::Distance) r.length.value = valueOf(r.length);
  }
  for (ForceElement& e : forces) {
    if (!e.parametric) continue;
    e.pa = valueOf(e.pa_r);
    e.pb = valueOf(e.pb_r);
    e.free_length.value = valueOf(e.free_length);
  }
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
