#include "engine/integration/cvodes_integrator.hpp"

#include <cstdlib>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>

#include "engine/core/errors.hpp"
#include "engine/core/row_kernels.hpp"

namespace camber {

namespace {
// Debian 12's SUNDIALS 6.4.1 is compiled without optimisation (-O0: every variable through
// memory, some 18 instructions per element of a vector sum). Its serial vector kernels were 15 %
// of a 19-parameter sensitivity run (one vector per parameter in every corrector iteration and
// error test), its dense matrix copy and shift 1.6 % of the plain bumps. The same operations,
// element by element with the same special cases and in the same order (so the same rounding:
// outputs byte-identical), compiled with Camber's flags, take their place in the operation
// tables: of the state vector, which CVODES clones for all its own vectors and the
// sensitivities, of the vectors made for dense output, and of the Newton matrix.
namespace kernels {
double* data(N_Vector v) { return NV_DATA_S(v); }
sunindextype size(N_Vector v) { return NV_LENGTH_S(v); }

// y <- a x + y
void axpy(double a, N_Vector x, N_Vector y) {
  const double* xd = data(x);
  double* yd = data(y);
  const sunindextype n = size(x);
  if (a == 1.0) {
    for (sunindextype i = 0; i < n; ++i) yd[i] += xd[i];
  } else if (a == -1.0) {
    for (sunindextype i = 0; i < n; ++i) yd[i] -= xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) yd[i] += a * xd[i];
  }
}

// z = a x + b y, with N_VLinearSum_Serial's special cases in its order.
void linearSum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  if (b == 1.0 && z == y) return axpy(a, x, y);
  if (a == 1.0 && z == x) return axpy(b, y, x);
  const sunindextype n = size(x);
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  if (a == 1.0 && b == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
  } else if ((a == 1.0 && b == -1.0) || (a == -1.0 && b == 1.0)) {
    const double* p = a == 1.0 ? xd : yd;  // the one with +1
    const double* m = a == 1.0 ? yd : xd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = p[i] - m[i];
  } else if (a == 1.0 || b == 1.0) {
    const double c = a == 1.0 ? b : a;
    const double* v1 = a == 1.0 ? yd : xd;  // scaled by c
    const double* v2 = a == 1.0 ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * v1[i] + v2[i];
  } else if (a == -1.0 || b == -1.0) {
    const double c = a == -1.0 ? b : a;
    const double* v1 = a == -1.0 ? yd : xd;
    const double* v2 = a == -1.0 ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * v1[i] - v2[i];
  } else if (a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void constant(double c, N_Vector z) {
  double* zd = data(z);
  for (sunindextype i = 0, n = size(z); i < n; ++i) zd[i] = c;
}

// z = c x (N_VScale_Serial: in place, copy, negation, product).
void scale(double c, N_Vector x, N_Vector z) {
  const sunindextype n = size(x);
  const double* xd = data(x);
  double* zd = data(z);
  if (z == x) {
    for (sunindextype i = 0; i < n; ++i) zd[i] *= c;
  } else if (c == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = -xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
  }
}

template <class F>
void map(N_Vector x, N_Vector z, F f) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = f(xd[i]);
}
void absolute(N_Vector x, N_Vector z) { map(x, z, [](double v) { return std::abs(v); }); }
void inverse(N_Vector x, N_Vector z) { map(x, z, [](double v) { return 1.0 / v; }); }
void addConstant(N_Vector x, double b, N_Vector z) { map(x, z, [b](double v) { return v + b; }); }
void product(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}

// Σ (x_i w_i)², summed in order.
double weightedSquareSum(N_Vector x, N_Vector w) {
  const double *xd = data(x), *wd = data(w);
  double sum = 0.0;
  for (sunindextype i = 0, n = size(x); i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}
double weightedRmsNorm(N_Vector x, N_Vector w) {
  const double q = weightedSquareSum(x, w) / static_cast<double>(size(x));
  return q <= 0.0 ? 0.0 : std::sqrt(q);
}
double maxNorm(N_Vector x) {
  const double* xd = data(x);
  double m = 0.0;
  for (sunindextype i = 0, n = size(x); i < n; ++i) m = std::max(m, std::abs(xd[i]));
  return m;
}

void install(N_Vector v) {
  v->ops->nvlinearsum = linearSum;
  v->ops->nvconst = constant;
  v->ops->nvscale = scale;
  v->ops->nvabs = absolute;
  v->ops->nvinv = inverse;
  v->ops->nvaddconst = addConstant;
  v->ops->nvprod = product;
  v->ops->nvwsqrsumlocal = weightedSquareSum;
  v->ops->nvwrmsnorm = weightedRmsNorm;
  v->ops->nvmaxnorm = maxNorm;
}

// The dense Newton matrix: A = c A + I (SUNMatScaleAddI_Dense) and B = A (SUNMatCopy_Dense).
int scaleAddIdentity(double c, SUNMatrix A) {
  const sunindextype rows = SUNDenseMatrix_Rows(A), cols = SUNDenseMatrix_Columns(A);
  double* a = SUNDenseMatrix_Data(A);
  for (sunindextype j = 0; j < cols; ++j)
    for (sunindextype i = 0; i < rows; ++i) {
      double& e = a[j * rows + i];
      e *= c;
      if (i == j) e += 1.0;
    }
  return SUNMAT_SUCCESS;
}
int copyMatrix(SUNMatrix A, SUNMatrix B) {
  if (SUNDenseMatrix_Rows(A) != SUNDenseMatrix_Rows(B) || SUNDenseMatrix_Columns(A) != SUNDenseMatrix_Columns(B))
    return SUNMAT_ILL_INPUT;
  std::memcpy(SUNDenseMatrix_Data(B), SUNDenseMatrix_Data(A),
              sizeof(double) * static_cast<size_t>(SUNDenseMatrix_LData(A)));
  return SUNMAT_SUCCESS;
}
// Clones (CVODES keeps the last Jacobian in one) get the same table. SUNDIALS' own clone, read
// off the first dense matrix installed (a thread-safe static: engines run in several threads).
using CloneFn = SUNMatrix (*)(SUNMatrix);
CloneFn denseClone(CloneFn first = nullptr) {
  static const CloneFn original = first;
  return original;
}
void install(SUNMatrix A);
SUNMatrix cloneMatrix(SUNMatrix A) {
  SUNMatrix B = denseClone()(A);
  if (B) install(B);
  return B;
}
void install(SUNMatrix A) {
  if (A->ops->clone != cloneMatrix) denseClone(A->ops->clone);
  A->ops->clone = cloneMatrix;
  A->ops->scaleaddi = scaleAddIdentity;
  A->ops->copy = copyMatrix;
}
}  // namespace kernels

// CVODES's Newton matrix I - γ ∂f/∂y factored by Eigen's partial-pivoting LU and solved by
// substitution with its factors (rowops::luSolveInPlace), a SUNDIALS direct linear solver of our
// own. SUNDIALS' dense solver is unvectorised scalar C: its solves (one per Newton iteration, and
// with forward sensitivities one per parameter in each corrector iteration) took 8 % of a
// 19-parameter sensitivity run. Same algorithm (row pivoting on the largest magnitude),
// vectorised; a zero pivot is reported as SUNDIALS' dense solver does (SUNLS_LUFACT_FAIL,
// recoverable: CVODES retries with a smaller step).
struct EigenDenseSolver {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::VectorXd work;  // the solves' scratch, sized with the factors
  sunindextype last_flag = 0;

  static EigenDenseSolver& of(SUNLinearSolver S) { return *static_cast<EigenDenseSolver*>(S->content); }
  static SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
  static SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
  static int initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }
  static int setup(SUNLinearSolver S, SUNMatrix A) {
    EigenDenseSolver& self = of(S);
    const Eigen::Index n = SUNDenseMatrix_Rows(A);
    self.lu.compute(Eigen::Map<const Eigen::MatrixXd>(SUNDenseMatrix_Data(A), n, n));
    self.work.resize(n);
    self.last_flag = 0;
    const auto diag = self.lu.matrixLU().diagonal();
    for (Eigen::Index i = 0; i < n; ++i)
      if (diag(i) == 0.0) {
        self.last_flag = i + 1;
        return SUNLS_LUFACT_FAIL;
      }
    return SUNLS_SUCCESS;
  }
  static int solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
    EigenDenseSolver& self = of(S);
    const Eigen::Index n = self.lu.rows();
    // Substitution with Eigen's factors (rowops::luSolveInPlace): the staggered corrector solves
    // once per sensitivity in every iteration, and Eigen's blocked solve of one vector was 3.4 k
    // instructions for the coach's 31 states.
    double* xp = N_VGetArrayPointer(x);
    const double* bp = N_VGetArrayPointer(b);
    if (xp != bp) std::copy_n(bp, n, xp);  // (x may be b)
    rowops::luSolveInPlace(self.lu, xp, self.work.data());
    self.last_flag = 0;
    return SUNLS_SUCCESS;
  }
  static sunindextype lastFlag(SUNLinearSolver S) { return of(S).last_flag; }
  static int destroy(SUNLinearSolver S) {
    if (!S) return SUNLS_SUCCESS;
    delete static_cast<EigenDenseSolver*>(S->content);
    S->content = nullptr;
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
  }
  static SUNLinearSolver create(SUNContext ctx) {
    SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
    if (!S) return nullptr;
    S->ops->gettype = type;
    S->ops->getid = id;
    S->ops->initialize = initialize;
    S->ops->setup = setup;
    S->ops->solve = solve;
    S->ops->lastflag = lastFlag;
    S->ops->free = destroy;
    S->content = new EigenDenseSolver;
    return S;
  }
};

// CVodeGetReturnFlagName returns a malloc'ed string that the caller owns: copy and free it.
std::string flagName(int flag) {
  char* n = CVodeGetReturnFlagName(flag);
  std::string s = n ? n : "unknown CVODES flag " + std::to_string(flag);
  std::free(n);
  return s;
}
}  // namespace

struct CvodesIntegrator::Impl {
  OdeSystem* sys = nullptr;
  IntegratorOptions opt;
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  int n = 0;
  int ns = 0;
  N_Vector* yS = nullptr;
  std::vector<double> pbar;
  long reinits = 0;
  std::vector<double> caps;  // OdeSystem::errorScaleCaps (empty: scalar tolerances)
  static int ewt(N_Vector y, N_Vector w, void* ud) {
    const Impl& p = *static_cast<const Impl*>(ud);
    const double* yv = N_VGetArrayPointer(y);
    double* wv = N_VGetArrayPointer(w);
    for (int i = 0; i < p.n; ++i) {
      const double m = std::min(std::abs(yv[i]), p.caps[static_cast<size_t>(i)]);
      wv[i] = 1.0 / (p.opt.rtol * m + p.opt.atol);
    }
    return 0;
  }
  // Scalar tolerances, or the weights above when the system caps some magnitudes.
  void setTolerances() {
    sys->errorScaleCaps(caps);
    if (caps.empty()) {
      check(CVodeSStolerances(mem, opt.rtol, opt.atol), "CVodeSStolerances");
    } else {
      if (static_cast<int>(caps.size()) != n) throw std::logic_error("errorScaleCaps: one cap per state");
      check(CVodeWFtolerances(mem, ewt), "CVodeWFtolerances");
    }
  }
  std::string last_rhs_error, last_cvodes_message;

  // Runs a user callback for CVODES: a NumericalError is recoverable (CVODES retries with a
  // smaller step), any other exception fatal; the message is kept for the failure report.
  template <class F>
  static int guarded(void* user, F&& f) {
    auto* self = static_cast<Impl*>(user);
    try {
      f(*self);
      return 0;
    } catch (const NumericalError& e) {
      self->last_rhs_error = e.what();
      return 1;
    } catch (const std::exception& e) {
      self->last_rhs_error = e.what();
      return -1;
    }
  }
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    return guarded(user, [&](Impl& self) { self.sys->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
  }
  static int sensRhs(int Ns, sunrealtype t, N_Vector y, N_Vector ydot, N_Vector* yS, N_Vector* ySdot,
                     void* user, N_Vector, N_Vector) {
    std::vector<const double*> s(static_cast<size_t>(Ns));
    std::vector<double*> sd(static_cast<size_t>(Ns));
    for (int j = 0; j < Ns; ++j) {
      s[static_cast<size_t>(j)] = N_VGetArrayPointer(yS[j]);
      sd[static_cast<size_t>(j)] = N_VGetArrayPointer(ySdot[j]);
    }
    return guarded(user, [&](Impl& self) {
      self.sys->sensitivityRhs(Ns, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), s.data(), sd.data());
    });
  }
  static int jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector tmp1, N_Vector, N_Vector) {
    // Column-major, n × n.
    return guarded(user, [&](Impl& self) {
      OdeSystem::JacobianContext ctx;
      ctx.fy = N_VGetArrayPointer(fy);
      if (CVodeGetErrWeights(self.mem, tmp1) == CV_SUCCESS) ctx.ewt = N_VGetArrayPointer(tmp1);
      double h = 0;
      if (CVodeGetCurrentStep(self.mem, &h) == CV_SUCCESS) ctx.h = h;
      self.sys->jacobian(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(J), ctx);
    });
  }
  static void errHandler(int, const char*, const char* function, char* msg, void* user) {
    auto* self = static_cast<Impl*>(user);
    self->last_cvodes_message = std::string(function) + ": " + msg;
  }
  void check(int flag, const char* what) const {
    if (flag < 0) throw NumericalError(0.0, std::string("CVODES set-up failed in ") + what + " (" + flagName(flag) + ")");
  }
};

CvodesIntegrator::CvodesIntegrator(OdeSystem& sys, const IntegratorOptions& opt) : p_(new Impl) {
  p_->sys = &sys;
  p_->opt = opt;
  p_->n = sys.size();
  if (SUNContext_Create(nullptr, &p_->ctx) != 0) throw NumericalError(0.0, "cannot create SUNDIALS context");
  p_->y = N_VNew_Serial(p_->n > 0 ? p_->n : 1, p_->ctx);
  kernels::install(p_->y);
}

CvodesIntegrator::~CvodesIntegrator() {
  if (p_->mem) CVodeFree(&p_->mem);
  if (p_->yS) N_VDestroyVectorArray(p_->yS, p_->ns);
  if (p_->LS) SUNLinSolFree(p_->LS);
  if (p_->A) SUNMatDestroy(p_->A);
  if (p_->y) N_VDestroy(p_->y);
  if (p_->ctx) SUNContext_Free(&p_->ctx);
}

void CvodesIntegrator::init(double t0, const double* y0, double t_stop) {
  Impl& p = *p_;
  std::memcpy(N_VGetArrayPointer(p.y), y0, sizeof(double) * static_cast<size_t>(p.n));
  p.mem = CVodeCreate(CV_BDF, p.ctx);
  if (!p.mem) throw NumericalError(t0, "CVodeCreate failed");
  p.check(CVodeInit(p.mem, Impl::rhs, t0, p.y), "CVodeInit");
  p.check(CVodeSetUserData(p.mem, &p), "CVodeSetUserData");
  p.check(CVodeSetErrHandlerFn(p.mem, Impl::errHandler, &p), "CVodeSetErrHandlerFn");
  p.setTolerances();
  p.A = SUNDenseMatrix(p.n, p.n, p.ctx);
  kernels::install(p.A);
  p.LS = EigenDenseSolver::create(p.ctx);
  if (!p.LS) throw NumericalError(t0, "cannot create the linear solver");
  p.check(CVodeSetLinearSolver(p.mem, p.LS, p.A), "CVodeSetLinearSolver");
  if (p.sys->providesJacobian()) p.check(CVodeSetJacFn(p.mem, Impl::jac), "CVodeSetJacFn");
  if (p.opt.max_step > 0) p.check(CVodeSetMaxStep(p.mem, p.opt.max_step), "CVodeSetMaxStep");
  if (p.opt.initial_step > 0) p.check(CVodeSetInitStep(p.mem, p.opt.initial_step), "CVodeSetInitStep");
  p.check(CVodeSetMaxNumSteps(p.mem, p.opt.max_steps), "CVodeSetMaxNumSteps");
  p.check(CVodeSetMaxOrd(p.mem, p.opt.max_order), "CVodeSetMaxOrd");
  p.check(CVodeSetStopTime(p.mem, t_stop), "CVodeSetStopTime");
  t_ = t0;
}

double CvodesIntegrator::step() {
  Impl& p = *p_;
  sunrealtype tret = t_;
  p.last_rhs_error.clear();
  const int flag = CVode(p.mem, t_ + 1.0, p.y, &tret, CV_ONE_STEP);
  if (flag < 0) {
    std::string cause = std::string(flagName(flag));
    if (!p.last_cvodes_message.empty()) cause += ": " + p.last_cvodes_message;
    if (!p.last_rhs_error.empty()) cause += "; last equation-of-motion failure: " + p.last_rhs_error;
    sunrealtype tcur = t_;
    CVodeGetCurrentTime(p.mem, &tcur);
    throw NumericalError(tcur, "integrator failed: " + cause);
  }
  t_ = tret;
  return t_;
}

void CvodesIntegrator::enableSensitivities(int ns, const std::vector<std::vector<double>>& s0,
                                           const std::vector<double>& scale) {
  Impl& p = *p_;
  p.ns = ns;
  p.yS = N_VCloneVectorArray(ns, p.y);
  for (int j = 0; j < ns; ++j)
    std::memcpy(N_VGetArrayPointer(p.yS[j]), s0[static_cast<size_t>(j)].data(), sizeof(double) * static_cast<size_t>(p.n));
  p.check(CVodeSensInit(p.mem, ns, CV_STAGGERED, Impl::sensRhs, p.yS), "CVodeSensInit");
  // Sensitivity tolerances: the states' rtol, absolute tolerance atol / |parameter scale|.
  std::vector<double> abstol(static_cast<size_t>(ns));
  for (int j = 0; j < ns; ++j) abstol[static_cast<size_t>(j)] = p.opt.atol / std::max(1e-300, std::abs(scale[static_cast<size_t>(j)]));
  p.check(CVodeSensSStolerances(p.mem, p.opt.rtol, abstol.data()), "CVodeSensSStolerances");
  p.check(CVodeSetSensErrCon(p.mem, p.opt.sensitivity_error_control ? SUNTRUE : SUNFALSE), "CVodeSetSensErrCon");
}

void CvodesIntegrator::interpolateSensitivities(double t, std::vector<std::vector<double>>& s) const {
  const Impl& p = *p_;
  s.assign(static_cast<size_t>(p.ns), std::vector<double>(static_cast<size_t>(p.n)));
  for (int j = 0; j < p.ns; ++j) {
    N_Vector v = N_VMake_Serial(p.n, s[static_cast<size_t>(j)].data(), p.ctx);
    kernels::install(v);
    const int flag = CVodeGetSensDky1(p.mem, t, 0, j, v);
    N_VDestroy(v);
    if (flag < 0) throw NumericalError(t, std::string("sensitivity dense output failed: ") + flagName(flag));
  }
}

void CvodesIntegrator::reinitSensitivities(const std::vector<std::vector<double>>& s) {
  Impl& p = *p_;
  for (int j = 0; j < p.ns; ++j)
    std::memcpy(N_VGetArrayPointer(p.yS[j]), s[static_cast<size_t>(j)].data(), sizeof(double) * static_cast<size_t>(p.n));
  p.check(CVodeSensReInit(p.mem, CV_STAGGERED, p.yS), "CVodeSensReInit");
}

void CvodesIntegrator::interpolate(double t, double* y) const {
  N_Vector v = N_VMake_Serial(p_->n, y, p_->ctx);
  kernels::install(v);
  const int flag = CVodeGetDky(p_->mem, t, 0, v);
  N_VDestroy(v);
  if (flag < 0) throw NumericalError(t, std::string("dense output failed: ") + flagName(flag));
}

void CvodesIntegrator::reinit(double t, const double* y) {
  Impl& p = *p_;
  std::memcpy(N_VGetArrayPointer(p.y), y, sizeof(double) * static_cast<size_t>(p.n));
  p.check(CVodeReInit(p.mem, t, p.y), "CVodeReInit");
  p.setTolerances();  // a new partition: other independent coordinates
  ++p.reinits;
  t_ = t;
}

IntegratorStats CvodesIntegrator::stats() const {
  IntegratorStats s;
  void* m = p_->mem;
  if (!m) return s;
  CVodeGetNumSteps(m, &s.steps);
  CVodeGetNumRhsEvals(m, &s.rhs_evals);
  long lin_rhs = 0;
  CVodeGetNumLinRhsEvals(m, &lin_rhs);
  s.rhs_evals += lin_rhs;
  CVodeGetNumJacEvals(m, &s.jac_evals);
  CVodeGetNumNonlinSolvIters(m, &s.newton_iters);
  CVodeGetNumNonlinSolvConvFails(m, &s.newton_fails);
  CVodeGetNumErrTestFails(m, &s.error_test_fails);
  CVodeGetLastStep(m, &s.last_step);
  s.reinits = p_->reinits;
  s.exact_jacobian = p_->sys->providesJacobian();
  if (p_->ns > 0) {
    CVodeGetSensNumRhsEvals(m, &s.sens_rhs_evals);
    CVodeGetSensNumNonlinSolvIters(m, &s.sens_newton_iters);
    CVodeGetSensNumErrTestFails(m, &s.sens_error_test_fails);
  }
  return s;
}

}  // namespace camber
