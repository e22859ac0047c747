#pragma once
// Chart builders: one function per figure of a Camber results document (results.json,
// docs/results-format.md; paper figures in brackets). Each returns a new QChart that the caller
// owns (QChartView::setChart takes it over; otherwise delete it), or nullptr when the document
// holds nothing that figure could show (a missing study, fewer than two design variables, no
// run of that channel, ...). Missing members and failed points (status "failed", psi and f null)
// are tolerated: such points are drawn where they can be (a failed point has a design x) and left
// out where they cannot (it has no objectives).
//
// The same builders serve the GUI, live in a QChartView, and the batch report, rendered off
// screen (gui/charts/render.hpp), so a figure in a report is the figure in the window.
// They read the JSON only; they do not depend on the engine.
#include <cstddef>
#include <string>

#include <QtCharts/QChart>
#include <nlohmann/json.hpp>

namespace camber::charts {

using Json = nlohmann::json;

// Design space of a sweep [Fig. 7a]: its points in x-space, the first two design variables
// (feasible blue, infeasible red, failed grey crosses), the sweep's non-dominated points ringed,
// the initial design (black star) and the optimum of every optimize study in `results`.
QChart* designSpaceChart(const Json& results, const Json& sweep);

// Objective space [Fig. 7b]: normalised objectives f[0] against f[1] of the sweep's points (may be
// null: fronts only), the front of every pareto study as a line with markers, the initial
// design, the optimum of every optimize study and the sweep's non-dominated set.
QChart* objectiveSpaceChart(const Json& results, const Json* sweep);

// Optimization history [Fig. 8], one entry per iteration (history entries whose "iteration"
// exceeds every earlier one): the normalised design variables x_j against the iteration ...
QChart* designHistoryChart(const Json& results, const Json& optimize);
// ... and gamma with the normalised objectives f_i against the iteration.
QChart* objectiveHistoryChart(const Json& results, const Json& optimize);

// Time histories of one maneuver's channel, initial design against the optimum of each study
// [Figs. 9a, 9b], from results["runs"].
QChart* timeHistoryChart(const Json& results, const std::string& maneuver, const std::string& channel);

// Sensitivity ranking of maneuver `m` of a sensitivity study [Table 2, Figs. 4, 5]: horizontal
// bars of the normalised sensitivity of the top `top` parameters, largest on top; a log axis when
// the values span more than two decades.
QChart* sensitivityRankingChart(const Json& sensitivity, size_t m, size_t top = 10);
// What a ranking ranks on, for labels: symbol "q" and unit "m or rad" for joint coordinates (or
// entries without a channel unit, as older results have), else "y", the channel when all entries
// share one ("vehicle.cg.ay"), and the channels' units ("m/s²").
struct RankedQuantity {
  std::string symbol, channel, unit;
};
RankedQuantity rankedQuantity(const Json& ranking);
// Normalised sensitivity time histories of maneuver `m` for one channel, one line per parameter.
QChart* sensitivityHistoryChart(const Json& sensitivity, size_t m, const std::string& channel);

// Multistart: the start and end of each run in design space (first two variables), a line from
// each start to its end, ends coloured by cluster, failed ends as crosses.
QChart* multistartChart(const Json& results, const Json& multistart);

}  // namespace camber::charts
