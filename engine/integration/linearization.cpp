#include "engine/integration/linearization.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "engine/multibody/semi_recursive.hpp"

namespace camber {

std::vector<LinearMode> linearModes(Data<double>& d, const SolverOptions& so, double t) {
  MultibodyOde ode(d, so);
  std::vector<double> y0;
  ode.stateVector(y0);
  const size_t n = y0.size();
  Eigen::MatrixXd J(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  std::vector<double> y = y0, fp(n), fm(n);
  for (size_t j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(y0[j]));
    y[j] = y0[j] + h;
    ode.rhs(t, y.data(), fp.data());
    y[j] = y0[j] - h;
    ode.rhs(t, y.data(), fm.data());
    y[j] = y0[j];
    for (size_t i = 0; i < n; ++i)
      J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (fp[i] - fm[i]) / (2 * h);
  }
  ode.evaluate(t, y0.data());
  Eigen::EigenSolver<Eigen::MatrixXd> es(J, true);
  const Model& m = *d.model;
  const size_t ni = d.part.indep.size();
  using C = std::complex<double>;
  const Eigen::MatrixXcd Rt = d.RtT.transpose().cast<C>();
  std::vector<LinearMode> out;
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) {
    const C lam = es.eigenvalues()(k);
    if (lam.imag() <= 1e-9 * std::max(1.0, std::abs(lam))) continue;
    LinearMode md;
    md.eigenvalue = lam;
    md.frequency_hz = std::abs(lam) / (2 * M_PI);
    md.damped_hz = lam.imag() / (2 * M_PI);
    md.damping_ratio = -lam.real() / std::abs(lam);
    // Modal velocities of all joint coordinates, then of every body.
    const Eigen::VectorXcd zd = Rt * es.eigenvectors().col(k).head(static_cast<Eigen::Index>(ni));
    double total = 0, best = -1;
    Eigen::Matrix<C, 6, 1> best_twist = Eigen::Matrix<C, 6, 1>::Zero();
    for (size_t i = 0; i < m.bodies.size(); ++i) {
      const int nd = m.bodies[i].node;
      if (nd < 0) continue;
      Eigen::Matrix<C, 6, 1> Z = Eigen::Matrix<C, 6, 1>::Zero();
      for (int j : m.nodes[static_cast<size_t>(nd)].path) Z += d.b[static_cast<size_t>(j)].cast<C>() * zd(j);
      const Eigen::Matrix<double, 6, 6> Mb = bodyInertia(d.mass[i], d.c[i], d.J[i]);
      const double e = (Z.adjoint() * Mb.cast<C>() * Z)(0).real();
      total += e;
      if (e > best) {
        best = e;
        md.body = m.bodies[i].name;
        // Centre-of-mass velocity and angular velocity in the body's axes.
        const Eigen::Matrix3cd Rb = d.R[static_cast<size_t>(nd)].cast<C>();
        const Eigen::Vector3cd w = Z.tail<3>();
        const Eigen::Vector3cd v = Z.head<3>() + w.cross(d.c[i].cast<C>());
        best_twist << Rb.transpose() * v, Rb.transpose() * w;
      }
    }
    md.body_share = total > 0 ? best / total : 0.0;
    static const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    Eigen::Index arg = 0;
    best_twist.cwiseAbs().maxCoeff(&arg);
    md.motion = names[arg];
    out.push_back(md);
  }
  std::sort(out.begin(), out.end(), [](const LinearMode& a, const LinearMode& b) { return a.frequency_hz < b.frequency_hz; });
  return out;
}

}  // namespace camber
