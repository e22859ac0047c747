#include "engine/integration/augmented_lagrangian.hpp"

#include <cmath>

#include "engine/core/errors.hpp"
#include "engine/forces/force_elements.hpp"
#include "engine/integration/simulation.hpp"

namespace camber {

AugmentedLagrangianOde::AugmentedLagrangianOde(Data<double>& d, AugmentedLagrangianOptions o) : d_(d), o_(o) {
  const Model& m = *d.model;
  for (int k = 0; k < m.nq(); ++k) (m.driven[static_cast<size_t>(k)] >= 0 ? driven_ : free_).push_back(k);
}

void AugmentedLagrangianOde::load(double t, const double* y) {
  const size_t nf = free_.size();
  for (size_t i = 0; i < nf; ++i) {
    d_.z(free_[i]) = y[i];
    d_.zd(free_[i]) = y[nf + i];
  }
  for (Eigen::Index c = 0; c < d_.xc.size(); ++c) d_.xc(c) = y[2 * nf + static_cast<size_t>(c)];
  d_.t = t;
  setDriven(d_, t);
}

void AugmentedLagrangianOde::factorize() {
  const Eigen::Index nf = static_cast<Eigen::Index>(free_.size()), nr = d_.phi.size();
  A_.resize(nf, nf);
  Phi_.resize(nr, nf);
  for (Eigen::Index j = 0; j < nf; ++j) {
    for (Eigen::Index i = 0; i < nf; ++i) A_(i, j) = d_.Mz(free_[static_cast<size_t>(i)], free_[static_cast<size_t>(j)]);
    for (Eigen::Index r = 0; r < nr; ++r) Phi_(r, j) = d_.phi_z(r, free_[static_cast<size_t>(j)]);
  }
  Eigen::MatrixXd H = A_;
  if (nr > 0) {
    const Eigen::MatrixXd PtP = Phi_.transpose() * Phi_;
    const double a = A_.diagonal().cwiseAbs().maxCoeff(), p = PtP.diagonal().maxCoeff();
    alpha_ = p > 0 ? o_.alpha * a / p : 0.0;
    H += alpha_ * PtP;
  }
  llt_.compute(H);
  if (llt_.info() != Eigen::Success)
    throw NumericalError(d_.t, "the mass matrix of the augmented Lagrangian formulation is not positive definite "
                               "(a body without mass or inertia on a free coordinate?)");
}

Eigen::VectorXd AugmentedLagrangianOde::constrainedSolve(const Eigen::VectorXd& r, const Eigen::VectorXd& e) const {
  if (e.size() == 0) return llt_.solve(r);
  const Eigen::VectorXd base = r - alpha_ * (Phi_.transpose() * e);
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(e.size());
  Eigen::VectorXd x = llt_.solve(base);
  for (int it = 0; it < o_.max_iterations; ++it) {
    lambda += alpha_ * (Phi_ * x + e);
    const Eigen::VectorXd next = llt_.solve(base - Phi_.transpose() * lambda);
    const double change = (next - x).cwiseAbs().maxCoeff();
    x = next;
    if (change <= o_.tolerance * (1.0 + x.cwiseAbs().maxCoeff())) break;
  }
  return x;
}

void AugmentedLagrangianOde::evaluateLoaded(double t) {
  positionKinematics(d_);
  evaluateConstraints(d_, true);
  bodyVelocities(d_);
  biasAccelerations(d_);
  computeForces(d_);
  treeDynamics(d_);
  factorize();
  const Eigen::Index nf = static_cast<Eigen::Index>(free_.size()), nr = d_.phi.size();
  Eigen::VectorXd r(nf);
  for (Eigen::Index i = 0; i < nf; ++i) {
    const int fi = free_[static_cast<size_t>(i)];
    double s = d_.Qz(fi);
    for (int k : driven_) s -= d_.Mz(fi, k) * d_.zdd(k);
    r(i) = s;
  }
  Eigen::VectorXd e(nr);
  if (nr > 0) {
    const Eigen::VectorXd phid = d_.phi_z * d_.zd;  // Φ̇ (driven rates included)
    e = d_.phi_bias + 2.0 * o_.xi * o_.omega * phid + o_.omega * o_.omega * d_.phi;
    for (int k : driven_) e += d_.phi_z.col(k) * d_.zdd(k);
  }
  const Eigen::VectorXd zdd = constrainedSolve(r, e);
  if (!zdd.allFinite()) throw NumericalError(t, "accelerations of the augmented Lagrangian formulation are not finite");
  for (Eigen::Index i = 0; i < nf; ++i) d_.zdd(free_[static_cast<size_t>(i)]) = zdd(i);
  ++evals_;
}

void AugmentedLagrangianOde::evaluate(double t, const double* y) {
  load(t, y);
  evaluateLoaded(t);
}

void AugmentedLagrangianOde::evaluateProjected(double t, const double* y) {
  project(t, y);
  evaluateLoaded(t);
}

void AugmentedLagrangianOde::project(double t, const double* y) {
  load(t, y);
  const Eigen::Index nf = static_cast<Eigen::Index>(free_.size());
  if (!d_.model->rows.empty()) {
    // Positions: minimum-distance (mass-metric) corrections until the closure is at rounding.
    for (int it = 0; it < 4; ++it) {
      positionKinematics(d_);
      evaluateConstraints(d_, true);
      if (d_.phi.cwiseAbs().maxCoeff() <= 1e-13) break;
      treeDynamics(d_);  // for the mass matrix only (the forces in d are not used)
      factorize();
      const Eigen::VectorXd dz = constrainedSolve(Eigen::VectorXd::Zero(nf), d_.phi);
      for (Eigen::Index i = 0; i < nf; ++i) d_.z(free_[static_cast<size_t>(i)]) += dz(i);
    }
    // Rates: the nearest (mass metric) rates that satisfy Φ_z ż = 0.
    positionKinematics(d_);
    evaluateConstraints(d_, true);
    treeDynamics(d_);
    factorize();
    const Eigen::VectorXd dzd = constrainedSolve(Eigen::VectorXd::Zero(nf), d_.phi_z * d_.zd);
    for (Eigen::Index i = 0; i < nf; ++i) d_.zd(free_[static_cast<size_t>(i)]) += dzd(i);
    positionKinematics(d_);
    evaluateConstraints(d_, true);
  }
}

void AugmentedLagrangianOde::rhs(double t, const double* y, double* ydot) {
  evaluate(t, y);
  const size_t nf = free_.size();
  for (size_t i = 0; i < nf; ++i) {
    ydot[i] = d_.zd(free_[i]);
    ydot[nf + i] = d_.zdd(free_[i]);
  }
  for (Eigen::Index c = 0; c < d_.xc.size(); ++c) ydot[2 * nf + static_cast<size_t>(c)] = d_.xc_dot(c);
}

void AugmentedLagrangianOde::errorScaleCaps(std::vector<double>& caps) const {
  caps = angleErrorCaps(*d_.model, free_, static_cast<int>(d_.xc.size()));
}

void AugmentedLagrangianOde::stateVector(std::vector<double>& y) const {
  const size_t nf = free_.size();
  y.resize(static_cast<size_t>(size()));
  for (size_t i = 0; i < nf; ++i) {
    y[i] = d_.z(free_[i]);
    y[nf + i] = d_.zd(free_[i]);
  }
  for (Eigen::Index c = 0; c < d_.xc.size(); ++c) y[2 * nf + static_cast<size_t>(c)] = d_.xc(c);
}

}  // namespace camber
