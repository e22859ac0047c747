#include "engine/core/run_control.hpp"

#include <chrono>

namespace camber {
namespace {

thread_local RunControl* t_control = nullptr;
thread_local ProgressScope* t_scope = nullptr;
thread_local std::chrono::steady_clock::time_point t_last_report{};

}  // namespace

RunControl* currentRunControl() { return t_control; }

ScopedRunControl::ScopedRunControl(RunControl* c) : previous_(t_control) { t_control = c; }
ScopedRunControl::~ScopedRunControl() { t_control = previous_; }

void pollCancel() {
  if (t_control && t_control->cancelled()) throw Cancelled();
}

ProgressScope::ProgressScope(std::string l, double b, double e)
    : label(std::move(l)), begin(b), end(e), outer(t_scope) {
  t_scope = this;
}
ProgressScope::~ProgressScope() { t_scope = outer; }

bool progressWanted() {
  const RunControl* c = t_control;
  if (!c || !c->on_progress) return false;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_last_report).count() >= c->progress_interval;
}

void reportProgress(double local, const std::string& note) {
  RunControl* c = t_control;
  if (!c || !c->on_progress) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - t_last_report).count() < c->progress_interval && local < 1.0) return;
  t_last_report = now;
  double f = local < 0 ? 0.0 : (local > 1 ? 1.0 : local);
  std::string text = note;
  for (const ProgressScope* s = t_scope; s; s = s->outer) {
    f = s->begin + f * (s->end - s->begin);
    if (!s->label.empty()) text = text.empty() ? s->label : s->label + ": " + text;
  }
  c->on_progress(local < 0 ? -1.0 : f, text);
}

}  // namespace camber
