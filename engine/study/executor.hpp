#pragma once
// Executors map independent tasks (sweep points, multistart runs, Pareto rankings) onto cores.
// ADOL-C keeps global state (tapes, the traceless direction count, a shared memory pool), so AD
// work cannot run on two threads at once: the parallel executor uses worker *processes*, forked
// from the caller once its state is ready (project loaded, cache filled), so a worker starts
// with everything the caller knows. Tasks go to idle workers as indices over a pipe; results
// and intermediate records (finished evaluations, for the journal) come back as JSON lines.
// The serial executor is the reference: both call `on_record` for every record and `on_done`
// for every task, in the caller's process, and studies store results by task index, so the
// numbers do not depend on the executor or the number of jobs.
#include <functional>
#include <memory>

#include <nlohmann/json.hpp>

namespace camber {

class Executor {
 public:
  using Emit = std::function<void(const nlohmann::json&)>;
  using Work = std::function<nlohmann::json(size_t task, const Emit& emit)>;
  virtual ~Executor() = default;
  // Runs tasks 0..n-1. `work` runs in a worker (or here, serially); an exception in it, or a
  // worker that dies, gives the task a result {"error": "..."} (the other tasks go on).
  virtual void map(size_t n, const Work& work, const std::function<void(const nlohmann::json&)>& on_record,
                   const std::function<void(size_t, const nlohmann::json&)>& on_done) = 0;
  virtual int jobs() const = 0;
};

// jobs <= 1: serial; otherwise that many worker processes.
std::unique_ptr<Executor> makeExecutor(int jobs);

// The MPI executor (`camber run` under mpirun on a cluster) is not in the engine: it lives in
// the executable's module libcamber-mpi.so (app/modules/mpi_module.cpp, app/modules.hpp), so
// that only processes launched by mpirun load Open MPI.

}  // namespace camber
