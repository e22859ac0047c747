// libcamber-report.so: the batch report of `camber run` (Qt Charts rendered off-screen) as a
// module of the camber executable (app/modules.hpp).
#include <cstdio>

#include "app/modules.hpp"
#include "gui/report/report.hpp"

namespace camber::app {
namespace {

class Module final : public ReportModule {
 public:
  std::string write(const nlohmann::json& results, const std::string& dir) const override {
    // Off-screen Qt (no display needed); created only now, after every worker process has been
    // forked and has finished.
    camber::report::HeadlessQt qt;
    const camber::report::ReportResult r = camber::report::writeReport(results, dir);
    size_t figures = 0;
    for (const std::string& f : r.files)
      if (f.size() > 4 && f.compare(f.size() - 4, 4, ".png") == 0) ++figures;
    std::fprintf(stderr, "camber run: report: %zu figures (PNG and SVG)%s\n", figures,
                 r.skipped.empty() ? "" : ", some skipped (nothing to draw)");
    for (const std::string& s : r.skipped) std::fprintf(stderr, "camber run: report: skipped %s\n", s.c_str());
    return dir + "/index.html";
  }
};

}  // namespace
}  // namespace camber::app

extern "C" __attribute__((visibility("default"))) const void* camber_report_module() {
  static const camber::app::Module m;
  return static_cast<const camber::app::ReportModule*>(&m);
}
