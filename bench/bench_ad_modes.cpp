// ADOL-C modes on the coach's right-hand side (Google Benchmark): the cost of one evaluation of
// the full right-hand side with its derivatives along 19 directions (one per design parameter),
// at the step steer's starting state.
//
//   ad/double                  the plain double RHS (reference cost)
//   ad/traceless-fullAD        adtl::adouble, 19 directions, through the whole evaluation
//   ad/forward-fullAD          camber::Fwd (Eigen's AutoDiffScalar, 20 fixed directions, 19 of
//                              them seeded), through the same evaluation
//   ad/tape-record             taping the same evaluation (adouble on a tape, engine TapedRhs,
//                              as SensitivityMethod::Tape records it): the retape cost
//   ad/tape-fov_forward        replaying the tape in vector forward mode (fov_forward), 19
//                              directions, with the replay's validity check
//   ad/tape-reverse            one reverse sweep of the same tape (zos_forward + fos_reverse):
//                              λᵀ [∂f/∂y, ∂f/∂b] for a weight vector λ, the gradient an adjoint
//                              method needs at every backward right-hand side, 19 parameters
//   ad/tape-reverse-all        the same with every parameter of the coach on the tape
//
// The default sensitivity path (SensitivityMethod::ImplicitDynamics, traceless) is cheaper than
// traceless-fullAD; its cost per call is measured in integrated runs by bench_sensitivity.
// Run: ./build/bench/bench_ad_modes
#include <benchmark/benchmark.h>

#include <adolc/adolc.h>

#include <cstdio>
#include <string>
#include <vector>

#include "engine/core/adolc_eigen.hpp"
#include "engine/integration/equilibrium.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "engine/multibody/partition.hpp"
#include "engine/multibody/semi_recursive.hpp"
#include "engine/integration/simulation.hpp"
#include "engine/sensitivity/direct_differentiation.hpp"
#include "engine/sensitivity/taped_rhs.hpp"

namespace {

using namespace camber;

struct Setup {
  Model model;
  Data<double> d;
  std::vector<int> params;
  explicit Setup(Model m) : model(std::move(m)), d(model) {}
};

Setup& setup() {
  static Setup* s = [] {
    const std::string root = CAMBER_SOURCE_DIR;
    const Maneuver man = loadManeuver(root + "/models/maneuvers/step-steer.json");
    auto* st = new Setup(applyManeuver(loadModel(root + "/models/coach/coach.json"), man));
    assemble(st->d);
    EquilibriumOptions eo;
    eo.speed = man.speed;
    solveEquilibrium(st->d, eo);
    st->params = selectParameters(st->model, {});
    return st;
  }();
  return *s;
}

std::vector<double> indep(const Data<double>& d, bool rates) {
  std::vector<double> v;
  for (int k : d.part.indep) v.push_back(rates ? d.zd(k) : d.z(k));
  return v;
}

// A traceless workspace at the setup's state, one direction per design parameter.
Data<adtl::adouble> seededTraceless(const Setup& s) {
  const size_t np = s.params.size();
  adtl::setNumDir(np);
  Data<adtl::adouble> a(s.model);
  a.part = s.d.part;
  for (Eigen::Index k = 0; k < s.d.z.size(); ++k) {
    a.z(k) = s.d.z(k);
    a.zd(k) = s.d.zd(k);
  }
  for (size_t j = 0; j < np; ++j) a.params[static_cast<size_t>(s.params[j])].setADValue(j, 1.0);
  resolveConstants(a);
  return a;
}

void benchDouble(benchmark::State& state) {
  Setup& s = setup();
  Data<double> d = s.d;
  const auto zi = indep(s.d, false), zdi = indep(s.d, true);
  for (auto _ : state) {
    evaluateMotion(d, 0.0, zi.data(), zdi.data());
    benchmark::DoNotOptimize(d.zdd_i.data());
  }
}

// The same workspace in the fixed-width forward type (engine/core/forward_ad.hpp).
Data<Fwd> seededForward(const Setup& s) {
  Data<Fwd> a(s.model);
  a.part = s.d.part;
  for (Eigen::Index k = 0; k < s.d.z.size(); ++k) {
    a.z(k) = s.d.z(k);
    a.zd(k) = s.d.zd(k);
  }
  for (size_t j = 0; j < s.params.size(); ++j)
    setDerivative(a.params[static_cast<size_t>(s.params[j])], static_cast<int>(j), 1.0);
  resolveConstants(a);
  return a;
}

void benchForward(benchmark::State& state) {
  Setup& s = setup();
  Data<Fwd> a = seededForward(s);
  const auto zi = indep(s.d, false), zdi = indep(s.d, true);
  std::vector<Fwd> azi(zi.begin(), zi.end()), azdi(zdi.begin(), zdi.end());
  for (auto _ : state) {
    evaluateMotion(a, 0.0, azi.data(), azdi.data());
    benchmark::DoNotOptimize(a.zdd_i.data());
  }
  state.counters["directions"] = static_cast<double>(s.params.size());
}

void benchTraceless(benchmark::State& state) {
  Setup& s = setup();
  const size_t np = s.params.size();
  Data<adtl::adouble> a = seededTraceless(s);
  const auto zi = indep(s.d, false), zdi = indep(s.d, true);
  std::vector<adtl::adouble> azi(zi.begin(), zi.end()), azdi(zdi.begin(), zdi.end());
  for (auto _ : state) {
    evaluateMotion(a, 0.0, azi.data(), azdi.data());
    benchmark::DoNotOptimize(a.zdd_i.data());
  }
  state.counters["directions"] = static_cast<double>(np);
}

// The engine's taped right-hand side (engine/sensitivity/taped_rhs.hpp): independents the
// state and the design parameters, dependents the accelerations and controller rates.
struct TapeCase {
  std::vector<double> y, f;
  std::vector<std::vector<double>> s, sdot;
  std::vector<const double*> sp;
  std::vector<double*> op;
  explicit TapeCase(Setup& st) {
    MultibodyOde ode(st.d, SolverOptions{});
    ode.stateVector(y);
    f.resize(y.size());
    ode.rhs(0.0, y.data(), f.data());
    s.assign(st.params.size(), std::vector<double>(y.size(), 0.0));  // parameter directions only
    sdot = s;
    for (size_t j = 0; j < s.size(); ++j) {
      sp.push_back(s[j].data());
      op.push_back(sdot[j].data());
    }
  }
  bool replay(TapedRhs& tape) {
    return tape.replay(y.data(), f.data(), sp.data(), true, op.data(), static_cast<int>(sp.size()));
  }
};

void benchTapeRecord(benchmark::State& state) {
  Setup& s = setup();
  TapedRhs tape(s.model, s.params, 1);
  for (auto _ : state) tape.record(s.d, 0.0);
}

void benchTapeForward(benchmark::State& state) {
  Setup& s = setup();
  TapedRhs tape(s.model, s.params, 2);
  tape.record(s.d, 0.0);
  TapeCase c(s);
  bool ok = true;
  for (auto _ : state) {
    ok = c.replay(tape) && ok;
    benchmark::DoNotOptimize(c.sdot[0].data());
  }
  state.counters["directions"] = static_cast<double>(s.params.size());
  state.counters["valid"] = ok ? 1 : 0;
}

// One reverse sweep: λᵀ [∂f/∂y, ∂f/∂b] with λ = 1 (args: 0 the design parameters, 1 all).
void benchTapeReverse(benchmark::State& state) {
  Setup& s = setup();
  std::vector<int> params = s.params;
  if (state.range(0) == 1) params = selectParameters(s.model, {"all"});
  TapedRhs tape(s.model, params, 4);
  tape.record(s.d, 0.0);
  TapeCase c(s);
  const std::vector<double> lambda(c.y.size(), 1.0);
  std::vector<double> g(c.y.size() + params.size());
  bool ok = true;
  for (auto _ : state) {
    ok = tape.gradient(c.y.data(), c.f.data(), lambda.data(), g.data()) && ok;
    benchmark::DoNotOptimize(g.data());
  }
  state.counters["parameters"] = static_cast<double>(params.size());
  state.counters["valid"] = ok ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  try {
    setup();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_ad_modes: %s\n", e.what());
    return 1;
  }
  {
    // Both modes must give the same derivatives (else the timing compares different work).
    Setup& s = setup();
    const size_t np = s.params.size();
    Data<adtl::adouble> a = seededTraceless(s);
    const auto zi = indep(s.d, false), zdi = indep(s.d, true);
    std::vector<adtl::adouble> azi(zi.begin(), zi.end()), azdi(zdi.begin(), zdi.end());
    evaluateMotion(a, 0.0, azi.data(), azdi.data());
    TapedRhs tape(s.model, s.params, 3);
    tape.record(s.d, 0.0);
    TapeCase c(s);
    if (!c.replay(tape)) {
      std::fprintf(stderr, "bench_ad_modes: the tape does not reproduce the state it was recorded at\n");
      return 1;
    }
    const size_t ni = s.d.part.indep.size();
    double worst = 0, scale = 0;
    for (size_t i = 0; i < ni; ++i)
      for (size_t j = 0; j < np; ++j) {
        const double t = a.zdd_i(static_cast<Eigen::Index>(i)).getADValue(j);
        worst = std::max(worst, std::abs(c.sdot[j][ni + i] - t));
        scale = std::max(scale, std::abs(t));
      }
    std::printf("tape vs traceless derivatives: max difference %.3g of max %.3g\n", worst, scale);
    Data<Fwd> f = seededForward(s);
    std::vector<Fwd> fzi(zi.begin(), zi.end()), fzdi(zdi.begin(), zdi.end());
    evaluateMotion(f, 0.0, fzi.data(), fzdi.data());
    worst = 0;
    for (size_t i = 0; i < ni; ++i)
      for (size_t j = 0; j < np; ++j)
        worst = std::max(worst, std::abs(derivative(f.zdd_i(static_cast<Eigen::Index>(i)), static_cast<int>(j)) -
                                         a.zdd_i(static_cast<Eigen::Index>(i)).getADValue(j)));
    std::printf("forward (Fwd) vs traceless derivatives: max difference %.3g of max %.3g\n", worst, scale);
    // The reverse sweep against the forward replay: λᵀ (∂f/∂b_j) for λ = 1.
    const std::vector<double> lambda(c.y.size(), 1.0);
    std::vector<double> g(c.y.size() + np);
    if (!tape.gradient(c.y.data(), c.f.data(), lambda.data(), g.data())) {
      std::fprintf(stderr, "bench_ad_modes: the reverse sweep rejected the state the tape was recorded at\n");
      return 1;
    }
    worst = scale = 0;
    for (size_t j = 0; j < np; ++j) {
      double fwd = 0;
      for (double v : c.sdot[j]) fwd += v;
      worst = std::max(worst, std::abs(fwd - g[c.y.size() + j]));
      scale = std::max(scale, std::abs(fwd));
    }
    std::printf("tape reverse vs forward, 1^T df/db: max difference %.3g of max %.3g\n", worst, scale);
  }
  benchmark::RegisterBenchmark("ad/double", benchDouble)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("ad/traceless-fullAD", benchTraceless)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("ad/forward-fullAD", benchForward)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("ad/tape-record", benchTapeRecord)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("ad/tape-fov_forward", benchTapeForward)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("ad/tape-reverse", benchTapeReverse)->Arg(0)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("ad/tape-reverse-all", benchTapeReverse)->Arg(1)->Unit(benchmark::kMicrosecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
