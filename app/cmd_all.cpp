// Every headless subcommand on one CLI11 application: main() and the command-line fuzz target
// (tests/fuzz/fuzz_cli.cpp) build the same parser.
#include "app/commands.hpp"

namespace camber::app {

void registerAll(CLI::App& app) {
  app.require_subcommand(1);
  registerCheck(app);
  registerSimulate(app);
  registerStudy(app);
  registerEquilibrium(app);
  registerSensitivity(app);
  registerEvaluate(app);
  registerFdStudy(app);
  registerTire(app);
  registerKinematics(app);
  registerRun(app);
  registerGui(app);
  registerRender(app);
}

}  // namespace camber::app
