#pragma once
// The main window of camber-gui: the project (parameter table and maneuver form, docks on the
// left), the result views (time histories, sensitivity, design space, optimization history:
// tabs in the middle), the 3D view with its playback bar (dock on the right), the list of runs,
// the log and the edit history (docks at the bottom). It edits the project through the
// ProjectController, runs the engine through the RunManager and shows what comes back. No
// physics here.
#include <map>
#include <memory>
#include <vector>

#include <QMainWindow>
#include <QSize>
#include <QString>
#include <nlohmann/json.hpp>

#include "gui/app/run_manager.hpp"

QT_BEGIN_NAMESPACE
class QAction;
class QChartView;
class QComboBox;
class QDockWidget;
class QLabel;
class QListWidget;
class QMenu;
class QPlainTextEdit;
class QProgressBar;
class QTabWidget;
QT_END_NAMESPACE

namespace camber::panels {
class TimeHistoryPanel;
class SensitivityPanel;
class DesignSpacePanel;
class HistoryPanel;
}  // namespace camber::panels
namespace camber::view3d {
class SceneView;
class PlaybackBar;
}  // namespace camber::view3d

namespace camber::gui {

class ProjectController;
class ParameterTable;
class ManeuverForm;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  enum class View { TimeHistories, Sensitivity, DesignSpace, OptimizationHistory };

  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Interactive (default): errors also in message boxes, a prompt before unsaved edits are lost,
  // file dialogs. Off (tests, screenshots): the log and the status bar only, never a modal dialog.
  void setInteractive(bool on) { interactive_ = on; }
  bool interactive() const { return interactive_; }

  // Project files: false with the reason in lastError() (also in the log and the status bar).
  bool openProject(const QString& path);
  // A project file, or a model file to start a new project from (drag and drop, command line).
  bool openFile(const QString& path);
  bool newProjectFromModel(const QString& modelPath);
  bool saveProject();
  bool saveProjectAs(const QString& path);
  QString lastError() const { return lastError_; }

  // Runs (one at a time): false when a run is in progress or no project is open.
  bool runManeuver(int index = -1);  // -1: the maneuver shown in the form
  bool runAllManeuvers();
  bool runSensitivity();
  bool runStudy(const QString& name);  // empty: every study of the project in order
  void cancelRun();
  bool isRunning() const;

  // Exports: false with the reason in lastError(). The chart is the current view's (the one last
  // clicked when the view has two); PNG or SVG by the suffix.
  bool exportChart(const QString& path, QSize size = QSize(1200, 800));
  bool exportScene(const QString& path, QSize size = QSize(1280, 720));
  bool exportCsv(const QString& path);
  QChartView* currentChartView() const;

  void showView(View view);
  void show3dView();
  void setCameraPreset(const QString& name);  // "chase", "side", "top", "iso"

  // Results received, oldest first: their labels (with the stale badge) and whether they were
  // computed with other values than the project's current ones.
  int resultCount() const { return int(results_.size()); }
  QString resultLabel(int i) const;
  bool resultStale(int i) const;
  int staleCount() const;  // newest results of each kind that are stale
  QString staleStatusText() const;
  QString viewTitle(View view) const;  // tab text, with the stale badge

  // The parts (tests, the screenshot driver).
  ProjectController* controller() const { return controller_; }
  RunManager* runManager() const { return runs_; }
  ParameterTable* parameterTable() const { return parameters_; }
  ManeuverForm* maneuverForm() const { return form_; }
  panels::TimeHistoryPanel* timeHistoryPanel() const { return timeHistory_; }
  panels::SensitivityPanel* sensitivityPanel() const { return sensitivity_; }
  panels::DesignSpacePanel* designSpacePanel() const { return designSpace_; }
  panels::HistoryPanel* historyPanel() const { return history_; }
  view3d::SceneView* sceneView() const { return scene_; }
  view3d::PlaybackBar* playbackBar() const { return playback_; }
  QTabWidget* resultTabs() const { return tabs_; }
  QDockWidget* parametersDock() const { return parametersDock_; }
  QDockWidget* maneuverDock() const { return maneuverDock_; }
  QDockWidget* sceneDock() const { return sceneDock_; }
  QDockWidget* logDock() const { return logDock_; }
  QPlainTextEdit* log() const { return log_; }

  static QStringList recentFiles();

 signals:
  // After the views were updated with a run's outcome (ok, cancelled or failed).
  void runFinished(camber::gui::OutcomePtr outcome);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  struct Result {
    int number = 0;
    QString label;
    RunRequest::Kind kind = RunRequest::Kind::Maneuvers;
    size_t maneuver = 0;
    QString key;            // what a newer result of the same kind replaces: "maneuver:0", "sensitivity", "study:map"
    std::string signature;  // of the inputs when the run started
    RunPtr run;
    std::shared_ptr<const nlohmann::json> results;
    double seconds = 0.0;
  };
  struct Pending {
    QString values;                                  // valuesLabel() when the run started
    std::map<size_t, std::string> maneuverSignature; // per maneuver
    std::string projectSignature;
  };

  void createActions();
  void createMenus();
  void createDocks();
  void createStatusBar();
  bool startRun(RunRequest request);
  void onStarted(int id, const QString& title);
  void onProgress(int id, double fraction, const QString& note);
  void onFinished(OutcomePtr outcome);
  void addResult(Result r);
  void showResult(int index);
  void updateStale();
  void updateActions();
  void updateTitle();
  void rebuildStudyMenu();
  void rebuildRecentMenu();
  void addRecent(const QString& path);
  void onDocumentReplaced();
  void onDesignPointActivated(const nlohmann::json& point);
  bool maybeSave();
  void fail(const QString& message, const QString& title);
  void logLine(const QString& text, bool error = false);
  void openFileDialog();
  void newFromModelDialog();
  bool saveAsDialog();
  void exportChartDialog();
  void exportSceneDialog();
  void exportCsvDialog();
  void openDropped(const QString& path);
  QString shortManeuverName(size_t i) const;
  void checkGl();
  void readSettings();
  void writeSettings();
  bool eventFilter(QObject* watched, QEvent* event) override;

  bool interactive_ = true;
  QString lastError_;
  ProjectController* controller_;
  RunManager* runs_;
  std::map<int, Pending> pending_;
  std::vector<Result> results_;
  int resultNumber_ = 0;
  int shownSensitivity_ = -1, shownStudy_ = -1, shownScene_ = -1;  // indices into results_
  bool rerunAfterRun_ = false;
  QStringList defaultChannels_;

  ParameterTable* parameters_ = nullptr;
  ManeuverForm* form_ = nullptr;
  panels::TimeHistoryPanel* timeHistory_ = nullptr;
  panels::SensitivityPanel* sensitivity_ = nullptr;
  panels::DesignSpacePanel* designSpace_ = nullptr;
  panels::HistoryPanel* history_ = nullptr;
  view3d::SceneView* scene_ = nullptr;
  view3d::PlaybackBar* playback_ = nullptr;
  QLabel* glNote_ = nullptr;
  QComboBox* camera_ = nullptr;
  bool noGl_ = false;  // the platform has no OpenGL: the 3D view stays hidden
  QTabWidget* tabs_ = nullptr;
  QDockWidget *parametersDock_ = nullptr, *maneuverDock_ = nullptr, *sceneDock_ = nullptr;
  QDockWidget *runsDock_ = nullptr, *logDock_ = nullptr, *editsDock_ = nullptr;
  QListWidget* runList_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QLabel* runLabel_ = nullptr;
  QLabel* staleLabel_ = nullptr;
  QProgressBar* progress_ = nullptr;
  std::map<int, QChartView*> lastChart_;  // per tab: the chart view last clicked

  QAction *newAct_, *openAct_, *saveAct_, *saveAsAct_, *quitAct_;
  QAction *undoAct_, *redoAct_, *findAct_;
  QAction *runManeuverAct_, *runAllAct_, *sensitivityAct_, *studyAllAct_, *cancelAct_;
  QAction *exportChartAct_, *exportSceneAct_, *exportCsvAct_;
  QAction *playAct_, *shortcutsAct_, *aboutAct_;
  QAction* viewActs_[4] = {};
  QMenu *recentMenu_ = nullptr, *studyMenu_ = nullptr, *viewMenu_ = nullptr;
};

}  // namespace camber::gui
