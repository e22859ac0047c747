#include "engine/optimization/iso2631.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

namespace camber::iso2631 {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// One second-order section (b2 s² + b1 s + b0) / (s² + a1 s + a0).
struct Section {
  double b2, b1, b0, a1, a0;
};

std::vector<Section> sections(Weighting w) {
  const double q1 = 1.0 / std::sqrt(2.0);
  const double w1 = kTwoPi * 0.4, w2 = kTwoPi * 100.0;
  std::vector<Section> s;
  s.push_back({1.0, 0.0, 0.0, w1 / q1, w1 * w1});  // high pass, band limiting
  s.push_back({0.0, 0.0, w2 * w2, w2 / q1, w2 * w2});  // low pass, band limiting
  // Acceleration-velocity transition (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²).
  const double f34 = w == Weighting::Wk ? 12.5 : 2.0, q4 = 0.63;
  const double w3 = kTwoPi * f34, w4 = kTwoPi * f34;
  s.push_back({0.0, w4 * w4 / w3, w4 * w4, w4 / q4, w4 * w4});
  if (w == Weighting::Wk) {
    // Upward step (s² + ω5 s/Q5 + ω5²) / (s² + ω6 s/Q6 + ω6²): gain (f5/f6)² = 0.50 below it, 1 above.
    const double w5 = kTwoPi * 2.37, w6 = kTwoPi * 3.35, q5 = 0.91, q6 = 0.91;
    s.push_back({1.0, w5 / q5, w5 * w5, w6 / q6, w6 * w6});
  }
  return s;
}

}  // namespace

const char* name(Weighting w) { return w == Weighting::Wk ? "Wk" : "Wd"; }

std::complex<double> response(Weighting w, double f) {
  const std::complex<double> s(0.0, kTwoPi * f);
  std::complex<double> h(1.0, 0.0);
  for (const Section& q : sections(w)) h *= (q.b2 * s * s + q.b1 * s + q.b0) / (s * s + q.a1 * s + q.a0);
  return h;
}

struct Filter::Impl {
  Eigen::MatrixXd A, B, C, D;
  // Discretisation for the last step length h: x+ = Φ x + Γ1 u_k + Γ2 (u_k+1 - u_k).
  double h = -1.0;
  Eigen::MatrixXd Phi, G1, G2;
};

Filter::Filter(Weighting w) : p_(std::make_unique<Impl>()) {
  // Series connection of the sections, each in controllable canonical form.
  Eigen::MatrixXd A(0, 0), B(0, 1), C(1, 0), D = Eigen::MatrixXd::Identity(1, 1);
  for (const Section& q : sections(w)) {
    Eigen::Matrix2d a;
    a << 0.0, 1.0, -q.a0, -q.a1;
    const Eigen::Vector2d b(0.0, 1.0);
    const Eigen::RowVector2d c(q.b0 - q.b2 * q.a0, q.b1 - q.b2 * q.a1);
    const double d = q.b2;
    const Eigen::Index n = A.rows();
    Eigen::MatrixXd An = Eigen::MatrixXd::Zero(n + 2, n + 2), Bn(n + 2, 1), Cn(1, n + 2);
    An.topLeftCorner(n, n) = A;
    An.bottomLeftCorner(2, n) = b * C;
    An.bottomRightCorner(2, 2) = a;
    Bn.topRows(n) = B;
    Bn.bottomRows(2) = b * D;
    Cn.leftCols(n) = d * C;
    Cn.rightCols(2) = c;
    A = An;
    B = Bn;
    C = Cn;
    D = d * D;
  }
  p_->A = A;
  p_->B = B;
  p_->C = C;
  p_->D = D;
}

Filter::~Filter() = default;

std::vector<double> Filter::apply(const std::vector<double>& t, const std::vector<double>& u) {
  if (t.size() != u.size()) throw std::invalid_argument("iso2631::Filter: times and samples differ in length");
  std::vector<double> y(u.size());
  if (u.empty()) return y;
  Impl& p = *p_;
  const Eigen::Index n = p.A.rows();
  // Steady state of the constant input u0: 0 = A x + B u0.
  Eigen::VectorXd x = -p.A.partialPivLu().solve(p.B * u[0]);
  auto out = [&](size_t k) { y[k] = (p.C * x)(0) + p.D(0, 0) * u[k]; };
  out(0);
  for (size_t k = 0; k + 1 < u.size(); ++k) {
    const double h = t[k + 1] - t[k];
    if (!(h > 0)) throw std::invalid_argument("iso2631::Filter: sample times must increase strictly");
    if (std::abs(h - p.h) > 1e-12 * h) {
      // exp([[A, B, 0], [0, 0, 1/h], [0, 0, 0]] h) = [[Φ, Γ1, Γ2], ...].
      Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 2, n + 2);
      M.topLeftCorner(n, n) = p.A * h;
      M.block(0, n, n, 1) = p.B * h;
      M(n, n + 1) = 1.0;
      const Eigen::MatrixXd E = M.exp();
      p.Phi = E.topLeftCorner(n, n);
      p.G1 = E.block(0, n, n, 1);
      p.G2 = E.block(0, n + 1, n, 1);
      p.h = h;
    }
    x = p.Phi * x + p.G1 * u[k] + p.G2 * (u[k + 1] - u[k]);
    out(k + 1);
  }
  return y;
}

namespace {
// ∫ f dt by the trapezoidal rule on the samples.
template <class F>
double integral(const std::vector<double>& t, F&& f) {
  double s = 0;
  for (size_t k = 0; k + 1 < t.size(); ++k) s += 0.5 * (t[k + 1] - t[k]) * (f(k) + f(k + 1));
  return s;
}
double span(const std::vector<double>& t) {
  if (t.size() < 2 || !(t.back() > t.front())) throw std::invalid_argument("iso2631: a record needs two or more samples over a positive duration");
  return t.back() - t.front();
}
}  // namespace

double rms(const std::vector<double>& t, const std::vector<double>& a) {
  const double T = span(t);
  return std::sqrt(integral(t, [&](size_t k) { return a[k] * a[k]; }) / T);
}

double vdv(const std::vector<double>& t, const std::vector<double>& a) {
  span(t);
  return std::pow(integral(t, [&](size_t k) { return a[k] * a[k] * a[k] * a[k]; }), 0.25);
}

double rmsDerivative(const std::vector<double>& t, const std::vector<double>& a, const std::vector<double>& da) {
  const double r = rms(t, a);
  if (r == 0) return 0;
  return integral(t, [&](size_t k) { return a[k] * da[k]; }) / (span(t) * r);
}

double vdvDerivative(const std::vector<double>& t, const std::vector<double>& a, const std::vector<double>& da) {
  const double v = vdv(t, a);
  if (v == 0) return 0;
  return integral(t, [&](size_t k) { return a[k] * a[k] * a[k] * da[k]; }) / (v * v * v);
}

}  // namespace camber::iso2631
