#include "app/modules.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace camber::app {

namespace {

// dlopen of `file` beside the executable or in ../lib/camber; the entry function `symbol`
// returns the module's object. Loaded once, never unloaded. `scope` RTLD_LOCAL, or RTLD_GLOBAL
// for Open MPI: it dlopens its own components, and an Open MPI built without linking them to
// libmpi finds its symbols in the global scope only (Debian's components work either way: the
// mpirun test passes with both).
const void* loadModule(const std::string& file, const char* symbol, int scope = RTLD_LOCAL) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> places;
  if (!ec) places = {exe.parent_path() / file, exe.parent_path() / ".." / "lib" / "camber" / file};
  std::string reasons;
  for (const fs::path& p : places) {
    if (!fs::exists(p, ec)) {
      reasons += "\n  " + p.string() + ": not there";
      continue;
    }
    void* h = ::dlopen(p.c_str(), RTLD_NOW | scope);
    if (!h) {
      const char* why = ::dlerror();
      reasons += "\n  " + p.string() + ": " + (why ? why : "cannot be loaded");
      continue;
    }
    using Entry = const void* (*)();
    const auto entry = reinterpret_cast<Entry>(::dlsym(h, symbol));
    if (!entry) {
      reasons += "\n  " + p.string() + ": has no entry " + symbol + " (a module of another Camber version?)";
      continue;
    }
    return entry();
  }
  throw std::runtime_error("the module " + file + " of this camber executable cannot be loaded (it is built with camber, " +
                           "target of the same name, and installed beside it or in ../lib/camber):" + reasons);
}

// The MPI module once mpiInitIfLaunched has loaded it (null: not under mpirun, or no MPI).
const MpiModule* g_mpi = nullptr;

}  // namespace

void mpiInitIfLaunched(int* argc, char*** argv) {
#ifdef CAMBER_WITH_MPI
  if (g_mpi || (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE"))) return;
  const auto* m = static_cast<const MpiModule*>(loadModule("libcamber-mpi.so", "camber_mpi_module", RTLD_GLOBAL));
  m->init(argc, argv);
  g_mpi = m;
#else
  (void)argc;
  (void)argv;
#endif
}

void mpiFinalize() {
  if (g_mpi) g_mpi->finalize();
}

int mpiRank() { return g_mpi ? g_mpi->rank() : 0; }

int mpiSize() { return g_mpi ? g_mpi->size() : 1; }

std::unique_ptr<Executor> makeMpiExecutor() { return g_mpi ? g_mpi->executor() : nullptr; }

const OffscreenModule& offscreenModule() {
  static const auto* m = static_cast<const OffscreenModule*>(loadModule("libcamber-offscreen.so", "camber_offscreen_module"));
  return *m;
}

const ReportModule& reportModule() {
  static const auto* m = static_cast<const ReportModule*>(loadModule("libcamber-report.so", "camber_report_module"));
  return *m;
}

}  // namespace camber::app
