#pragma once
// The result views of the Camber application (gui/panels): plain QWidgets that show what the
// engine returned (runs of maneuvers, results documents of docs/results-format.md) with the
// chart builders of gui/charts. They hold no physics and call no engine function; the
// application (gui/app) feeds them and reacts to their signals.
#include <memory>
#include <string>
#include <vector>

#include <QString>
#include <QWidget>
#include <nlohmann/json.hpp>

#include "engine/session/session.hpp"

QT_BEGIN_NAMESPACE
class QChartView;
QT_END_NAMESPACE

namespace camber::panels {

using RunPtr = std::shared_ptr<const camber::session::ManeuverRun>;

// Chart and series export, shared by every panel (files written atomically with QSaveFile; a
// failed write leaves the target untouched and returns false with the reason in `error`).
bool exportChartPng(QChartView* view, const QString& path, QSize size, QString* error = nullptr);
bool exportChartSvg(QChartView* view, const QString& path, QSize size, QString* error = nullptr);

// Time histories of runs: a searchable channel tree (vehicle, tires, joints, bodies, forces,
// energy, ...: every channel of the runs, grouped by the prefix of its name), a chart of the
// checked channels with the units on the axes (one value axis per unit), zoom (rubber band,
// wheel) and pan (drag with the middle button or arrow keys), reset (double click or Home), a
// vertical time cursor, and overlays: every run added is drawn, with its label in the legend.
class TimeHistoryPanel : public QWidget {
  Q_OBJECT
 public:
  explicit TimeHistoryPanel(QWidget* parent = nullptr);
  ~TimeHistoryPanel() override;
  // Adds a run under `label` ("initial", "after edit 3", "optimum (minimax)"); runs of the same
  // maneuver overlay; at most `maxRuns()` are kept (oldest dropped).
  void addRun(const QString& label, RunPtr run);
  void clearRuns();
  int runCount() const;
  int maxRuns() const { return 6; }
  // Channels shown (full channel names such as "vehicle.ay"); unknown names are ignored.
  void setChannels(const QStringList& names);
  QStringList channels() const;
  // The channel tree's filter text (substring, case-insensitive).
  void setFilter(const QString& text);
  int visibleChannelCount() const;  // channels the tree shows under the current filter
  void setCursorTime(double t);      // [s]
  double cursorTime() const;
  QChartView* chartView() const;
  // The shown series as CSV: a column "t [s]" then one column per (run, channel) "label: name [unit]".
  bool exportCsv(const QString& path, QString* error = nullptr) const;
  // The labels of the runs kept, oldest first (a run added under a label already kept replaces it).
  QStringList runLabels() const;
 signals:
  void cursorMoved(double t);  // the user clicked or dragged the time cursor [s]

 private:
  struct State;
  std::unique_ptr<State> s_;
  void rebuildTree();
  void applyFilter();
  void rebuildChart();
  void updateCursor();
  void moveCursorByUser(double t);
};

// The sensitivity ranking of a results document's sensitivity study: a maneuver selector, a
// sortable table (rank, parameter, unit, normalised sensitivity, raw, where, when) and a bar
// chart of the top parameters; selecting a parameter (table row or bar) shows its sensitivity
// time histories (the paper's Figs. 4, 5) when the document has them.
class SensitivityPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SensitivityPanel(QWidget* parent = nullptr);
  ~SensitivityPanel() override;
  // `results` holds a study of kind "sensitivity" (the first one is shown).
  void setResults(const nlohmann::json& results);
  void clear();
  int maneuverCount() const;
  void setManeuver(int index);
  int rowCount() const;                  // ranking rows of the shown maneuver
  QString parameterAt(int row) const;    // in the table's current sort order
  void selectParameter(const QString& name);
  QChartView* rankingView() const;
  QChartView* historyView() const;
  QString selectedParameter() const;  // empty when none
  // The ranking of the shown maneuver, in the table's order, as CSV (header with units).
  bool exportCsv(const QString& path, QString* error = nullptr) const;
 signals:
  void parameterSelected(const QString& name);

 private:
  struct State;
  std::unique_ptr<State> s_;
  void fillTable();
  void rebuildRanking();
  void rebuildHistory();
  void setSelection(const QString& name, bool fromTable);
};

// Design space and objective space of a results document (sweeps, Pareto fronts, optima):
// feasible and infeasible points in two colours, failed ones as crosses, the Pareto front, the
// initial point and the optimum. Hovering a point shows its design values (with units) and
// objectives in a tooltip; clicking a point emits designPointActivated with its EVAL object.
class DesignSpacePanel : public QWidget {
  Q_OBJECT
 public:
  explicit DesignSpacePanel(QWidget* parent = nullptr);
  ~DesignSpacePanel() override;
  void setResults(const nlohmann::json& results);
  void clear();
  QChartView* designView() const;
  QChartView* objectiveView() const;
  int pointCount() const;  // points drawn in the design view (all studies)
  // (the shown sweep's points in file order, then the optimum of every optimize study, then the
  // initial design; failed points count when they have a design x)
  // The text a hover on point i shows, and the EVAL object a click on it emits (tests, scripting).
  QString tooltipForPoint(int i) const;
  nlohmann::json pointAt(int i) const;
  void activatePoint(int i);
  // Sweeps of the document (a document with several shows one at a time; the first by default).
  int sweepCount() const;
  void setSweep(int index);
  // Every point of the design view as CSV: design values with units, objectives, constraints.
  bool exportCsv(const QString& path, QString* error = nullptr) const;
 signals:
  void designPointActivated(const nlohmann::json& point);

 private:
  struct State;
  std::unique_ptr<State> s_;
  void rebuild();
  void highlight(int view, int i);
};

// Optimization history (the paper's Fig. 8): design variables and objectives against the
// iteration, for the chosen optimize study of a results document.
class HistoryPanel : public QWidget {
  Q_OBJECT
 public:
  explicit HistoryPanel(QWidget* parent = nullptr);
  ~HistoryPanel() override;
  void setResults(const nlohmann::json& results);
  void clear();
  int studyCount() const;
  void setStudy(int index);
  QChartView* designView() const;
  QChartView* objectiveView() const;
  // The iterations of the shown study as CSV (x, b with units, f, ψ with units, γ).
  bool exportCsv(const QString& path, QString* error = nullptr) const;

 private:
  struct State;
  std::unique_ptr<State> s_;
  void rebuild();
};

}  // namespace camber::panels
