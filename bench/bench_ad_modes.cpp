// ADOL-C modes on the coach's right-hand side (Google Benchmark): the cost of one evaluation of
// the full right-hand side with its derivatives along 19 directions (one per design parameter),
// at the step steer's starting state.
//
//   ad/double                  the plain double RHS (reference cost)
//   ad/traceless-fullAD        adtl::adouble, 19 directions, through the whole evaluation
//   ad/tape-record             taping the same evaluation (adouble on a tape): the retape cost
//   ad/tape-fov_forward        replaying the tape in vector forward mode (fov_forward), 19 directions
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
#include "engine/sensitivity/direct_differentiation.hpp"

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

// Tape: independents are the independent coordinates, their rates and all parameters;
// dependents the independent accelerations.
void recordTape(Setup& s, short tag, std::vector<double>& x, int& m) {
  Data<::adouble> t(s.model);
  t.part = s.d.part;
  const auto zi = indep(s.d, false), zdi = indep(s.d, true);
  const size_t ni = zi.size(), np = s.model.parameters.size();
  x.clear();
  trace_on(tag);
  for (Eigen::Index k = 0; k < s.d.z.size(); ++k) {
    t.z(k) = s.d.z(k);
    t.zd(k) = s.d.zd(k);
  }
  std::vector<::adouble> tzi(ni), tzdi(ni);
  for (size_t i = 0; i < ni; ++i) {
    tzi[i] <<= zi[i];
    x.push_back(zi[i]);
  }
  for (size_t i = 0; i < ni; ++i) {
    tzdi[i] <<= zdi[i];
    x.push_back(zdi[i]);
  }
  for (size_t p = 0; p < np; ++p) {
    t.params[p] <<= s.model.parameters[p].value;
    x.push_back(s.model.parameters[p].value);
  }
  resolveConstants(t);
  evaluateMotion(t, 0.0, tzi.data(), tzdi.data());
  std::vector<double> y(ni);
  for (size_t i = 0; i < ni; ++i) t.zdd_i(static_cast<Eigen::Index>(i)) >>= y[i];
  trace_off();
  m = static_cast<int>(ni);
}

// Seed matrix of the tape's n independents (z_i, ż_i, all parameters) for one direction per
// design parameter (myalloc2; the caller frees it).
double** parameterSeeds(const Setup& s, int n) {
  const int p = static_cast<int>(s.params.size());
  const size_t ni = s.d.part.indep.size();
  double** X = myalloc2(n, p);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < p; ++j) X[i][j] = 0.0;
  for (int j = 0; j < p; ++j) X[2 * ni + static_cast<size_t>(s.params[static_cast<size_t>(j)])][j] = 1.0;
  return X;
}

void benchTapeRecord(benchmark::State& state) {
  Setup& s = setup();
  std::vector<double> x;
  int m = 0;
  for (auto _ : state) recordTape(s, 1, x, m);
}

void benchTapeForward(benchmark::State& state) {
  Setup& s = setup();
  std::vector<double> x;
  int m = 0;
  recordTape(s, 2, x, m);
  const int n = static_cast<int>(x.size());
  const int p = static_cast<int>(s.params.size());
  double** X = parameterSeeds(s, n);
  double** Y = myalloc2(m, p);
  std::vector<double> y(static_cast<size_t>(m));
  int rc = 0;
  for (auto _ : state) {
    rc = fov_forward(2, m, n, p, x.data(), X, y.data(), Y);
    benchmark::DoNotOptimize(Y[0]);
  }
  state.counters["directions"] = p;
  state.counters["return_code"] = rc;
  myfree2(X);
  myfree2(Y);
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
    std::vector<double> x;
    int m = 0;
    recordTape(s, 3, x, m);
    const int n = static_cast<int>(x.size()), p = static_cast<int>(np);
    double** X = parameterSeeds(s, n);
    double** Y = myalloc2(m, p);
    std::vector<double> y(static_cast<size_t>(m));
    fov_forward(3, m, n, p, x.data(), X, y.data(), Y);
    double worst = 0, scale = 0;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < p; ++j) {
        const double t = a.zdd_i(i).getADValue(static_cast<size_t>(j));
        worst = std::max(worst, std::abs(Y[i][j] - t));
        scale = std::max(scale, std::abs(t));
      }
    std::printf("tape vs traceless derivatives: max difference %.3g of max %.3g\n", worst, scale);
    myfree2(X);
    myfree2(Y);
  }
  benchmark::RegisterBenchmark("ad/double", benchDouble)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("ad/traceless-fullAD", benchTraceless)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("ad/tape-record", benchTapeRecord)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("ad/tape-fov_forward", benchTapeForward)->Unit(benchmark::kMicrosecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
