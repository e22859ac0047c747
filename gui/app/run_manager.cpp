#include "gui/app/run_manager.hpp"

#include <QThread>

namespace camber::gui {

RunManager::RunManager(QObject* parent) : QObject(parent) { qRegisterMetaType<OutcomePtr>(); }

RunManager::~RunManager() {
  cancel();
  if (thread_) {
    thread_->wait();
    delete thread_;
  }
}

int RunManager::start(const session::ProjectDocument& doc, RunRequest request) {
  if (busy()) return 0;
  const int id = nextId_++;
  title_ = request.title;
  auto control = std::make_shared<RunControl>();
  auto cancelAt = std::make_shared<std::chrono::steady_clock::time_point>();
  control_ = control;
  cancelAt_ = cancelAt;
  // Progress: the engine calls on_progress on the worker (throttled to progress_interval); the
  // report crosses to the GUI thread as a queued call. For several maneuvers the fraction is
  // that of the whole request.
  auto slot = std::make_shared<int>(0);
  const int parts = request.kind == RunRequest::Kind::Maneuvers ? std::max<int>(1, int(request.maneuvers.size())) : 1;
  control->progress_interval = 0.05;
  control->on_progress = [this, id, slot, parts](double fraction, const std::string& note) {
    const double f = fraction < 0 ? -1.0 : (*slot + std::min(1.0, fraction)) / parts;
    const QString text = QString::fromStdString(note);
    QMetaObject::invokeMethod(this, [this, id, f, text] { emit progress(id, f, text); }, Qt::QueuedConnection);
  };
  thread_ = QThread::create([this, doc, request, id, control, slot] {
    auto out = std::make_shared<RunOutcome>();
    out->id = id;
    out->request = request;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const Project project = doc.project();
      switch (request.kind) {
        case RunRequest::Kind::Maneuvers:
          for (size_t k = 0; k < request.maneuvers.size(); ++k) {
            *slot = int(k);
            auto run = std::make_shared<session::ManeuverRun>(
                session::runManeuver(project, request.maneuvers[k], control.get()));
            out->runs.push_back(std::move(run));
            out->runManeuvers.push_back(request.maneuvers[k]);
          }
          break;
        case RunRequest::Kind::Sensitivity:
          out->results = session::runSensitivity(project, request.parameters, request.histories, control.get());
          break;
        case RunRequest::Kind::Study:
          out->results = session::runStudy(project, request.study, control.get());
          break;
      }
      out->status = RunOutcome::Status::Ok;
    } catch (const Cancelled&) {
      out->status = RunOutcome::Status::Cancelled;
    } catch (const InputError& e) {
      out->status = control->cancelled() ? RunOutcome::Status::Cancelled : RunOutcome::Status::Failed;
      out->errorKind = "input";
      out->error = QString::fromStdString(e.what());
    } catch (const NumericalError& e) {
      out->status = control->cancelled() ? RunOutcome::Status::Cancelled : RunOutcome::Status::Failed;
      out->errorKind = "numerical";
      out->error = QString::fromStdString(e.what());
    } catch (const std::exception& e) {
      out->status = control->cancelled() ? RunOutcome::Status::Cancelled : RunOutcome::Status::Failed;
      out->errorKind = "internal";
      out->error = QString::fromStdString(e.what());
    }
    const auto t1 = std::chrono::steady_clock::now();
    out->seconds = std::chrono::duration<double>(t1 - t0).count();
    QMetaObject::invokeMethod(this, [this, out] { done(out); }, Qt::QueuedConnection);
  });
  // The engine's recursions and Eigen temporaries live on the stack: give the worker room.
  thread_->setStackSize(64u << 20);
  thread_->setObjectName("camber-run");
  thread_->start();
  emit started(id, title_);
  return id;
}

void RunManager::cancel() {
  if (!control_ || control_->cancelled()) return;
  *cancelAt_ = std::chrono::steady_clock::now();
  control_->cancel();
}

bool RunManager::wait(int ms) {
  if (!thread_) return true;
  const bool ended = ms < 0 ? thread_->wait() : thread_->wait(QDeadlineTimer(ms));
  return ended;
}

void RunManager::done(std::shared_ptr<RunOutcome> outcome) {
  // Cancel latency: from cancel() to this moment, when the GUI thread learns the run ended.
  if (outcome->status == RunOutcome::Status::Cancelled && cancelAt_ && control_ && control_->cancelled())
    outcome->cancelLatency = std::chrono::duration<double>(std::chrono::steady_clock::now() - *cancelAt_).count();
  if (thread_) {
    thread_->wait();
    delete thread_;
    thread_ = nullptr;
  }
  control_.reset();
  cancelAt_.reset();
  title_.clear();
  emit finished(std::move(outcome));
}

}  // namespace camber::gui
