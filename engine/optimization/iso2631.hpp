#pragma once
// Whole-body vibration after ISO 2631-1:1997 (Annex A): the frequency weightings Wk (vertical,
// seat surface) and Wd (horizontal), band limiting (0.4 Hz high pass, 100 Hz low pass, Q = 1/√2)
// included, as analog transfer functions; their exact discretisation for sampled signals; the
// weighted r.m.s. value and the vibration dose value (VDV).
//
// The filter is linear and time-invariant, so the weighted signal of a parameter sensitivity is
// the sensitivity of the weighted signal: the comfort objectives' gradients come from the same
// filter applied to the sensitivity channels (engine/optimization/objectives.cpp).
#include <complex>
#include <memory>
#include <string>
#include <vector>

namespace camber::iso2631 {

enum class Weighting { Wk, Wd };

// "Wk" or "Wd".
const char* name(Weighting w);

// W(j 2π f) of the analog weighting: H_h H_l H_t H_s of Annex A with the parameters of its Table A.2
// (Wk: f3 = f4 = 12.5 Hz, Q4 = 0.63, f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91; Wd: f3 = f4
// = 2 Hz, Q4 = 0.63, no upward step). f in Hz.
std::complex<double> response(Weighting w, double f);

// The weighted signal of u(t) sampled at strictly increasing times t: the analog filter driven by
// u interpolated linearly between samples (first-order hold), integrated exactly from sample to
// sample (matrix exponential of the filter's state-space form), starting in the steady state of
// the first sample's value (a constant input from -∞). Same length as u.
class Filter {
 public:
  explicit Filter(Weighting w);
  ~Filter();
  std::vector<double> apply(const std::vector<double>& t, const std::vector<double>& u);

 private:
  struct Impl;
  std::unique_ptr<Impl> p_;
};

// Weighted r.m.s. a_w = sqrt(1/T ∫ a² dt) [m/s²] and VDV = (∫ a⁴ dt)^¼ [m/s^1.75] of a (weighted)
// signal over the whole record, trapezoidal rule on the samples. The gradient forms take the
// signal's derivative da with respect to one parameter: d a_w = (1 / (T a_w)) ∫ a da dt and
// d VDV = VDV⁻³ ∫ a³ da dt (0 for a zero signal).
double rms(const std::vector<double>& t, const std::vector<double>& a);
double vdv(const std::vector<double>& t, const std::vector<double>& a);
double rmsDerivative(const std::vector<double>& t, const std::vector<double>& a, const std::vector<double>& da);
double vdvDerivative(const std::vector<double>& t, const std::vector<double>& a, const std::vector<double>& da);

}  // namespace camber::iso2631
