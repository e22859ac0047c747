#pragma once
// The catalogue of the figures a results document calls for: which builder of charts.hpp applies
// to which study (or run), under which file name and caption. The batch report renders every
// entry; the GUI can list them and build one on demand.
//
// File stems (unique; <study>, <maneuver>, <channel> are slugs of the names in the file):
//   design-space_<sweep>, objective-space_<sweep> (or objective-space_<pareto> without a sweep),
//   history-x_<optimize>, history-f_<optimize>, multistart_<multistart>,
//   sensitivity-ranking_<study>_<maneuver>, sensitivity-history_<study>_<maneuver>_<channel>,
//   time-history_<maneuver>_<channel>.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "gui/charts/charts.hpp"

namespace camber::charts {

struct FigureSpec {
  std::string file;      // file stem, unique, [a-z0-9_-] only
  std::string caption;   // one sentence: what the figure shows
  long study = -1;       // index in results["studies"] it belongs to; -1: the runs
  // Builds the chart (caller owns it; nullptr when nothing turned out drawable). Holds pointers
  // into the results document: call it only while that document lives, unchanged.
  std::function<QChart*()> build;
};

// Every figure that applies to `results`, in report order; `top` parameters in the rankings.
std::vector<FigureSpec> figureCatalogue(const Json& results, size_t top = 10);

}  // namespace camber::charts
