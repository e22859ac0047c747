// The figure catalogue (see figures.hpp): walks the studies and runs in file order.
#include "gui/charts/figures.hpp"

#include <algorithm>
#include <set>
#include <utility>

#include "gui/charts/json_access.hpp"

namespace camber::charts {

namespace {

// Keeps file stems unique ("a", "a-2", "a-3", ...).
class StemSet {
 public:
  std::string unique(const std::string& stem) {
    std::string s = stem;
    for (int k = 2; !used_.insert(s).second; ++k) s = stem + "-" + std::to_string(k);
    return s;
  }

 private:
  std::set<std::string> used_;
};

std::string studyName(const Json& study, const char* fallback) { return text(study, "name", fallback); }

}  // namespace

std::vector<FigureSpec> figureCatalogue(const Json& results, size_t top) {
  std::vector<FigureSpec> out;
  StemSet stems;
  auto add = [&](const std::string& stem, std::string caption, long study, std::function<QChart*()> build) {
    out.push_back({stems.unique(stem), std::move(caption), study, std::move(build)});
  };
  const Json* studies = arrayMember(results, "studies");
  const auto sweeps = studiesOfKind(results, "sweep");
  const auto fronts = studiesOfKind(results, "pareto");
  for (size_t i = 0; studies && i < studies->size(); ++i) {
    const Json& s = (*studies)[i];
    const long index = static_cast<long>(i);
    const std::string kind = text(s, "kind");
    if (kind == "sweep") {
      const std::string name = studyName(s, "sweep");
      add("design-space_" + slug(name),
          "Design space of the sweep \"" + name +
              "\": points in normalised coordinates of the first two design variables, by feasibility; "
              "non-dominated points ringed; initial design and optima.",
          index, [&results, &s] { return designSpaceChart(results, s); });
      add("objective-space_" + slug(name),
          "Objective space of the sweep \"" + name +
              "\": normalised objectives f[0], f[1] of its points (failed points have none), the Pareto "
              "fronts, the initial design and the optima.",
          index, [&results, &s] { return objectiveSpaceChart(results, &s); });
    } else if (kind == "pareto" && sweeps.empty() && fronts.front().index == i) {
      // Without a sweep the fronts get an objective-space figure of their own (with a sweep they
      // are drawn over its points).
      const std::string name = studyName(s, "pareto");
      add("objective-space_" + slug(name),
          "Objective space: the Pareto front(s) in normalised objectives f[0], f[1], the initial design "
          "and the optima.",
          index, [&results] { return objectiveSpaceChart(results, nullptr); });
    } else if (kind == "optimize") {
      const std::string name = studyName(s, "optimize");
      add("history-x_" + slug(name),
          "Optimization \"" + name + "\": normalised design variables at each iteration.", index,
          [&results, &s] { return designHistoryChart(results, s); });
      add("history-f_" + slug(name),
          "Optimization \"" + name + "\": normalised objectives and γ at each iteration.", index,
          [&results, &s] { return objectiveHistoryChart(results, s); });
    } else if (kind == "multistart") {
      const std::string name = studyName(s, "multistart");
      add("multistart_" + slug(name),
          "Multistart \"" + name + "\": each run's start and end in design space, ends by cluster.", index,
          [&results, &s] { return multistartChart(results, s); });
    } else if (kind == "sensitivity") {
      const std::string name = studyName(s, "sensitivity");
      const Json* maneuvers = arrayMember(s, "maneuvers");
      for (size_t m = 0; maneuvers && m < maneuvers->size(); ++m) {
        const Json& man = (*maneuvers)[m];
        const std::string mname = text(man, "maneuver", "maneuver " + std::to_string(m + 1));
        if (arrayMember(man, "ranking"))
          add("sensitivity-ranking_" + slug(name) + "_" + slug(mname),
              "Sensitivity ranking, " + mname + ": the largest normalised sensitivity of each of the top " +
                  std::to_string(top) + " parameters.",
              index, [&s, m, top] { return sensitivityRankingChart(s, m, top); });
        std::vector<std::string> channels;
        if (const Json* hs = arrayMember(man, "histories"))
          for (const Json& h : *hs) {
            const std::string c = text(h, "channel");
            if (std::find(channels.begin(), channels.end(), c) == channels.end()) channels.push_back(c);
          }
        for (const std::string& c : channels)
          add("sensitivity-history_" + slug(name) + "_" + slug(mname) + "_" + slug(c),
              "Normalised sensitivity of " + (c.empty() ? std::string("the channel") : c) + " against time, " + mname +
                  ", for the top parameters.",
              index, [&s, m, c] { return sensitivityHistoryChart(s, m, c); });
      }
    }
  }
  // Time histories: one figure per (maneuver, channel) of results["runs"], in file order.
  std::vector<std::pair<std::string, std::string>> seen;
  if (const Json* runs = arrayMember(results, "runs"))
    for (const Json& r : *runs) {
      std::pair<std::string, std::string> key{text(r, "maneuver"), text(r, "channel")};
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
      seen.push_back(key);
      add("time-history_" + slug(key.first) + "_" + slug(key.second),
          key.first + ": " + key.second + " against time, initial design and optimum.", -1,
          [&results, key] { return timeHistoryChart(results, key.first, key.second); });
    }
  return out;
}

}  // namespace camber::charts
