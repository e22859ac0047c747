#pragma once
// Parts of the headless executable that link heavy libraries live in modules that `camber` loads
// only when a command needs them: the off-screen renderer (OSMesa, which brings LLVM) for
// `camber render` and the frames of `camber run`, the batch report (Qt Widgets, Charts, Svg)
// for `camber run`, and Open MPI for `camber run` under mpirun. Linked into the executable they
// cost every process 0.06 s, 0.03 s and about 2 ms of CPU time at start-up (dynamic loading and
// relocation): the first two were half of a whole `camber simulate` of the step steer, Open MPI
// 3 % of it (`camber --version` 5.8-6.1 -> 4.0-4.1 ms; README, "Layout").
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/render/camera.hpp"
#include "engine/render/gl_renderer.hpp"
#include "engine/render/offscreen/offscreen.hpp"  // render::Image (the header links nothing)
#include "engine/render/scene.hpp"
#include "engine/study/executor.hpp"

namespace camber::app {

// An OSMesa context with the engine's renderer in it (engine/render/offscreen/offscreen.hpp).
class OffscreenContext {
 public:
  virtual ~OffscreenContext() = default;
  // One frame; throws render::RenderError.
  virtual render::Image render(const render::Scene& scene, const render::Pose& pose, const render::OrbitCamera& camera,
                               int width, int height, const render::RenderOptions& options) = 0;
  // render::writePng: atomically, InputError naming the path.
  virtual void writePng(const std::string& path, const render::Image& image) const = 0;
  virtual std::string description() const = 0;
};

// The entry of libcamber-offscreen.so (symbol camber_offscreen_module).
class OffscreenModule {
 public:
  virtual ~OffscreenModule() = default;
  // Throws render::RenderError when OSMesa cannot create the context.
  virtual std::unique_ptr<OffscreenContext> open(int samples) const = 0;
};

// The entry of libcamber-report.so (symbol camber_report_module).
class ReportModule {
 public:
  virtual ~ReportModule() = default;
  // Writes DIR/figures/*.png|svg and DIR/index.html; returns the index path.
  virtual std::string write(const nlohmann::json& results, const std::string& dir) const = 0;
};

// The entry of libcamber-mpi.so (symbol camber_mpi_module): Open MPI, built when it is found at
// configure time (libopenmpi-dev).
class MpiModule {
 public:
  virtual ~MpiModule() = default;
  virtual void init(int* argc, char*** argv) const = 0;  // MPI_Init unless MPI is initialised
  virtual void finalize() const = 0;                     // MPI_Finalize unless done
  virtual int rank() const = 0;                          // in MPI_COMM_WORLD
  virtual int size() const = 0;
  // Every rank runs the same program; each study's tasks are dealt over the ranks and the
  // results exchanged, so every rank goes on identically (rank 0 alone journals and writes).
  virtual std::unique_ptr<Executor> executor() const = 0;
};

// MPI for `camber run` on a cluster. mpiInitIfLaunched loads libcamber-mpi.so and initialises
// MPI only in a process that mpirun started (Open MPI sets OMPI_COMM_WORLD_SIZE, PMI launchers
// PMI_SIZE) and only when Camber was built with Open MPI; it throws std::runtime_error when the
// module cannot be loaded. Otherwise the others report one rank, makeMpiExecutor() returns null
// and mpiFinalize() does nothing.
void mpiInitIfLaunched(int* argc, char*** argv);
void mpiFinalize();
int mpiRank();
int mpiSize();
std::unique_ptr<Executor> makeMpiExecutor();

// The modules, loaded on first use from beside the executable (the build tree: build/app/) or
// from ../lib/camber (an installation). Throws std::runtime_error naming the file, the places
// looked in and the loader's reason.
const OffscreenModule& offscreenModule();
const ReportModule& reportModule();

}  // namespace camber::app
