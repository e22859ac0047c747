#pragma once
// The optimisation problem the studies share: an Evaluator, the normalisation that makes the
// objectives comparable, and a cache of every evaluation by design point. The cache is what
// makes an objective one function: a value run and a sensitivity run of the same design differ by
// the integration error (the sensitivities take part in the error test and change the steps), so
// the cache keeps them apart, and a gradient-based study asks for sensitivity runs only (also
// where NLopt wants a value only): a line search never sees a second function. Value-only
// studies (sweeps, derivative-free methods) use value runs only. What the journal holds is what
// --resume serves again, exactly.
//
// Normalisation (docs/optimization.md):
//   "initial": f_i = (psi_i - psi_i(b0)) / |psi_i(b0)|: 0 at the initial design, -0.05 for a 5 %
//              improvement; the min-max then improves both objectives by the same fraction.
//   "none":    f_i = psi_i.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "engine/study/evaluator.hpp"

namespace camber {

class Problem {
 public:
  using Sink = std::function<void(const nlohmann::json&)>;
  Problem(Evaluator& ev, Normalisation n) : ev_(&ev), norm_(n) {}
  Evaluator& evaluator() const { return *ev_; }
  const std::vector<DesignVariable>& variables() const { return ev_->variables(); }
  size_t dimension() const { return ev_->dimension(); }
  size_t numObjectives() const { return ev_->objectives().size(); }
  size_t numConstraints() const { return ev_->constraints().size(); }

  // Fixes the normalisation from the evaluation at the initial design (f = 0 there).
  void setReference(const DesignEvaluation& initial);
  const std::vector<double>& offset() const { return offset_; }
  const std::vector<double>& scale() const { return scale_; }
  bool hasReference() const { return !scale_.empty(); }

  // The evaluation at x (cached): a sensitivity run when `gradient`, a value run otherwise.
  const DesignEvaluation& at(const std::vector<double>& x, bool gradient);
  // The cache as records, and back (journal, worker processes). absorb() ignores a point it has.
  nlohmann::json record(const DesignEvaluation& raw) const;
  void absorb(const nlohmann::json& record);
  // Where newly computed evaluations go (the journal, or the pipe of a worker process).
  void setSink(Sink s) { sink_ = std::move(s); }
  const Sink& sink() const { return sink_; }
  long computed() const { return computed_; }
  long simulations() const { return simulations_; }

 private:
  static std::string key(const std::vector<double>& x, bool gradient);
  const DesignEvaluation& store(DesignEvaluation raw);
  void normalise(DesignEvaluation& e) const;
  Evaluator* ev_;
  Normalisation norm_;
  std::vector<double> offset_, scale_;
  std::map<std::string, DesignEvaluation> cache_;  // node-based: references stay valid
  Sink sink_;
  long computed_ = 0, simulations_ = 0;
};

}  // namespace camber
