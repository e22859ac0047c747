#pragma once
// Cancellation and progress of a run, for front ends that run the engine in a worker thread (the
// Qt application) or want a live fraction (the batch's bar). A RunControl is installed on the
// thread that runs (ScopedRunControl); the integrator loop, the equilibrium and the study runner
// poll it: after every integrator step (a few milliseconds of CPU for the coach, also with
// sensitivities), so a cancel takes effect well within 0.2 s, and the run ends by throwing
// Cancelled. Any other thread may call cancel(). Without an installed control nothing is polled
// beyond one thread-local pointer test.
#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>

namespace camber {

class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled by the user") {}
};

class RunControl {
 public:
  // Thread-safe: asks the run to stop at its next poll.
  void cancel() { cancel_.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return cancel_.load(std::memory_order_relaxed); }
  // Called on the running thread, at most every `progress_interval` seconds of wall time:
  // `fraction` in [0, 1] of the whole run (-1 when unknown) and a short note in plain words
  // ("step_steer: t = 2.31 s of 6 s", "sweep map: 12 of 64 evaluations").
  std::function<void(double fraction, const std::string& note)> on_progress;
  double progress_interval = 0.05;  // [s]

 private:
  std::atomic<bool> cancel_{false};
};

// The control of the runs on the calling thread, or nullptr.
RunControl* currentRunControl();

// Installs `c` on this thread for the scope's lifetime (nesting restores the outer one).
class ScopedRunControl {
 public:
  explicit ScopedRunControl(RunControl* c);
  ~ScopedRunControl();
  ScopedRunControl(const ScopedRunControl&) = delete;
  ScopedRunControl& operator=(const ScopedRunControl&) = delete;

 private:
  RunControl* previous_;
};

// Throws Cancelled when this thread's control was cancelled.
void pollCancel();

// Progress within the current simulation (t in [t0, t1]) and of the task around it. A study sets
// the task ("sweep map", evaluation i of n) and simulations report their time inside it.
struct ProgressScope {
  ProgressScope(std::string label, double begin, double end);  // this task covers [begin, end] of the run
  ~ProgressScope();
  ProgressScope(const ProgressScope&) = delete;
  ProgressScope& operator=(const ProgressScope&) = delete;
  std::string label;
  double begin, end;
  ProgressScope* outer;
};
// Report progress `local` in [0, 1] of the innermost task, with a note (throttled).
void reportProgress(double local, const std::string& note);
// Whether a report now would reach anyone (a control with a callback, its interval elapsed):
// lets hot loops skip composing the note.
bool progressWanted();

}  // namespace camber
