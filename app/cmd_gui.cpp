// camber gui [PROJECT.json] [...]: starts the desktop application, camber-gui, with the same
// arguments. It is looked for beside this executable (an installation: PREFIX/bin), in the build
// tree (build/app/camber -> build/gui/app/camber-gui) and then in PATH.
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "engine/core/errors.hpp"

namespace camber::app {

namespace {

std::string findGui() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const fs::path& cand : {exe.parent_path() / "camber-gui", exe.parent_path() / ".." / "gui" / "app" / "camber-gui"})
      if (fs::is_regular_file(cand, ec) && ::access(cand.c_str(), X_OK) == 0) return fs::weakly_canonical(cand, ec).string();
  }
  if (const char* path = std::getenv("PATH")) {
    std::string p = path;
    size_t start = 0;
    while (start <= p.size()) {
      const size_t end = p.find(':', start);
      const std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!dir.empty()) {
        const fs::path cand = fs::path(dir) / "camber-gui";
        if (fs::is_regular_file(cand, ec) && ::access(cand.c_str(), X_OK) == 0) return cand.string();
      }
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  return {};
}

}  // namespace

void registerGui(CLI::App& app) {
  auto* cmd = app.add_subcommand("gui", "The desktop application (camber-gui) on a project: camber gui [PROJECT.json]");
  cmd->allow_extras();
  cmd->prefix_command();  // everything after `gui` goes to camber-gui as given
  cmd->callback([cmd] {
    const std::string gui = findGui();
    if (gui.empty())
      throw InputError("camber gui", "",
                       "the desktop application camber-gui is not built or not installed (looked beside camber, "
                       "in the build tree's gui/app/ and in PATH); build it with the Qt libraries "
                       "(-DCAMBER_BUILD_GUI=ON, target camber-gui)");
    std::vector<std::string> args = {gui};
    for (const std::string& a : cmd->remaining()) {
      // The project (the argument that is not an option) must exist: bad input, said here with the
      // file's name, before the application starts (and before it could fail for want of a display).
      std::error_code ec;
      if (!a.empty() && a[0] != '-' && !std::filesystem::is_regular_file(a, ec))
        throw InputError(a, "", std::filesystem::exists(a, ec) ? "not a project file (a folder?)"
                                                               : "no such project file");
      args.push_back(a);
    }
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(gui.c_str(), argv.data());
    throw InputError("camber gui", "", "cannot start " + gui + ": " + std::strerror(errno));
  });
}

}  // namespace camber::app
