#include "app/report_hook.hpp"

#include <cstdio>

#include "app/modules.hpp"

namespace camber::app {

#ifdef CAMBER_WITH_REPORT
std::string writeReportFor(const nlohmann::json& results, const std::string& dir) {
  return reportModule().write(results, dir);  // libcamber-report.so, loaded now
}
#else
std::string writeReportFor(const nlohmann::json&, const std::string&) {
  std::fprintf(stderr, "camber run: this build has no report (configured with -DCAMBER_BUILD_GUI=OFF): "
                       "results.json and the CSV tables only\n");
  return "";
}
#endif

}  // namespace camber::app
