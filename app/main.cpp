// camber: the command-line entry point. Headless subcommands (check, simulate, study, ...).
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <unistd.h>

#include "app/commands.hpp"
#include "app/modules.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/run_control.hpp"

namespace {

// Progress of the simulations of a long command on a terminal (stderr): the innermost task, its
// simulated time, percent and an estimate of the time left, redrawn in place at most 4 times a
// second and erased at the end. Nothing when stderr is not a terminal.
class TerminalProgress {
 public:
  explicit TerminalProgress(bool on) {
    if (!on) return;
    control_.progress_interval = 0.25;
    start_ = std::chrono::steady_clock::now();
    control_.on_progress = [this](double f, const std::string& note) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      if (el < 1.0) return;  // quick commands stay silent
      char eta[48] = "";
      if (f > 0.02 && f < 1.0) std::snprintf(eta, sizeof eta, ", about %.0f s left", el * (1.0 - f) / f);
      std::fprintf(stderr, "\r\033[K%3.0f %% %s%s", 100.0 * (f < 0 ? 0.0 : f), note.c_str(), eta);
      std::fflush(stderr);
      drawn_ = true;
    };
  }
  ~TerminalProgress() {
    if (drawn_) std::fprintf(stderr, "\r\033[K");
  }
  camber::RunControl* control() { return control_.on_progress ? &control_ : nullptr; }

 private:
  camber::RunControl control_;
  std::chrono::steady_clock::time_point start_;
  bool drawn_ = false;
};

int finish(int code) {
  camber::app::mpiFinalize();
  return code;
}
}  // namespace

int main(int argc, char** argv) {
  try {
    camber::app::mpiInitIfLaunched(&argc, &argv);  // only under mpirun (camber run on a cluster)
  } catch (const std::exception& e) {
    std::fprintf(stderr, "camber: cannot start MPI: %s\n", e.what());
    return 1;
  }
  CLI::App app{"Camber: dynamic response optimization of multibody vehicle models (SI units)"};
  camber::app::registerAll(app);
  // Output line by line, also into a pipe (a long command is never silent mid-line).
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  // Commands whose simulations report progress on a terminal (the others print their own).
  bool progress = false;
  if (argc > 1)
    for (const char* c : {"simulate", "sensitivity", "evaluate", "fd-study", "render", "equilibrium"})
      progress = progress || std::strcmp(argv[1], c) == 0;
  TerminalProgress bar(progress && ::isatty(STDERR_FILENO));
  camber::ScopedRunControl scoped(bar.control());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command-line error is bad input: exit 2, as documented
    // (CLI11's own codes, 105 to 109, are not part of Camber's contract).
    if (e.get_exit_code() == 0) return finish(app.exit(e));  // --help, --version
    std::cerr << "camber: error: " << e.what() << "\nRun with --help for more information.\n";
    return finish(2);
  } catch (const camber::InputError& e) {
    std::cerr << "camber: error: " << e.what() << '\n';
    return finish(2);
  } catch (const camber::NumericalError& e) {
    std::cerr << "camber: numerical failure " << e.what() << '\n';
    return finish(3);
  } catch (const std::exception& e) {
    std::cerr << "camber: error: " << e.what() << '\n';
    return finish(1);
  }
  return finish(0);
}
