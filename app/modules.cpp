#include "app/modules.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>
#include <vector>

namespace camber::app {

namespace {

// dlopen of `file` beside the executable or in ../lib/camber; the entry function `symbol`
// returns the module's object. Loaded once, never unloaded.
const void* loadModule(const std::string& file, const char* symbol) {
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
    void* h = ::dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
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

}  // namespace

const OffscreenModule& offscreenModule() {
  static const auto* m = static_cast<const OffscreenModule*>(loadModule("libcamber-offscreen.so", "camber_offscreen_module"));
  return *m;
}

const ReportModule& reportModule() {
  static const auto* m = static_cast<const ReportModule*>(loadModule("libcamber-report.so", "camber_report_module"));
  return *m;
}

}  // namespace camber::app
