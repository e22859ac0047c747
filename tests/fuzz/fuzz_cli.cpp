// libFuzzer target for Camber's command line: the fuzz input is an argument list (arguments
// separated by newlines or NUL bytes) given to the `camber` application exactly as main() builds
// it (every subcommand registered with its options and validators). The commands' work is not run:
// each subcommand's callback is replaced by the command-line checks it starts with (--set
// NAME=VALUE pairs). A parse may end in CLI::ParseError (main() exits 2, or 0 for --help) or
// camber::InputError (exit 2); any other exception, a crash or undefined behaviour is a finding
// (it would reach main() as exit 1, "error", or worse).
// The options live in each command's static variables, as in the program; a value given by one
// input can remain for the next, which the program never sees (it parses once).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/commands.hpp"
#include "app/options.hpp"
#include "engine/core/errors.hpp"

namespace {

std::vector<std::string> splitArguments(const uint8_t* data, size_t size) {
  std::vector<std::string> args{"camber"};
  std::string cur;
  for (size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n' || c == '\0') {
      args.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) args.push_back(cur);
  return args;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> args = splitArguments(data, size);
  if (args.size() > 64) return 0;  // a command line is short; long ones only slow the search down
  CLI::App app{"camber"};
  camber::app::registerAll(app);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    sub->callback([sub] {
      if (const CLI::Option* set = sub->get_option_no_throw("--set")) (void)camber::app::parseSets(set->results());
      for (const char* list : {"--params", "--channel", "--steps"})
        if (const CLI::Option* o = sub->get_option_no_throw(list))
          for (const std::string& r : o->results()) (void)camber::app::splitCommaList(r);
    });
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
  } catch (const camber::InputError&) {
  }
  return 0;
}
