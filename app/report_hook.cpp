#include "app/report_hook.hpp"

#include <cstdio>

#ifdef CAMBER_WITH_REPORT
#include "gui/report/report.hpp"
#endif

namespace camber::app {

#ifdef CAMBER_WITH_REPORT
std::string writeReportFor(const nlohmann::json& results, const std::string& dir) {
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
#else
std::string writeReportFor(const nlohmann::json&, const std::string&) {
  std::fprintf(stderr, "camber run: this build has no report (configured with -DCAMBER_BUILD_GUI=OFF): "
                       "results.json and the CSV tables only\n");
  return "";
}
#endif

}  // namespace camber::app
