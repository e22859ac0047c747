#pragma once
// The sensitivity right-hand side from an ADOL-C tape (SensitivityMethod::Tape), the
// cross-check of the traceless default.
//
// The tape records the double model code run on the taping scalar (::adouble) through the whole
// evaluation, with independents [z_i; ż_i; x_c; b_j] (states and the chosen parameters) and
// dependents [z̈_i; ẋ_c]. It is replayed in vector forward mode (fov_forward) with the seeds
// [s_j; e_j], one direction per parameter. A tape holds the control flow and the constants of the
// state it was recorded at (damper segment, tire contact, the bump under a wheel, LU pivoting,
// the driven input at that time, the Newton starting point), so before its derivatives are used
// at another state the replay is checked:
//   - ADOL-C reports a changed comparison on the tape (fov_forward's return code < 0), or
//   - the replayed ẏ differs from the double evaluation at the same state (a branch, the time
//     input or the position Newton's convergence changed);
// either one means a changed branch, and the caller records a new tape at the current state.
#include <memory>
#include <vector>

#include "engine/multibody/data.hpp"

namespace camber {

class TapedRhs {
 public:
  TapedRhs(const Model& m, std::vector<int> params, short tag);
  ~TapedRhs();
  TapedRhs(const TapedRhs&) = delete;
  TapedRhs& operator=(const TapedRhs&) = delete;

  // Record at the state of `d` (evaluated in double at time t: dependent coordinates converged).
  void record(const Data<double>& d, double t);
  // Derivatives along [s_j; e_j] (e_j only when seed_params) at y, for the first ns directions:
  // sdot[j] = [s_j(ż part); dz̈_i; dẋ_c]. f is the double ẏ at y. Returns false (sdot untouched)
  // when the tape is not valid at y (see above).
  bool replay(const double* y, const double* f, const double* const* s, bool seed_params, double* const* sdot,
              int ns);
  // One reverse sweep (zos_forward keeping its values, then fos_reverse) at y: g = λᵀ [∂f/∂y,
  // ∂f/∂b] (n_state + the tape's parameters), the gradient of the scalar λᵀ f(y; b) whatever the
  // number of parameters: what an adjoint method's backward equation (λᵀ ∂f/∂y) and parameter
  // quadrature (λᵀ ∂f/∂b) need. f is the double ẏ at y (the same validity check as replay).
  // Returns false (g untouched) when the tape is not valid at y.
  bool gradient(const double* y, const double* f, const double* lambda, double* g);
  // Forget the tape (its independents are the coordinates of a partition that has been
  // replaced): the next replay fails and the caller records a new tape.
  void invalidate() { recorded_ = false; }
  long tapes() const { return tapes_; }
  long replays() const { return replays_; }
  long rejections() const { return rejections_; }

 private:
  const Model& m_;
  std::vector<int> params_;
  short tag_;
  bool recorded_ = false;
  int ni_ = 0, nc_ = 0;        // independent coordinates, controller states at recording
  std::vector<double> x_;      // independents' values at recording (parameters at the end)
  double** X_ = nullptr;       // n × p seeds
  double** Y_ = nullptr;       // m × p tangents
  std::vector<double> yv_;     // replayed values
  std::vector<double> u_, gw_; // reverse sweep: weights of the dependents, gradient
  long tapes_ = 0, replays_ = 0, rejections_ = 0;
  void freeWork();
  // The replay at the current independents (rc from the forward sweep) reproduces f.
  bool reproduces(int rc, const double* f) const;
};

}  // namespace camber
