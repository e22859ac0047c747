#include "engine/sensitivity/taped_rhs.hpp"

#include <adolc/adolc.h>

#include <algorithm>
#include <cmath>

#include "engine/core/adolc_eigen.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/quiet_stderr.hpp"
#include "engine/multibody/semi_recursive.hpp"

namespace camber {

namespace {
// A replayed ẏ component agrees with the double evaluation when within this relative distance
// (of 1 + |ẏ_k|). The double evaluation itself carries about 1e-8 m/s² of noise: its dependent
// coordinates converge to a closure residual of 1e-12 m and the tires' 1e6 N/m on wheels of
// about 50 kg turn that into 2e4 s⁻² × 1e-12 m. A damper crossing a breakpoint by δv shifts an
// acceleration by about 200 δv m/s², so crossings beyond about 5e-9 m/s are caught; a step of
// the driven input or a tire changing segment shifts it by far more.
constexpr double kReplayTolerance = 1e-6;
}  // namespace

TapedRhs::TapedRhs(const Model& m, std::vector<int> params, short tag) : m_(m), params_(std::move(params)), tag_(tag) {}

TapedRhs::~TapedRhs() { freeWork(); }

void TapedRhs::freeWork() {
  if (X_) myfree2(X_);
  if (Y_) myfree2(Y_);
  X_ = Y_ = nullptr;
}

void TapedRhs::record(const Data<double>& d, double t) {
  const auto& ind = d.part.indep;
  ni_ = static_cast<int>(ind.size());
  nc_ = static_cast<int>(d.xc.size());
  const size_t ns = params_.size();
  Data<::adouble> a(m_);
  a.part = d.part;
  std::vector<::adouble> zi(static_cast<size_t>(ni_)), zdi(static_cast<size_t>(ni_));
  x_.clear();
  std::vector<double> y(static_cast<size_t>(ni_ + nc_));
  trace_on(tag_);
  // Everything the evaluation reads is assigned inside the trace: the dependent coordinates'
  // converged values become the Newton start of every replay.
  for (Eigen::Index k = 0; k < d.z.size(); ++k) {
    a.z(k) = d.z(k);
    a.zd(k) = d.zd(k);
  }
  for (size_t i = 0; i < static_cast<size_t>(ni_); ++i) {
    zi[i] <<= d.z(ind[i]);
    x_.push_back(d.z(ind[i]));
  }
  for (size_t i = 0; i < static_cast<size_t>(ni_); ++i) {
    zdi[i] <<= d.zd(ind[i]);
    x_.push_back(d.zd(ind[i]));
  }
  for (Eigen::Index c = 0; c < nc_; ++c) {
    a.xc(c) <<= d.xc(c);
    x_.push_back(d.xc(c));
  }
  for (size_t p = 0; p < a.params.size(); ++p) a.params[p] = d.params[p];
  for (size_t j = 0; j < ns; ++j) {
    const size_t p = static_cast<size_t>(params_[j]);
    a.params[p] <<= d.params[p];
    x_.push_back(d.params[p]);
  }
  resolveConstants(a);
  SolverOptions so;
  so.ad_corrections = 3;  // replays start from the recorded configuration: converge from there
  evaluateMotion(a, t, zi.data(), zdi.data(), so);
  for (int i = 0; i < ni_; ++i) a.zdd_i(i) >>= y[static_cast<size_t>(i)];
  for (int c = 0; c < nc_; ++c) a.xc_dot(c) >>= y[static_cast<size_t>(ni_ + c)];
  trace_off();
  freeWork();
  const int n = static_cast<int>(x_.size()), mdep = ni_ + nc_, p = static_cast<int>(std::max<size_t>(ns, 1));
  X_ = myalloc2(n, p);
  Y_ = myalloc2(mdep, p);
  yv_.assign(static_cast<size_t>(mdep), 0.0);
  recorded_ = true;
  ++tapes_;
}

bool TapedRhs::replay(const double* y, const double* f, const double* const* s, bool seed_params,
                      double* const* sdot, int ns) {
  if (!recorded_) return false;
  const int nstate = 2 * ni_ + nc_, n = static_cast<int>(x_.size()), mdep = ni_ + nc_;
  std::copy(y, y + nstate, x_.begin());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < ns; ++j)
      X_[i][j] = i < nstate ? s[j][i] : (seed_params && i - nstate == j ? 1.0 : 0.0);
  int rc = 0;
  {
    QuietStderr quiet;  // a changed comparison is reported through rc
    rc = fov_forward(tag_, mdep, n, ns, x_.data(), X_, yv_.data(), Y_);
  }
  if (!reproduces(rc, f)) {
    ++rejections_;
    return false;
  }
  for (int j = 0; j < ns; ++j) {
    for (int i = 0; i < ni_; ++i) {
      sdot[j][i] = s[j][ni_ + i];
      sdot[j][ni_ + i] = Y_[i][j];
    }
    for (int c = 0; c < nc_; ++c) sdot[j][2 * ni_ + c] = Y_[ni_ + c][j];
  }
  ++replays_;
  return true;
}

bool TapedRhs::reproduces(int rc, const double* f) const {
  bool valid = rc >= 0;
  for (int k = 0; valid && k < ni_ + nc_; ++k) {
    const double ref = f[ni_ + k];
    valid = std::abs(yv_[static_cast<size_t>(k)] - ref) <= kReplayTolerance * (1.0 + std::abs(ref));
  }
  return valid;
}

bool TapedRhs::gradient(const double* y, const double* f, const double* lambda, double* g) {
  if (!recorded_) return false;
  const int nstate = 2 * ni_ + nc_, n = static_cast<int>(x_.size()), mdep = ni_ + nc_;
  std::copy(y, y + nstate, x_.begin());
  int rc = 0;
  {
    QuietStderr quiet;  // a changed comparison is reported through rc
    rc = zos_forward(tag_, mdep, n, 1, x_.data(), yv_.data());
  }
  if (!reproduces(rc, f)) {
    ++rejections_;
    return false;
  }
  // ẏ = [ż_i; z̈_i; ẋ_c]: the tape's dependents are z̈_i and ẋ_c, weighed by λ's last two parts;
  // the first part's ż_i = ż_i adds λ_1 to the gradient with respect to ż_i.
  u_.assign(lambda + ni_, lambda + nstate);
  gw_.resize(static_cast<size_t>(n));
  fos_reverse(tag_, mdep, n, u_.data(), gw_.data());
  std::copy(gw_.begin(), gw_.end(), g);
  for (int i = 0; i < ni_; ++i) g[ni_ + i] += lambda[i];
  ++replays_;
  return true;
}

}  // namespace camber
