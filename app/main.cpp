// camber: the command-line entry point. Headless subcommands (check, simulate, study, ...).
#include <iostream>

#include "app/commands.hpp"
#include "engine/core/errors.hpp"
#include "engine/study/executor.hpp"

namespace {
int finish(int code) {
  camber::mpiFinalize();
  return code;
}
}  // namespace

int main(int argc, char** argv) {
  camber::mpiInitIfLaunched(&argc, &argv);  // only under mpirun (camber run on a cluster)
  CLI::App app{"Camber: dynamic response optimization of multibody vehicle models (SI units)"};
  app.require_subcommand(1);
  camber::app::registerCheck(app);
  camber::app::registerSimulate(app);
  camber::app::registerStudy(app);
  camber::app::registerEquilibrium(app);
  camber::app::registerSensitivity(app);
  camber::app::registerEvaluate(app);
  camber::app::registerFdStudy(app);
  camber::app::registerTire(app);
  camber::app::registerRun(app);
  camber::app::registerGui(app);
  camber::app::registerRender(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command-line error is bad input: exit 2, as documented
    // (CLI11's own codes, 105 to 109, are not part of Camber's contract).
    return finish(app.exit(e) == 0 ? 0 : 2);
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
