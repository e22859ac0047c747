#include "engine/sensitivity/direct_differentiation.hpp"

#include "engine/sensitivity/ranking.hpp"

#include <algorithm>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <type_traits>

#include "engine/core/adolc_eigen.hpp"
#include "engine/core/forward_ad.hpp"

#include <Eigen/LU>
#include "engine/core/errors.hpp"
#include "engine/core/quiet_stderr.hpp"
#include "engine/core/row_kernels.hpp"
#include "engine/forces/force_elements.hpp"
#include "engine/integration/equilibrium.hpp"
#include "engine/integration/vehicle_channels.hpp"
#include "engine/sensitivity/taped_rhs.hpp"

namespace camber {
namespace {

// adtl::setNumDir prints a warning on every call; the number of directions is set once per run,
// before any traceless adouble exists, so the warning carries no information here.
void setDirections(size_t n) {
  QuietStderr quiet;
  adtl::setNumDir(n);
}

using AD = adtl::adouble;

// A forward-mode workspace: the model data in scalar A and the seeded independent state.
template <class A>
struct Workspace {
  explicit Workspace(const Model& m) : a(m) {}
  Data<A> a;
  std::vector<A> zi, zdi;
  // (Fixed-width forward types) the parameters, values and seeds, that a's constants were last
  // resolved from: a run seeds the same ones at nearly every evaluation.
  std::vector<A> resolved_params;
};

// Whether two lists of fixed-width forward scalars hold the same bits, values and directions.
template <class A>
bool sameBits(const std::vector<A>& x, const std::vector<A>& y) {
  if (x.size() != y.size()) return false;
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::memcmp(&x[i].value(), &y[i].value(), sizeof(double)) != 0) return false;
    if (std::memcmp(x[i].derivatives().data(), y[i].derivatives().data(), sizeof(double) * static_cast<size_t>(x[i].derivatives().size())) != 0)
      return false;
  }
  return true;
}

// The multibody ODE with its sensitivity right-hand side by forward-mode AD of the same model
// code: Eigen's fixed-width AutoDiffScalar (forward_ad.hpp) on the default path, in chunks of
// directions (chunks()); ADOL-C's traceless vector mode (one direction per parameter)
// for FullAD, and ADOL-C tapes for Tape.
class SensitivityOde : public MultibodyOde {
 public:
  SensitivityOde(Data<double>& d, SolverOptions so, std::vector<int> params, SensitivityMethod method,
                 SensitivityResult& out)
      : MultibodyOde(d, so), d_(d), params_(std::move(params)), ad_(*d.model), fwd_(*d.model), narrow_(*d.model), method_(method),
        out_(out), tape_(*d.model, params_, 7) {}
  ~SensitivityOde() override {
    out_.tapes = tape_.tapes();
    out_.tape_replays = tape_.replays();
    out_.tape_rejections = tape_.rejections();
  }

  void sensitivityRhs(int ns, double t, const double* y, const double*, const double* const* s,
                      double* const* sdot) override {
    if (method_ != SensitivityMethod::Tape) return directional(t, y, s, true, sdot, ns);
    // A replay of the current tape if it is valid at (t, y), else a new tape recorded here.
    std::vector<double> f;
    doubleRhs(t, y, f);
    if (tape_.replay(y, f.data(), s, true, sdot, ns)) return;
    tape_.record(d_, t);
    if (!tape_.replay(y, f.data(), s, true, sdot, ns))
      throw NumericalError(t, "the ADOL-C tape recorded at this state does not reproduce its double evaluation");
  }

  // Directional derivatives of ẏ = f(t, y; b): out_j = (∂f/∂y) s_j (+ ∂f/∂b_j when
  // seed_params, direction j then belonging to parameter j), for the first `ns` directions
  // (at most the run's number of parameters when seed_params).
  void directional(double t, const double* y, const double* const* s, bool seed_params, double* const* sdot,
                   int ns) {
    if (method_ == SensitivityMethod::FullAD) {
      kinematics(t, y);  // converged dependent coordinates of the double model at (t, y)
      seed(ad_, s, seed_params, 0, ns);
      ad_.a.lu_value = nullptr;
      ad_.a.phi_z_value = nullptr;
      evaluateMotion(ad_.a, t, ad_.zi.data(), ad_.zdi.data());
      extract(ad_.a, s, sdot, 0, ns);
      return;
    }
    if (!holdsEvaluation(t, y)) evaluate(t, y);  // double: z̈_i and the Cholesky factor of M̂ at (t, y)
    chunks(ns, [&](auto& w, int c0, int cols) {
      seed(w, s, seed_params, c0, cols);
      implicitDynamics(w, t, cols, false);  // ṡ needs z̈_i's derivatives only
      extract(w.a, s, sdot, c0, cols);
    });
  }

  // ∂f/∂y for the Newton matrix, from the same AD evaluation as the sensitivity right-hand
  // side: unit seeds on the state (the wide type's chunks: the state has more than 4 components).
  bool providesJacobian() const override { return true; }
  void jacobian(double t, const double* y, double* jac, const JacobianContext&) override {
    const size_t n = static_cast<size_t>(size());
    const size_t chunk = method_ == SensitivityMethod::FullAD ? params_.size() : n;  // FullAD: ADOL-C's directions
    seeds_.assign(chunk, std::vector<double>(n, 0.0));
    cols_.assign(chunk, std::vector<double>(n, 0.0));
    std::vector<const double*> sp;
    std::vector<double*> op;
    for (size_t j = 0; j < chunk; ++j) {
      sp.push_back(seeds_[j].data());
      op.push_back(cols_[j].data());
    }
    for (size_t c0 = 0; c0 < n; c0 += chunk) {
      const size_t cols = std::min(chunk, n - c0);
      for (size_t c = 0; c < cols; ++c) {
        std::fill(seeds_[c].begin(), seeds_[c].end(), 0.0);
        seeds_[c][c0 + c] = 1.0;
      }
      directional(t, y, sp.data(), false, op.data(), static_cast<int>(cols));
      for (size_t c = 0; c < cols; ++c) std::copy(cols_[c].begin(), cols_[c].end(), jac + (c0 + c) * n);
    }
  }

  // Sensitivities of every coordinate and rate (dz[j], dzd[j], size nq) at the state of `d`
  // (positions and velocities evaluated in double at t on the current partition), from the
  // independent states' sensitivities s: the AD position and velocity problems with the double
  // factorization of Φ_d give dz_d = -Φ_d⁻¹ (Φ_i dz_i + Φ_b) and, at velocity level,
  // dż_d = -Φ_d⁻¹ (Φ_i dż_i + Φ_k dż_k + dΦ_z ż); driven coordinates from their functions.
  void coordinateSensitivities(double t, const std::vector<std::vector<double>>& s,
                               std::vector<std::vector<double>>& dz, std::vector<std::vector<double>>& dzd) {
    std::vector<const double*> ptr;
    for (const auto& v : s) ptr.push_back(v.data());
    const int ns = static_cast<int>(params_.size());
    const size_t nq = static_cast<size_t>(d_.z.size());
    dz.assign(static_cast<size_t>(ns), std::vector<double>(nq));
    dzd.assign(static_cast<size_t>(ns), std::vector<double>(nq));
    chunks(ns, [&](auto& w, int c0, int cols) {
      seed(w, ptr.data(), true, c0, cols);
      positionVelocityStages(w, t);
      for (int jj = 0; jj < cols; ++jj)
        for (size_t k = 0; k < nq; ++k) {
          dz[static_cast<size_t>(c0 + jj)][k] = derivative(w.a.z(static_cast<Eigen::Index>(k)), jj);
          dzd[static_cast<size_t>(c0 + jj)][k] = derivative(w.a.zd(static_cast<Eigen::Index>(k)), jj);
        }
    });
  }

  // The partition of `d` changed: a tape recorded on the old one is of no further use.
  void partitionChanged() { tape_.invalidate(); }

  // Full AD evaluation at an output: the state of `d` (already evaluated) and sensitivities s;
  // visit(data, c0, cols) for each chunk of directions, direction jj of `data` belonging to
  // parameter c0 + jj.
  template <class Visit>
  void evaluateAt(double t, const std::vector<std::vector<double>>& s, Visit&& visit) {
    std::vector<const double*> ptr;
    for (const auto& v : s) ptr.push_back(v.data());
    const int ns = static_cast<int>(params_.size());
    if (method_ == SensitivityMethod::FullAD) {
      seed(ad_, ptr.data(), true, 0, ns);
      ad_.a.lu_value = nullptr;
      ad_.a.phi_z_value = nullptr;
      evaluateMotion(ad_.a, t, ad_.zi.data(), ad_.zdi.data());
      visit(ad_.a, 0, ns);
      return;
    }
    chunks(ns, [&](auto& w, int c0, int cols) {
      seed(w, ptr.data(), true, c0, cols);
      implicitDynamics(w, t, cols, true);
      visit(w.a, c0, cols);
    });
  }

 private:
  // f(workspace, c0, cols) for each chunk of the first ns directions: the narrow type for at
  // most kForwardDirectionsNarrow of them, else chunks of the wide one.
  template <class F>
  void chunks(int ns, F&& f) {
    if (ns <= kForwardDirectionsNarrow) {
      f(narrow_, 0, ns);
      return;
    }
    for (int c0 = 0; c0 < ns; c0 += kForwardDirections) f(fwd_, c0, std::min(kForwardDirections, ns - c0));
  }

  // The AD position and velocity stages at the seeded independent state (w.zi, w.zdi): the
  // dependent coordinates and rates with their derivatives, every solve with Φ_d in double.
  template <class A>
  void positionVelocityStages(Workspace<A>& w, double t) {
    Data<A>& a = w.a;
    a.lu_value = &d_.lu_dep;
    a.phi_z_value = &d_.phi_z;
    const auto& ind = d_.part.indep;
    for (size_t i = 0; i < ind.size(); ++i) {
      a.z(ind[i]) = w.zi[i];
      a.zd(ind[i]) = w.zdi[i];
    }
    solvePosition(a, t);
    solveVelocity(a);
  }

  // Position, velocity and force stages in AD; accelerations by the implicit function theorem
  // on Maggi's equations: G(z̈_i, y, b) = Rᵀ (M z̈ - Q) = 0, so dz̈_i = -M̂⁻¹ dG with M̂ = Rᵀ M R
  // factorized by the double evaluation at the same state and dG from AD at the double z̈_i
  // (maggiResidual: recursive inverse dynamics, no dense AD linear algebra). With
  // `dependent_accelerations` the dependent accelerations' derivatives then follow from the
  // acceleration constraints (the outputs' channels read them); without, only z̈_i's are set
  // (all the sensitivity right-hand side and the Jacobian read: the controller and relaxation
  // rates come from the force stage, before the accelerations).
  template <class A>
  void implicitDynamics(Workspace<A>& w, double t, int cols, bool dependent_accelerations) {
    positionVelocityStages(w, t);
    Data<A>& a = w.a;
    biasAccelerations(a);
    computeForces(a);
    const Eigen::Index ni = static_cast<Eigen::Index>(d_.part.indep.size());
    VecX<A> zdd_i(ni);
    for (Eigen::Index i = 0; i < ni; ++i) zdd_i(i) = d_.zdd_i(i);
    accelerationsFrom(a, zdd_i);
    const VecX<A> G = maggiResidual(a);
    // dz̈_i = M̂⁻¹ (-dG): row i of dz holds z̈_i's directions, substituted along whole rows with
    // the double Cholesky factor (rowops; Eigen's blocked solve of 20 right-hand sides was 8 times
    // the instructions).
    rowops::RowMatrix dz(ni, cols);
    for (Eigen::Index i = 0; i < ni; ++i)
      for (int j = 0; j < cols; ++j) dz(i, j) = -derivative(G(i), j);
    rowops::lltSolveRowsInPlace(d_.llt.matrixLLT(), dz.data(), cols);
    for (int j = 0; j < cols; ++j)
      for (Eigen::Index i = 0; i < ni; ++i) setDerivative(zdd_i(i), j, dz(i, j));
    if (dependent_accelerations) accelerationsFrom(a, zdd_i);
    else a.zdd_i = zdd_i;
  }

  // sdot[c0 + jj] = [s(ż part); dz̈_i; dẋ_c] from direction jj of `a`.
  template <class A>
  void extract(const Data<A>& a, const double* const* s, double* const* sdot, int c0, int cols) const {
    const size_t ni = d_.part.indep.size();
    for (int jj = 0; jj < cols; ++jj) {
      const size_t j = static_cast<size_t>(c0 + jj);
      for (size_t i = 0; i < ni; ++i) {
        sdot[j][i] = s[j][ni + i];
        sdot[j][ni + i] = derivative(a.zdd_i(static_cast<Eigen::Index>(i)), jj);
      }
      for (Eigen::Index c = 0; c < a.xc.size(); ++c)
        sdot[j][2 * ni + static_cast<size_t>(c)] = derivative(a.xc_dot(c), jj);
    }
  }

  // Copy the double state into the AD workspace and seed directions jj < cols: direction jj
  // carries s[c0 + jj] on the independent states and, with seed_params, the unit vector of
  // parameter c0 + jj. Further directions of a fixed-width type stay zero.
  template <class A>
  void seed(Workspace<A>& w, const double* const* s, bool seed_params, int c0, int cols) {
    const size_t ni = d_.part.indep.size();
    Data<A>& a = w.a;
    a.part = d_.part;
    for (Eigen::Index k = 0; k < d_.z.size(); ++k) {
      a.z(k) = d_.z(k);
      a.zd(k) = d_.zd(k);
    }
    w.zi.assign(ni, A(0.0));
    w.zdi.assign(ni, A(0.0));
    for (size_t i = 0; i < ni; ++i) {
      w.zi[i] = d_.z(d_.part.indep[i]);
      w.zdi[i] = d_.zd(d_.part.indep[i]);
      for (int jj = 0; jj < cols; ++jj) {
        setDerivative(w.zi[i], jj, s[c0 + jj][i]);
        setDerivative(w.zdi[i], jj, s[c0 + jj][ni + i]);
      }
    }
    for (Eigen::Index c = 0; c < d_.xc.size(); ++c) {
      a.xc(c) = d_.xc(c);
      for (int jj = 0; jj < cols; ++jj) setDerivative(a.xc(c), jj, s[c0 + jj][2 * ni + static_cast<size_t>(c)]);
    }
    for (size_t p = 0; p < a.params.size(); ++p) a.params[p] = d_.params[p];
    if (seed_params)
      for (int jj = 0; jj < cols; ++jj) setDerivative(a.params[static_cast<size_t>(params_[static_cast<size_t>(c0 + jj)])], jj, 1.0);
    // The resolved constants (masses, inertias, hardpoints, lengths) depend on the parameters
    // alone: kept while those are the same bits. (ADOL-C's traceless type: its global direction
    // count may change between calls, so always resolved.)
    if constexpr (ForwardAD<A>::fixed_width) {
      if (!sameBits(a.params, w.resolved_params)) {
        resolveConstants(a);
        w.resolved_params = a.params;
      }
    } else {
      resolveConstants(a);
    }
  }

  Data<double>& d_;
  std::vector<int> params_;
  Workspace<AD> ad_;
  Workspace<Fwd> fwd_;
  Workspace<FwdNarrow> narrow_;
  SensitivityMethod method_;
  std::vector<std::vector<double>> seeds_, cols_;
  SensitivityResult& out_;
  TapedRhs tape_;

  void doubleRhs(double t, const double* y, std::vector<double>& f) {
    f.resize(static_cast<size_t>(size()));
    MultibodyOde::rhs(t, y, f.data());
  }
};

// Records d(channel)/d(parameter) at every output.
class SensitivityHooks : public SimulationHooks {
 public:
  // samples: how many outputs the run records (each channel's storage is reserved for them).
  SensitivityHooks(const Model& m, std::vector<int> params, SensitivityResult& out, bool equilibrium,
                   SensitivityMethod method, size_t samples)
      : m_(m), params_(std::move(params)), out_(out), equilibrium_(equilibrium), method_(method), samples_(samples) {}

  std::unique_ptr<MultibodyOde> makeOde(Data<double>& d, const SolverOptions& so) override {
    auto ode = std::make_unique<SensitivityOde>(d, so, params_, method_, out_);
    ode_ = ode.get();
    return ode;
  }

  void started(CvodesIntegrator& cv, Data<double>& d, MultibodyOde& ode) override {
    const size_t ns = params_.size();
    std::vector<double> y;
    ode.stateVector(y);
    s0_.assign(ns, std::vector<double>(y.size(), 0.0));
    if (equilibrium_) equilibriumSensitivities(d, ode);  // otherwise the initial state does not depend on b
    std::vector<double> scale;
    for (int p : params_) scale.push_back(std::max(1e-12, std::abs(m_.parameters[static_cast<size_t>(p)].value)));
    cv.enableSensitivities(static_cast<int>(ns), s0_, scale);
  }

  void output(double t, CvodesIntegrator& cv, Data<double>&, MultibodyOde&) override {
    std::vector<std::vector<double>> s;
    if (t == cv.time() && first_) s = s0_;
    else cv.interpolateSensitivities(t, s);
    first_ = false;
    ode_->evaluateAt(t, s, [&](const auto& a, int c0, int cols) { record(a, c0, cols); });
  }

  // A re-partition at t. Before it: the sensitivities of every coordinate and rate at t, from
  // the integrator's sensitivities of the old independent ones (the state is the same physical
  // configuration on both partitions, so these are the same on both).
  void aboutToRepartition(double t, CvodesIntegrator& cv, Data<double>& d, MultibodyOde&) override {
    std::vector<std::vector<double>> s;
    cv.interpolateSensitivities(t, s);  // at the step just accepted: CVODES' own values
    ode_->coordinateSensitivities(t, s, dz_, dzd_);
    const size_t ni = d.part.indep.size();
    dxc_.clear();
    for (const auto& sj : s) dxc_.emplace_back(sj.begin() + static_cast<std::ptrdiff_t>(2 * ni), sj.end());
  }

  // After it (the integrator re-initialised at t on the new partition): the rows of the new
  // independent coordinates and rates, the controller states' unchanged, as the new initial
  // sensitivities.
  void repartitioned(double t, CvodesIntegrator& cv, Data<double>& d, MultibodyOde&) override {
    const auto& ind = d.part.indep;
    const size_t ni = ind.size(), ns = params_.size();
    std::vector<std::vector<double>> s(ns);
    for (size_t j = 0; j < ns; ++j) {
      s[j].reserve(2 * ni + dxc_[j].size());
      for (int k : ind) s[j].push_back(dz_[j][static_cast<size_t>(k)]);
      for (int k : ind) s[j].push_back(dzd_[j][static_cast<size_t>(k)]);
      s[j].insert(s[j].end(), dxc_[j].begin(), dxc_[j].end());
    }
    cv.reinitSensitivities(s);
    ode_->partitionChanged();
    out_.remap_times.push_back(t);
    // Check: all coordinates' sensitivities recomputed from the new independent ones.
    std::vector<std::vector<double>> dz, dzd;
    ode_->coordinateSensitivities(t, s, dz, dzd);
    for (size_t j = 0; j < ns; ++j) {
      double diff = 0, scale = 0;
      for (size_t k = 0; k < dz[j].size(); ++k) {
        diff = std::max({diff, std::abs(dz[j][k] - dz_[j][k]), std::abs(dzd[j][k] - dzd_[j][k])});
        scale = std::max({scale, std::abs(dz_[j][k]), std::abs(dzd_[j][k])});
      }
      if (scale > 0) out_.remap_mismatch = std::max(out_.remap_mismatch, diff / scale);
    }
  }

 private:
  // Initial sensitivities of a run that starts from equilibrium. The equilibrium equations
  // r(u, b) = 0 (components of ẏ, equilibriumLayout) give du/db = -(∂r/∂u)⁻¹ ∂r/∂b by the
  // implicit function theorem; both Jacobians are exact, from the same ADOL-C evaluation as the
  // sensitivity right-hand side: ∂r/∂b with the parameter seeds alone, ∂r/∂u from the state
  // Jacobian ∂f/∂y that the Newton iteration also uses.
  void equilibriumSensitivities(Data<double>& d, MultibodyOde& ode) {
    const EquilibriumLayout lay = equilibriumLayout(d);
    std::vector<double> y;
    ode.stateVector(y);
    const size_t n = y.size(), ns = params_.size();
    const double t = d.t;
    // ∂f/∂b: the parameter seeds alone.
    std::vector<std::vector<double>> zero(ns, std::vector<double>(n, 0.0)), out(ns, std::vector<double>(n, 0.0));
    std::vector<const double*> sp;
    std::vector<double*> op;
    for (size_t j = 0; j < ns; ++j) {
      sp.push_back(zero[j].data());
      op.push_back(out[j].data());
    }
    ode_->directional(t, y.data(), sp.data(), true, op.data(), static_cast<int>(ns));
    MatX<double> fy(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    ode_->jacobian(t, y.data(), fy.data(), {});
    const Eigen::Index nu = static_cast<Eigen::Index>(lay.unknowns.size());
    const Eigen::Index ne = static_cast<Eigen::Index>(lay.equations.size());
    MatX<double> B(ne, static_cast<Eigen::Index>(ns)), A(ne, nu);
    for (Eigen::Index e = 0; e < ne; ++e) {
      const size_t row = static_cast<size_t>(lay.equations[static_cast<size_t>(e)]);
      for (size_t j = 0; j < ns; ++j) B(e, static_cast<Eigen::Index>(j)) = out[j][row];
      for (Eigen::Index c = 0; c < nu; ++c)
        A(e, c) = fy(static_cast<Eigen::Index>(row), lay.unknowns[static_cast<size_t>(c)]);
    }
    ode.evaluate(t, y.data());  // leave the double workspace at the equilibrium state
    Eigen::FullPivLU<MatX<double>> lu(A);
    if (lu.rank() < nu)
      throw NumericalError(t, "the equilibrium Jacobian is singular (rank " + std::to_string(lu.rank()) + " of " +
                                  std::to_string(nu) + "): initial sensitivities are undefined");
    const MatX<double> du = lu.solve(-B);
    for (size_t j = 0; j < ns; ++j)
      for (Eigen::Index c = 0; c < nu; ++c)
        s0_[j][static_cast<size_t>(lay.unknowns[static_cast<size_t>(c)])] = du(c, static_cast<Eigen::Index>(j));
  }

  // Appends every channel's derivatives along directions jj < cols of `a` (parameters c0 + jj)
  // to out_. Channel names and units are built on the first output only (`name` is a string or a
  // callable returning one).
  template <class A>
  void record(const Data<A>& a, int c0, int cols) {
    const size_t ns = params_.size();
    const bool first = out_.names.empty();
    if (first) out_.values.assign(ns, {});
    size_t c = 0;
    auto add = [&](auto&& name, const char* unit, const A& x) {
      if (first) {
        if constexpr (std::is_invocable_v<decltype(name)>) out_.names.push_back(name());
        else out_.names.emplace_back(name);
        out_.units.emplace_back(unit);
        for (size_t j = 0; j < ns; ++j) out_.values[j].emplace_back().reserve(samples_);
      }
      for (int jj = 0; jj < cols; ++jj) out_.values[static_cast<size_t>(c0 + jj)][c].push_back(derivative(x, jj));
      ++c;
    };
    for (int k = 0; k < m_.nq(); ++k) {
      const bool rot = m_.nodes[static_cast<size_t>(k)].kind == Node::Kind::Revolute;
      add([&] { return "q." + m_.coordName(k); }, rot ? "rad" : "m", a.z(k));
      add([&] { return "qd." + m_.coordName(k); }, rot ? "rad/s" : "m/s", a.zd(k));
      add([&] { return "qdd." + m_.coordName(k); }, rot ? "rad/s²" : "m/s²", a.zdd(k));
    }
    const char* ax[3] = {"x", "y", "z"};
    for (size_t b = 0; b < m_.bodies.size(); ++b)
      for (int i = 0; i < 3; ++i) add([&] { return "pos." + m_.bodies[b].name + "." + ax[i]; }, "m", a.c[b](i));
    if (m_.vehicle.present) {
      vehicleChannels(m_, a, add);
      for (size_t k = 0; k < m_.forces.size(); ++k) {
        if (m_.forces[k].kind != ForceElement::Kind::Tire) continue;
        const std::string& tn = m_.forces[k].name;
        add([&] { return "tire." + tn + ".fx"; }, "N", a.tires[k].fx);
        add([&] { return "tire." + tn + ".fy"; }, "N", a.tires[k].fy);
        add([&] { return "tire." + tn + ".fz"; }, "N", a.tires[k].fz);
        add([&] { return "tire." + tn + ".mz"; }, "N m", a.tires[k].mz);
        add([&] { return "tire." + tn + ".slip"; }, "-", a.tires[k].kappa);
        add([&] { return "tire." + tn + ".alpha"; }, "rad", a.tires[k].alpha);
        add([&] { return "tire." + tn + ".camber"; }, "rad", a.tires[k].gamma);
        add([&] { return "tire." + tn + ".grip"; }, "-", tireGrip(m_, k, a.tires[k]));
      }
    }
    // Force elements' lengths and forces (springs, dampers, bars: as the states file has them).
    for (size_t k = 0; k < m_.forces.size(); ++k) elementChannels(a, k, add);
    pointChannels(m_, a, add);
  }

  const Model& m_;
  std::vector<int> params_;
  SensitivityResult& out_;
  bool equilibrium_;
  SensitivityMethod method_;
  size_t samples_;
  bool first_ = true;
  SensitivityOde* ode_ = nullptr;
  std::vector<std::vector<double>> s0_;
  // At a re-partition: every coordinate's and rate's sensitivities, the controller states'.
  std::vector<std::vector<double>> dz_, dzd_, dxc_;
};

}  // namespace

const std::vector<double>* SensitivityResult::find(size_t param_pos, const std::string& channel) const {
  for (size_t c = 0; c < names.size(); ++c)
    if (names[c] == channel) return &values[param_pos][c];
  return nullptr;
}

std::vector<int> selectParameters(const Model& m, const std::vector<std::string>& names) {
  // Each name: "design" (every design parameter), "all", a pattern with '*' ("hp_*", the
  // coach's hardpoints) or a parameter's name; in that order, each parameter once.
  std::vector<int> out;
  auto add = [&out](int p) {
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  };
  const std::vector<std::string> tokens = names.empty() ? std::vector<std::string>{"design"} : names;
  for (const std::string& n : tokens) {
    if (n == "design" || n == "all") {
      const size_t before = out.size();
      for (size_t i = 0; i < m.parameters.size(); ++i)
        if (n == "all" || m.parameters[i].design) add(static_cast<int>(i));
      if (out.size() == before && n == "design" && out.empty())
        throw InputError(m.file, "/parameters", "the model has no design parameters to differentiate with respect to");
      continue;
    }
    if (n.find('*') != std::string::npos) {
      bool any = false;
      for (size_t i = 0; i < m.parameters.size(); ++i)
        if (channelMatches(n, m.parameters[i].name)) {
          add(static_cast<int>(i));
          any = true;
        }
      if (!any) throw InputError(m.file, "--params", "no parameter matches \"" + n + "\"");
      continue;
    }
    const int p = m.findParameter(n);
    if (p < 0) throw InputError(m.file, "--params", "unknown parameter \"" + n + "\"");
    add(p);
  }
  return out;
}

SensitivityResult simulateWithSensitivities(const Model& m, const SimulationOptions& opt,
                                            const std::vector<int>& params, SensitivityMethod method) {
  if (params.empty()) throw InputError(m.file, "--params", "no parameters to differentiate with respect to");
  setDirections(params.size());
  SensitivityResult res;
  res.params = params;
  {
    const double samples = outputSamples(opt);  // (simulate refuses what cannot be held)
    SensitivityHooks hooks(m, params, res, opt.start_in_equilibrium, method,
                           samples > 0 && samples <= opt.max_samples ? static_cast<size_t>(samples) : 0);
    res.simulation = simulate(m, opt, &hooks);
  }
  return res;
}

}  // namespace camber
