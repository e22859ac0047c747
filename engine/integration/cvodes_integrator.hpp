#pragma once
// A small interface of our own around SUNDIALS CVODES (BDF, Newton iteration, dense direct
// linear solver: Eigen's LU behind SUNDIALS' linear-solver interface), so that the rest of Camber
// never touches SUNDIALS types.
#include <memory>
#include <string>
#include <vector>

namespace camber {

// An ODE ẏ = f(t, y). rhs() may throw NumericalError for a recoverable failure at a trial
// state (CVODES then retries with a smaller step); any other exception is fatal.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  virtual void rhs(double t, const double* y, double* ydot) = 0;
  // Forward sensitivities: ṡ_j = f_y s_j + f_b_j for j < ns, all at once. Only called when the
  // integrator was given sensitivities. ydot = f(t, y) is passed in already computed.
  virtual void sensitivityRhs(int ns, double t, const double* y, const double* ydot,
                              const double* const* s, double* const* sdot) {
    (void)ns; (void)t; (void)y; (void)ydot; (void)s; (void)sdot;
  }
  // The Jacobian ∂f/∂y for the Newton matrix, column-major n × n into `jac`. Systems that do not
  // provide it get CVODES' difference quotients. `ctx` holds what those use (f(t, y), the error
  // weights, the step size) for a system that builds its own difference quotients.
  // Error weights: CVODES weighs component i's local error by 1 / (rtol · min(|y_i|, cap_i) + atol).
  // A cap bounds the magnitude a relative tolerance applies to where |y_i| says nothing about the
  // accuracy wanted (a joint angle after many turns). Empty: no caps (|y_i| throughout).
  // Read at init and at every reinit.
  virtual void errorScaleCaps(std::vector<double>& caps) const { caps.clear(); }
  virtual bool providesJacobian() const { return false; }
  struct JacobianContext {
    const double* fy = nullptr;   // f(t, y)
    const double* ewt = nullptr;  // the error weights 1 / (rtol |y_i| + atol) (capped)
    double h = 0.0;               // the step size being attempted [s]
  };
  virtual void jacobian(double t, const double* y, double* jac, const JacobianContext& ctx) {
    (void)t; (void)y; (void)jac; (void)ctx;
  }
};

struct IntegratorOptions {
  double rtol = 1e-7;
  double atol = 1e-9;
  double max_step = 0.0;     // 0: no limit [s]
  double initial_step = 0.0; // 0: CVODES' estimate [s]
  long max_steps = 500000;   // internal steps between two outputs
  int max_order = 5;
  // Forward sensitivities in the local error test (CVodeSetSensErrCon). On: their accuracy is
  // controlled like the states'. Off: they ride on the states' step sequence (several times
  // fewer steps where the sensitivity equations have kinks, e.g. damper knees; accuracy then
  // follows from the states' steps and is not checked).
  bool sensitivity_error_control = true;
};

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, newton_iters = 0, newton_fails = 0,
       error_test_fails = 0, reinits = 0, sens_rhs_evals = 0, sens_newton_iters = 0,
       sens_error_test_fails = 0;
  bool exact_jacobian = false;  // the system's own ∂f/∂y (else CVODES' difference quotients)
  double last_step = 0.0;
};

class CvodesIntegrator {
 public:
  CvodesIntegrator(OdeSystem& sys, const IntegratorOptions& opt);
  ~CvodesIntegrator();
  CvodesIntegrator(const CvodesIntegrator&) = delete;
  CvodesIntegrator& operator=(const CvodesIntegrator&) = delete;

  void init(double t0, const double* y0, double t_stop);
  // Integrate ns forward sensitivities with the states (staggered corrector: the sensitivity
  // systems reuse the states' Newton matrix and its factorization); s0[j] are the initial values.
  // Error control includes the sensitivities, with the states' tolerances scaled by `scale`.
  void enableSensitivities(int ns, const std::vector<std::vector<double>>& s0, const std::vector<double>& scale);
  void interpolateSensitivities(double t, std::vector<std::vector<double>>& s) const;
  void reinitSensitivities(const std::vector<std::vector<double>>& s);
  // One internal step towards t_stop; returns the time reached. Throws NumericalError.
  double step();
  // Dense output y(t) for t inside the last step.
  void interpolate(double t, double* y) const;
  // Restart from (t, y), e.g. after the state vector changed meaning (new coordinate partition).
  void reinit(double t, const double* y);
  double time() const { return t_; }
  IntegratorStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> p_;
  double t_ = 0.0;
};

}  // namespace camber
