#pragma once
// Runs of the engine for the application, one at a time (ADOL-C is process-global), in a worker
// thread so that the GUI never blocks. The worker validates a copy of the project document,
// calls the session façade (runManeuver, runSensitivity, runStudy) with a RunControl, and hands
// the outcome back to the GUI thread through a queued signal; progress reports are marshalled
// the same way. cancel() stops a run at the engine's next poll (after an integrator step).
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <QMetaType>
#include <QObject>
#include <QString>
#include <nlohmann/json.hpp>

#include "engine/core/run_control.hpp"
#include "engine/session/session.hpp"

QT_BEGIN_NAMESPACE
class QThread;
QT_END_NAMESPACE

namespace camber::gui {

using RunPtr = std::shared_ptr<const session::ManeuverRun>;

struct RunRequest {
  enum class Kind { Maneuvers, Sensitivity, Study } kind = Kind::Maneuvers;
  std::vector<size_t> maneuvers;        // Maneuvers: the entries to run, in order
  std::vector<std::string> parameters;  // Sensitivity: empty for the model's design parameters
  int histories = 3;                    // Sensitivity: time histories of the top parameters
  std::string study;                    // Study: its name, empty for every study in order
  QString title;                        // what the status bar says ("step steer", "study map")
};

struct RunOutcome {
  enum class Status { Ok, Cancelled, Failed } status = Status::Ok;
  int id = 0;
  RunRequest request;
  QString error;              // Failed: the engine's message (file and JSON pointer, or time and cause)
  QString errorKind;          // "input", "numerical" or "internal"
  std::vector<RunPtr> runs;   // Maneuvers: the runs that finished, in request order
  std::vector<size_t> runManeuvers;  // the entry index of each run
  nlohmann::json results;     // Sensitivity, Study: the results document
  double seconds = 0.0;       // wall time of the run
  double cancelLatency = -1;  // Cancelled: from cancel() to the end of the worker [s]
};
using OutcomePtr = std::shared_ptr<const RunOutcome>;

class RunManager : public QObject {
  Q_OBJECT
 public:
  explicit RunManager(QObject* parent = nullptr);
  ~RunManager() override;  // cancels and waits for a run in progress

  bool busy() const { return thread_ != nullptr; }
  QString currentTitle() const { return title_; }
  // Starts a run on a copy of `doc` (validated in the worker); the id of the run, or 0 when a
  // run is already in progress.
  int start(const session::ProjectDocument& doc, RunRequest request);
  // Asks the run in progress to stop (it ends with Status::Cancelled); no-op when idle.
  void cancel();
  // Waits for the worker to end (shutdown): true when it ended within `ms`.
  bool wait(int ms);

 signals:
  void started(int id, const QString& title);
  void progress(int id, double fraction, const QString& note);  // fraction in [0, 1] or -1
  void finished(camber::gui::OutcomePtr outcome);

 private:
  void done(std::shared_ptr<RunOutcome> outcome);
  QThread* thread_ = nullptr;
  std::shared_ptr<RunControl> control_;
  std::shared_ptr<std::chrono::steady_clock::time_point> cancelAt_;
  int nextId_ = 1;
  QString title_;
};

}  // namespace camber::gui

Q_DECLARE_METATYPE(camber::gui::OutcomePtr)
