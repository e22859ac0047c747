// libcamber-mpi.so: Open MPI for `camber run` under mpirun, loaded by the executable only when
// mpirun launched it (app/modules.hpp). Linked into `camber`, Open MPI cost every process 1.6 ms
// of CPU time and 100 page faults at start-up, 2.8 % of a plain step-steer run.
//
// The MPI executor: every rank runs the same deterministic study program (SPMD); at each map()
// the tasks are dealt round-robin over the ranks, each rank runs its own, and the results and
// records are exchanged (MPI_Allgatherv of their JSON) so that every rank sees every result, in
// task order, and goes on identically. Only rank 0 journals, prints and writes files (the
// caller's business). The serial executor is the reference: the numbers are the same (a test
// runs mpirun -n 2).
#include <mpi.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/modules.hpp"
#include "engine/study/executor.hpp"

namespace camber::app {
namespace {

class MpiExecutor final : public Executor {
 public:
  MpiExecutor() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int jobs() const override { return size_; }

  void map(size_t n, const Work& work, const std::function<void(const nlohmann::json&)>& on_record,
           const std::function<void(size_t, const nlohmann::json&)>& on_done) override {
    // This rank's tasks, with the records they emit.
    nlohmann::json mine = nlohmann::json::array();
    for (size_t i = static_cast<size_t>(rank_); i < n; i += static_cast<size_t>(size_)) {
      nlohmann::json records = nlohmann::json::array();
      nlohmann::json r;
      try {
        r = work(i, [&](const nlohmann::json& rec) { records.push_back(rec); });
      } catch (const std::exception& e) {
        r = {{"error", e.what()}};
      }
      mine.push_back({{"task", i}, {"records", records}, {"result", r}});
    }
    const std::string bytes = mine.dump();
    int len = static_cast<int>(bytes.size());
    std::vector<int> lens(static_cast<size_t>(size_)), offs(static_cast<size_t>(size_), 0);
    MPI_Allgather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, MPI_COMM_WORLD);
    long total = 0;
    for (int k = 0; k < size_; ++k) {
      offs[static_cast<size_t>(k)] = static_cast<int>(total);
      total += lens[static_cast<size_t>(k)];
    }
    if (total > 2000000000L) throw std::runtime_error("MPI executor: the results of one study exceed 2 GB");
    std::string all(static_cast<size_t>(total), '\0');
    MPI_Allgatherv(bytes.data(), len, MPI_CHAR, all.data(), lens.data(), offs.data(), MPI_CHAR, MPI_COMM_WORLD);
    std::vector<nlohmann::json> by_task(n);
    for (int k = 0; k < size_; ++k) {
      const nlohmann::json part = nlohmann::json::parse(all.substr(static_cast<size_t>(offs[static_cast<size_t>(k)]),
                                                                   static_cast<size_t>(lens[static_cast<size_t>(k)])));
      for (const auto& t : part) by_task[t["task"].get<size_t>()] = t;
    }
    for (size_t i = 0; i < n; ++i) {
      for (const auto& rec : by_task[i]["records"]) on_record(rec);
      on_done(i, by_task[i]["result"]);
    }
  }

 private:
  int rank_ = 0, size_ = 1;
};

class Module final : public MpiModule {
 public:
  void init(int* argc, char*** argv) const override {
    int ready = 0;
    MPI_Initialized(&ready);
    if (!ready) MPI_Init(argc, argv);
  }
  void finalize() const override {
    int ready = 0, done = 0;
    MPI_Initialized(&ready);
    MPI_Finalized(&done);
    if (ready && !done) MPI_Finalize();
  }
  int rank() const override {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
  }
  int size() const override {
    int s = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &s);
    return s;
  }
  std::unique_ptr<Executor> executor() const override { return std::make_unique<MpiExecutor>(); }
};

}  // namespace
}  // namespace camber::app

extern "C" __attribute__((visibility("default"))) const void* camber_mpi_module() {
  static const camber::app::Module m;
  return static_cast<const camber::app::MpiModule*>(&m);
}
