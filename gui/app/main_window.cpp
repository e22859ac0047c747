#include "gui/app/main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QGuiApplication>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QSettings>
#include <QStatusBar>
#include <QTabBar>
#include <QTabWidget>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <QUndoView>
#include <QVBoxLayout>
#include <QtCharts/QChartView>

#include "gui/app/bundled.hpp"
#include "gui/app/maneuver_form.hpp"
#include "gui/app/parameter_table.hpp"
#include "gui/app/project_controller.hpp"
#include "gui/panels/panels.hpp"
#include "gui/view3d/scene_view.hpp"

namespace camber::gui {

namespace {
constexpr int kMaxRecent = 8;
const QColor kStaleColour(0xc0, 0x60, 0x00);  // orange: computed with other values

QString viewName(MainWindow::View v) {
  switch (v) {
    case MainWindow::View::TimeHistories: return QObject::tr("Time histories");
    case MainWindow::View::Sensitivity: return QObject::tr("Sensitivity");
    case MainWindow::View::DesignSpace: return QObject::tr("Design space");
    case MainWindow::View::OptimizationHistory: return QObject::tr("Optimization history");
  }
  return {};
}

// The channels a maneuver is judged by: lateral acceleration and roll for a step steer (handling),
// bodywork vertical acceleration for the bumps (comfort), a_y, steer and roll for a steady state.
QStringList defaultChannelsFor(const std::string& kind) {
  if (kind == "step_steer") return {"vehicle.ay", "vehicle.roll"};
  if (kind == "speed_bumps") return {"vehicle.az"};
  if (kind == "steady_state") return {"vehicle.cg.ay", "steer.fl", "vehicle.sprung.roll"};
  if (kind == "lane_change") return {"vehicle.cg.y", "vehicle.cg.ay", "vehicle.yaw_rate"};
  return {"vehicle.speed"};
}

// Can this platform give an OpenGL context at all? (The offscreen platform of the tests cannot;
// there a QOpenGLWidget shown in a window makes Qt 6.4's backing store flush crash, so the 3D view
// is then kept hidden and a note says why.)
bool platformOpenGL(QString* why) {
  QOpenGLContext context;
  if (!context.create()) {
    *why = QObject::tr("no OpenGL context on the \"%1\" platform").arg(QGuiApplication::platformName());
    return false;
  }
  QOffscreenSurface surface;
  surface.setFormat(context.format());
  surface.create();
  if (!surface.isValid() || !context.makeCurrent(&surface)) {
    *why = QObject::tr("an OpenGL context cannot be made current on the \"%1\" platform")
               .arg(QGuiApplication::platformName());
    return false;
  }
  context.doneCurrent();
  return true;
}

// Does a JSON file look like a project ("format": "camber-project/...") rather than a model?
bool looksLikeProject(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return true;  // let open() report why
  const QByteArray head = f.read(4096);
  return head.contains("\"camber-project/");
}
}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), controller_(new ProjectController(this)), runs_(new RunManager(this)) {
  setObjectName("CamberMainWindow");
  setAcceptDrops(true);
  setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks | QMainWindow::AllowNestedDocks);

  timeHistory_ = new panels::TimeHistoryPanel;
  sensitivity_ = new panels::SensitivityPanel;
  designSpace_ = new panels::DesignSpacePanel;
  history_ = new panels::HistoryPanel;
  tabs_ = new QTabWidget;
  tabs_->setObjectName("resultTabs");
  tabs_->setDocumentMode(true);
  tabs_->addTab(timeHistory_, viewName(View::TimeHistories));
  tabs_->addTab(sensitivity_, viewName(View::Sensitivity));
  tabs_->addTab(designSpace_, viewName(View::DesignSpace));
  tabs_->addTab(history_, viewName(View::OptimizationHistory));
  tabs_->setTabToolTip(0, tr("Channels of the maneuver runs against time [s], with units on the axes; runs overlay"));
  tabs_->setTabToolTip(1, tr("Sensitivity ranking (the paper's Table 2) and normalised sensitivity time histories"));
  tabs_->setTabToolTip(2, tr("Design space (normalised design x) and objective space of the studies; click a point to apply it"));
  tabs_->setTabToolTip(3, tr("Design variables and objectives against the optimizer's iterations"));
  setCentralWidget(tabs_);
  // Which chart a two-chart view exports: the one last clicked.
  for (QChartView* v : {timeHistory_->chartView(), sensitivity_->rankingView(), sensitivity_->historyView(),
                        designSpace_->designView(), designSpace_->objectiveView(), history_->designView(),
                        history_->objectiveView()}) {
    if (!v) continue;
    v->viewport()->installEventFilter(this);
  }

  createDocks();
  createActions();
  createMenus();
  createStatusBar();

  connect(controller_, &ProjectController::documentReplaced, this, &MainWindow::onDocumentReplaced);
  connect(controller_, &ProjectController::documentChanged, this, [this] {
    updateStale();
    rebuildStudyMenu();
    updateActions();
  });
  connect(controller_, &ProjectController::dirtyChanged, this, [this] { updateTitle(); });
  connect(controller_, &ProjectController::fileChanged, this, [this] { updateTitle(); });
  connect(runs_, &RunManager::started, this, &MainWindow::onStarted);
  connect(runs_, &RunManager::progress, this, &MainWindow::onProgress);
  connect(runs_, &RunManager::finished, this, &MainWindow::onFinished);
  connect(parameters_, &ParameterTable::editRejected, this,
          [this](const QString& m) { fail(m, tr("Edit refused")); });
  connect(form_, &ManeuverForm::editRejected, this, [this](const QString& m) { fail(m, tr("Edit refused")); });
  connect(form_, &ManeuverForm::currentManeuverChanged, this, [this] { updateActions(); });
  connect(designSpace_, &panels::DesignSpacePanel::designPointActivated, this, &MainWindow::onDesignPointActivated);
  connect(tabs_, &QTabWidget::currentChanged, this, [this] { updateActions(); });

  // The time cursor, both ways: playback and the 3D view <-> the time-history cursor.
  connect(playback_, &view3d::PlaybackBar::timeChanged, this, [this](double t) {
    scene_->setTime(t);
    timeHistory_->setCursorTime(t);
  });
  connect(timeHistory_, &panels::TimeHistoryPanel::cursorMoved, this, [this](double t) {
    scene_->setTime(t);
    playback_->setTime(t);
  });

  readSettings();
  updateTitle();
  updateActions();
}

MainWindow::~MainWindow() {
  runs_->cancel();
  runs_->wait(-1);
  if (noGl_) delete scene_;  // not a child of the window
}

// ---------------------------------------------------------------------------------------------
// Layout

void MainWindow::createDocks() {
  parameters_ = new ParameterTable(controller_);
  parametersDock_ = new QDockWidget(tr("Parameters"), this);
  parametersDock_->setObjectName("parametersDock");
  parametersDock_->setWidget(parameters_);
  addDockWidget(Qt::LeftDockWidgetArea, parametersDock_);

  form_ = new ManeuverForm(controller_);
  maneuverDock_ = new QDockWidget(tr("Maneuvers"), this);
  maneuverDock_->setObjectName("maneuverDock");
  maneuverDock_->setWidget(form_);
  addDockWidget(Qt::LeftDockWidgetArea, maneuverDock_);
  tabifyDockWidget(parametersDock_, maneuverDock_);
  parametersDock_->raise();

  // The 3D view with its camera presets and the playback bar.
  auto* sceneHost = new QWidget;
  auto* v = new QVBoxLayout(sceneHost);
  v->setContentsMargins(2, 2, 2, 2);
  auto* top = new QHBoxLayout;
  auto* camera = camera_ = new QComboBox(sceneHost);
  camera->addItem(tr("Isometric"), "iso");
  camera->addItem(tr("Chase camera"), "chase");
  camera->addItem(tr("Side view"), "side");
  camera->addItem(tr("Top view"), "top");
  camera->setToolTip(tr("Camera preset: frames the vehicle; then drag to orbit, middle drag to pan, wheel to zoom"));
  auto* forces = new QCheckBox(tr("Tire forces"), sceneHost);
  forces->setToolTip(tr("Draw the tire contact forces as arrows [N]"));
  top->addWidget(camera);
  top->addWidget(forces);
  top->addStretch(1);
  v->addLayout(top);
  QString why;
  noGl_ = !platformOpenGL(&why);
  // Without OpenGL the view is kept out of the window (a QOpenGLWidget in a window switches its
  // backing store to GL composition, which crashes where there is no GL): it still answers
  // glAvailable() / glError(), and a note takes its place.
  scene_ = new view3d::SceneView(noGl_ ? nullptr : sceneHost);
  scene_->setMinimumSize(320, 240);
  scene_->setToolTip(tr("The model as run: left drag orbits, middle drag pans, wheel zooms"));
  if (!noGl_) v->addWidget(scene_, 1);
  glNote_ = new QLabel(sceneHost);
  glNote_->setWordWrap(true);
  glNote_->setAlignment(Qt::AlignCenter);
  glNote_->setStyleSheet("QLabel { color: #b00020; }");
  glNote_->hide();
  v->addWidget(glNote_, noGl_ ? 1 : 0);
  if (noGl_) {
    glNote_->setText(tr("3D view unavailable: %1").arg(why));
    glNote_->show();
  }
  playback_ = new view3d::PlaybackBar(sceneHost);
  playback_->setToolTip(tr("Play, pause and scrub the run's time [s]; the time-history cursor follows"));
  v->addWidget(playback_);
  connect(camera, &QComboBox::currentIndexChanged, this,
          [this, camera](int) { scene_->setCameraPreset(camera->currentData().toString()); });
  connect(forces, &QCheckBox::toggled, this, [this](bool on) { scene_->setShowForces(on); });
  scene_->setCameraPreset("iso");  // the first item
  sceneDock_ = new QDockWidget(tr("3D view"), this);
  sceneDock_->setObjectName("sceneDock");
  sceneDock_->setWidget(sceneHost);
  addDockWidget(Qt::RightDockWidgetArea, sceneDock_);

  runList_ = new QListWidget;
  runList_->setToolTip(tr("Results received; a stale one was computed with other values than the current ones. "
                          "Double click to show it."));
  connect(runList_, &QListWidget::itemActivated, this, [this](QListWidgetItem* item) {
    showResult(item->data(Qt::UserRole).toInt());
  });
  runsDock_ = new QDockWidget(tr("Runs"), this);
  runsDock_->setObjectName("runsDock");
  runsDock_->setWidget(runList_);
  addDockWidget(Qt::RightDockWidgetArea, runsDock_);

  log_ = new QPlainTextEdit;
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(5000);
  logDock_ = new QDockWidget(tr("Log"), this);
  logDock_->setObjectName("logDock");
  logDock_->setWidget(log_);
  addDockWidget(Qt::RightDockWidgetArea, logDock_);

  auto* undoView = new QUndoView(controller_->undoStack());
  undoView->setEmptyLabel(tr("<as opened>"));
  undoView->setToolTip(tr("Every edit of the project; click an entry to go back to it"));
  editsDock_ = new QDockWidget(tr("Edits"), this);
  editsDock_->setObjectName("editsDock");
  editsDock_->setWidget(undoView);
  addDockWidget(Qt::RightDockWidgetArea, editsDock_);
  // The 3D view above the runs, the log and the edits on the right; the charts get the middle's
  // whole height.
  splitDockWidget(sceneDock_, runsDock_, Qt::Vertical);
  tabifyDockWidget(runsDock_, logDock_);
  tabifyDockWidget(logDock_, editsDock_);
  runsDock_->raise();

  resizeDocks({parametersDock_, sceneDock_}, {520, 460}, Qt::Horizontal);
  resizeDocks({sceneDock_, runsDock_}, {620, 240}, Qt::Vertical);
}

void MainWindow::createActions() {
  auto make = [this](const QString& text, const QString& tip, const QList<QKeySequence>& keys, auto slot) {
    auto* a = new QAction(text, this);
    a->setShortcuts(keys);
    QString t = tip;
    if (!keys.isEmpty()) t += QString(" (%1)").arg(keys.first().toString(QKeySequence::NativeText));
    a->setToolTip(t);
    a->setStatusTip(tip);
    connect(a, &QAction::triggered, this, slot);
    addAction(a);
    return a;
  };
  newAct_ = make(tr("&New Project from Model…"), tr("A new project for a model file, with the bundled maneuvers"),
                 {QKeySequence::New}, [this] { newFromModelDialog(); });
  openAct_ = make(tr("&Open Project…"), tr("Open a project file (camber-project/1)"), {QKeySequence::Open},
                  [this] { openFileDialog(); });
  saveAct_ = make(tr("&Save"), tr("Save the project"), {QKeySequence::Save}, [this] { saveProject(); });
  saveAsAct_ = make(tr("Save &As…"), tr("Save the project to another file (relative paths are rewritten)"),
                    {QKeySequence::SaveAs}, [this] { saveAsDialog(); });
  quitAct_ = make(tr("&Quit"), tr("Quit Camber"), {QKeySequence::Quit}, [this] { close(); });

  undoAct_ = controller_->undoStack()->createUndoAction(this, tr("&Undo"));
  undoAct_->setShortcuts(QKeySequence::Undo);
  redoAct_ = controller_->undoStack()->createRedoAction(this, tr("&Redo"));
  redoAct_->setShortcuts({QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)});
  addAction(undoAct_);
  addAction(redoAct_);
  // Ctrl+F filters the table or tree that has the focus (parameters, channels); this one reaches
  // the parameters from anywhere.
  findAct_ = make(tr("&Find Parameter"), tr("Filter the parameter table"), {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_F)}, [this] {
    parametersDock_->show();
    parametersDock_->raise();
    parameters_->findChild<QLineEdit*>()->setFocus();
  });

  runManeuverAct_ = make(tr("&Run Maneuver"), tr("Run the maneuver shown in the form"), {QKeySequence(Qt::Key_F5)},
                         [this] { runManeuver(-1); });
  runAllAct_ = make(tr("Run &All Maneuvers"), tr("Run every maneuver of the project in turn"),
                    {QKeySequence(Qt::Key_F6)}, [this] { runAllManeuvers(); });
  sensitivityAct_ = make(tr("&Sensitivity Analysis"),
                         tr("State sensitivities of the model's design parameters on every maneuver (ranking)"),
                         {QKeySequence(Qt::Key_F7)}, [this] { runSensitivity(); });
  studyAllAct_ = make(tr("Run All &Studies"), tr("Every study of the project in order (maps, optima, ...)"),
                      {QKeySequence(Qt::Key_F8)}, [this] { runStudy(QString()); });
  cancelAct_ = make(tr("&Cancel Run"), tr("Stop the run in progress"), {QKeySequence(Qt::Key_Escape)},
                    [this] { cancelRun(); });
  exportChartAct_ = make(tr("Export &Chart…"), tr("The current chart as PNG or SVG"), {QKeySequence(Qt::CTRL | Qt::Key_E)},
                         [this] { exportChartDialog(); });
  exportSceneAct_ = make(tr("Export &3D View…"), tr("The 3D view as PNG"),
                         {QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_E)}, [this] { exportSceneDialog(); });
  exportCsvAct_ = make(tr("Export Series as CS&V…"), tr("The time histories shown, as CSV with units"),
                       {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_E)}, [this] { exportCsvDialog(); });
  playAct_ = make(tr("&Play / Pause"), tr("Play or pause the run in the 3D view"),
                  {QKeySequence(Qt::CTRL | Qt::Key_Space)}, [this] {
                    if (playback_->playing()) playback_->pause();
                    else playback_->play();
                  });
  shortcutsAct_ = make(tr("&Keyboard Shortcuts"), tr("The keyboard shortcuts"), {QKeySequence::HelpContents}, [this] {
    QString text = "<table>";
    for (QAction* a : {newAct_, openAct_, saveAct_, saveAsAct_, undoAct_, redoAct_, findAct_, runManeuverAct_,
                       runAllAct_, sensitivityAct_, studyAllAct_, cancelAct_, exportChartAct_, exportSceneAct_,
                       exportCsvAct_, playAct_, quitAct_}) {
      QStringList keys;
      for (const QKeySequence& k : a->shortcuts()) keys << k.toString(QKeySequence::NativeText);
      text += QString("<tr><td><b>%1</b>&nbsp;&nbsp;</td><td>%2</td></tr>")
                  .arg(keys.join(", ").toHtmlEscaped(), a->text().remove('&').toHtmlEscaped());
    }
    text += "<tr><td><b>Ctrl+1 … Ctrl+4</b>&nbsp;&nbsp;</td><td>" + tr("Result views") + "</td></tr>";
    text += "<tr><td><b>Home, double click</b>&nbsp;&nbsp;</td><td>" + tr("Reset a chart's zoom") + "</td></tr></table>";
    auto* box = new QMessageBox(QMessageBox::Information, tr("Keyboard shortcuts"), text, QMessageBox::Close, this);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
  });
  aboutAct_ = make(tr("&About Camber"), tr("About Camber"), {}, [this] {
    QMessageBox::about(this, tr("About Camber"),
                       tr("<b>Camber %1</b><p>Dynamic response optimization of vehicle models: a multibody engine "
                          "in relative coordinates, integrated with SUNDIALS CVODES and differentiated with "
                          "ADOL-C. SI units everywhere; ISO 8855 axes.</p>")
                           .arg(QCoreApplication::applicationVersion()));
  });
  for (int i = 0; i < 4; ++i) {
    viewActs_[i] = make(viewName(View(i)), tr("Show the %1 view").arg(viewName(View(i)).toLower()),
                        {QKeySequence(Qt::CTRL | Qt::Key(Qt::Key_1 + i))}, [this, i] { showView(View(i)); });
  }
}

void MainWindow::createMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(newAct_);
  file->addAction(openAct_);
  recentMenu_ = file->addMenu(tr("Open &Recent"));
  connect(recentMenu_, &QMenu::aboutToShow, this, &MainWindow::rebuildRecentMenu);
  file->addSeparator();
  file->addAction(saveAct_);
  file->addAction(saveAsAct_);
  file->addSeparator();
  file->addAction(exportChartAct_);
  file->addAction(exportSceneAct_);
  file->addAction(exportCsvAct_);
  file->addSeparator();
  file->addAction(quitAct_);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  edit->addAction(undoAct_);
  edit->addAction(redoAct_);
  edit->addSeparator();
  edit->addAction(findAct_);

  QMenu* run = menuBar()->addMenu(tr("&Run"));
  run->addAction(runManeuverAct_);
  run->addAction(runAllAct_);
  run->addAction(sensitivityAct_);
  studyMenu_ = run->addMenu(tr("S&tudy"));
  run->addAction(studyAllAct_);
  run->addSeparator();
  run->addAction(cancelAct_);

  viewMenu_ = menuBar()->addMenu(tr("&View"));
  for (QAction* a : viewActs_) viewMenu_->addAction(a);
  viewMenu_->addSeparator();
  for (QDockWidget* d : {parametersDock_, maneuverDock_, sceneDock_, runsDock_, logDock_, editsDock_})
    viewMenu_->addAction(d->toggleViewAction());
  viewMenu_->addSeparator();
  viewMenu_->addAction(playAct_);

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(shortcutsAct_);
  help->addAction(aboutAct_);

  QToolBar* tb = addToolBar(tr("Main"));
  tb->setObjectName("mainToolBar");
  tb->setToolButtonStyle(Qt::ToolButtonTextOnly);
  for (QAction* a : {openAct_, saveAct_}) tb->addAction(a);
  tb->addSeparator();
  // Fixed texts in the toolbar (the menu's undo and redo actions name the edit).
  auto* undoTb = tb->addAction(tr("Undo"), controller_->undoStack(), &QUndoStack::undo);
  auto* redoTb = tb->addAction(tr("Redo"), controller_->undoStack(), &QUndoStack::redo);
  undoTb->setEnabled(false);
  redoTb->setEnabled(false);
  connect(controller_->undoStack(), &QUndoStack::canUndoChanged, undoTb, &QAction::setEnabled);
  connect(controller_->undoStack(), &QUndoStack::canRedoChanged, redoTb, &QAction::setEnabled);
  connect(controller_->undoStack(), &QUndoStack::undoTextChanged, undoTb, [undoTb](const QString& t) {
    undoTb->setToolTip(tr("Undo %1 (Ctrl+Z)").arg(t));
  });
  connect(controller_->undoStack(), &QUndoStack::redoTextChanged, redoTb, [redoTb](const QString& t) {
    redoTb->setToolTip(tr("Redo %1 (Ctrl+Shift+Z)").arg(t));
  });
  tb->addSeparator();
  for (QAction* a : {runManeuverAct_, runAllAct_, sensitivityAct_, studyAllAct_, cancelAct_}) tb->addAction(a);
  tb->addSeparator();
  tb->addAction(exportChartAct_);
}

void MainWindow::createStatusBar() {
  runLabel_ = new QLabel(this);
  runLabel_->setToolTip(tr("What is running"));
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1000);
  progress_->setMaximumWidth(220);
  progress_->setTextVisible(true);
  progress_->hide();
  staleLabel_ = new QLabel(this);
  staleLabel_->setStyleSheet(QString("QLabel { color: %1; font-weight: bold; }").arg(kStaleColour.name()));
  staleLabel_->setToolTip(tr("Results computed with other values than the project's current ones"));
  statusBar()->addPermanentWidget(staleLabel_);
  statusBar()->addPermanentWidget(runLabel_);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->showMessage(tr("Ready"));
}

// ---------------------------------------------------------------------------------------------
// Settings

QStringList MainWindow::recentFiles() { return QSettings().value("recentFiles").toStringList(); }

void MainWindow::readSettings() {
  QSettings s;
  if (!restoreGeometry(s.value("window/geometry").toByteArray())) resize(1600, 1000);
  restoreState(s.value("window/state").toByteArray());
}

void MainWindow::writeSettings() {
  QSettings s;
  s.setValue("window/geometry", saveGeometry());
  s.setValue("window/state", saveState());
}

void MainWindow::addRecent(const QString& path) {
  QSettings s;
  QStringList files = s.value("recentFiles").toStringList();
  files.removeAll(path);
  files.prepend(path);
  while (files.size() > kMaxRecent) files.removeLast();
  s.setValue("recentFiles", files);
  s.setValue("lastDirectory", QFileInfo(path).absolutePath());
}

void MainWindow::rebuildRecentMenu() {
  recentMenu_->clear();
  const QStringList files = recentFiles();
  for (int i = 0; i < files.size(); ++i) {
    const QString f = files[i];
    QAction* a = recentMenu_->addAction(QString("&%1 %2").arg(i + 1).arg(QFileInfo(f).fileName()), this, [this, f] {
      if (maybeSave()) openProject(f);
    });
    a->setToolTip(f);
    a->setStatusTip(f);
    a->setEnabled(QFileInfo::exists(f));
  }
  if (files.isEmpty()) recentMenu_->addAction(tr("(none)"))->setEnabled(false);
}

// ---------------------------------------------------------------------------------------------
// Project files

void MainWindow::logLine(const QString& text, bool error) {
  const QString stamp = QDateTime::currentDateTime().toString("HH:mm:ss");
  if (error) log_->appendHtml(QString("<span style='color:#b00020'>%1 %2</span>").arg(stamp, text.toHtmlEscaped()));
  else log_->appendPlainText(stamp + " " + text);
}

void MainWindow::fail(const QString& message, const QString& title) {
  lastError_ = message;
  logLine(title + ": " + message, true);
  statusBar()->showMessage(title + ": " + message, 15000);
  if (interactive_) {
    auto* box = new QMessageBox(QMessageBox::Warning, title, message, QMessageBox::Ok, this);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
  }
}

bool MainWindow::openProject(const QString& path) {
  QString error;
  if (!controller_->open(path, &error)) {
    fail(error, tr("Cannot open %1").arg(QFileInfo(path).fileName()));
    return false;
  }
  addRecent(controller_->filePath());
  logLine(tr("Opened %1").arg(controller_->filePath()));
  statusBar()->showMessage(tr("Opened %1").arg(controller_->filePath()), 5000);
  return true;
}

bool MainWindow::newProjectFromModel(const QString& modelPath) {
  QString error;
  if (!controller_->newFromModel(modelPath, bundledManeuverFiles(), &error)) {
    fail(error, tr("Cannot make a project of %1").arg(QFileInfo(modelPath).fileName()));
    return false;
  }
  logLine(tr("New project for the model %1 (with the bundled maneuvers)").arg(modelPath));
  statusBar()->showMessage(tr("New project for %1: Save As to keep it").arg(QFileInfo(modelPath).fileName()), 8000);
  return true;
}

bool MainWindow::saveProject() {
  if (!controller_->hasDocument()) return false;
  if (controller_->isUntitled()) return interactive_ ? saveAsDialog() : (fail(tr("the project has no file yet"), tr("Cannot save")), false);
  QString error;
  if (!controller_->save(&error)) {
    fail(error, tr("Cannot save"));
    return false;
  }
  logLine(tr("Saved %1").arg(controller_->filePath()));
  statusBar()->showMessage(tr("Saved %1").arg(controller_->filePath()), 5000);
  return true;
}

bool MainWindow::saveProjectAs(const QString& path) {
  QString error;
  if (!controller_->saveAs(path, &error)) {
    fail(error, tr("Cannot save"));
    return false;
  }
  addRecent(controller_->filePath());
  logLine(tr("Saved %1").arg(controller_->filePath()));
  statusBar()->showMessage(tr("Saved %1").arg(controller_->filePath()), 5000);
  return true;
}

bool MainWindow::maybeSave() {
  if (!controller_->isDirty() || !interactive_) return true;
  const auto answer = QMessageBox::warning(
      this, tr("Unsaved edits"), tr("%1 has unsaved edits. Save them?").arg(controller_->displayName()),
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (answer == QMessageBox::Save) return saveProject();
  return answer == QMessageBox::Discard;
}

void MainWindow::openFileDialog() {
  if (!maybeSave()) return;
  const QString dir = QSettings().value("lastDirectory", QFileInfo(defaultProjectFile()).absolutePath()).toString();
  const QString f = QFileDialog::getOpenFileName(this, tr("Open project"), dir, tr("Camber projects (*.json);;All files (*)"));
  if (!f.isEmpty()) openProject(f);
}

void MainWindow::newFromModelDialog() {
  if (!maybeSave()) return;
  const QString dir = QSettings().value("lastDirectory", bundledFile("models")).toString();
  const QString f = QFileDialog::getOpenFileName(this, tr("New project from a model file"), dir,
                                                 tr("Camber models (*.json);;All files (*)"));
  if (!f.isEmpty()) newProjectFromModel(f);
}

bool MainWindow::saveAsDialog() {
  if (!controller_->hasDocument()) return false;
  const QString f = QFileDialog::getSaveFileName(this, tr("Save project as"), controller_->filePath(),
                                                 tr("Camber projects (*.json)"));
  if (f.isEmpty()) return false;
  return saveProjectAs(f.endsWith(".json") ? f : f + ".json");
}

bool MainWindow::openFile(const QString& path) {
  return looksLikeProject(path) ? openProject(path) : newProjectFromModel(path);
}

void MainWindow::openDropped(const QString& path) {
  if (!maybeSave()) return;
  openFile(path);
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) {
    for (const QUrl& u : event->mimeData()->urls())
      if (u.isLocalFile() && u.toLocalFile().endsWith(".json", Qt::CaseInsensitive)) {
        event->acceptProposedAction();
        return;
      }
  }
}

void MainWindow::dropEvent(QDropEvent* event) {
  for (const QUrl& u : event->mimeData()->urls()) {
    if (u.isLocalFile() && u.toLocalFile().endsWith(".json", Qt::CaseInsensitive)) {
      event->acceptProposedAction();
      const QString f = u.toLocalFile();
      QTimer::singleShot(0, this, [this, f] { openDropped(f); });  // not inside the drag's event loop
      return;
    }
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!maybeSave()) {
    event->ignore();
    return;
  }
  if (runs_->busy()) {
    runs_->cancel();
    runs_->wait(5000);
  }
  writeSettings();
  event->accept();
}

void MainWindow::onDocumentReplaced() {
  results_.clear();
  runList_->clear();
  shownSensitivity_ = shownStudy_ = shownScene_ = -1;
  timeHistory_->clearRuns();
  sensitivity_->clear();
  designSpace_->clear();
  history_->clear();
  defaultChannels_.clear();
  scene_->clear();
  if (controller_->hasDocument()) {
    try {
      scene_->setModel(controller_->document().model());
    } catch (const std::exception& e) {
      logLine(tr("3D view: %1").arg(QString::fromStdString(e.what())), true);
    }
    // A project that opens but would not run says so now (the loader's message).
    try {
      (void)controller_->document().project();
    } catch (const std::exception& e) {
      logLine(tr("The project does not validate: %1").arg(QString::fromStdString(e.what())), true);
    }
  }
  QTimer::singleShot(200, this, &MainWindow::checkGl);
  updateTitle();
  updateStale();
  rebuildStudyMenu();
  updateActions();
}

void MainWindow::checkGl() {
  if (noGl_ || !scene_->isVisible()) return;
  if (!scene_->glAvailable()) {
    const QString why = scene_->glError().isEmpty() ? tr("no OpenGL context") : scene_->glError();
    glNote_->setText(tr("3D view unavailable: %1").arg(why));
    glNote_->show();
  } else {
    glNote_->hide();
  }
}

void MainWindow::updateTitle() {
  const QString name = controller_->hasDocument() ? controller_->displayName() : tr("no project");
  setWindowTitle(QString("%1[*] — Camber").arg(name));
  setWindowModified(controller_->isDirty());
}

// ---------------------------------------------------------------------------------------------
// Runs

bool MainWindow::isRunning() const { return runs_->busy(); }

QString MainWindow::shortManeuverName(size_t i) const {
  try {
    const std::string kind = controller_->document().maneuverKind(i);
    QString base = kind == "step_steer"     ? tr("step steer")
                   : kind == "speed_bumps"  ? tr("speed bumps")
                   : kind == "steady_state" ? tr("steady state")
                   : kind == "lane_change"  ? tr("lane change")
                                            : tr("straight");
    // Two maneuvers of the same kind are told apart by their number.
    int same = 0;
    for (size_t k = 0; k < controller_->document().maneuverCount(); ++k)
      if (controller_->document().maneuverKind(k) == kind) ++same;
    if (same > 1) base += QString(" %1").arg(i + 1);
    return base;
  } catch (const std::exception&) {
    return tr("maneuver %1").arg(i + 1);
  }
}

bool MainWindow::startRun(RunRequest request) {
  if (!controller_->hasDocument()) {
    fail(tr("no project is open"), tr("Cannot run"));
    return false;
  }
  if (runs_->busy()) {
    statusBar()->showMessage(tr("A run is in progress (%1): cancel it with Esc first").arg(runs_->currentTitle()), 5000);
    lastError_ = tr("a run is in progress");
    return false;
  }
  Pending p;
  p.values = controller_->valuesLabel();
  p.projectSignature = controller_->projectSignature();
  for (size_t i : request.maneuvers) p.maneuverSignature[i] = controller_->maneuverSignature(i);
  const int id = runs_->start(controller_->document(), request);
  if (id == 0) return false;
  pending_[id] = std::move(p);
  updateActions();
  return true;
}

bool MainWindow::runManeuver(int index) {
  if (!controller_->hasDocument()) return startRun({});
  if (index < 0) index = form_->currentManeuver();
  if (index < 0 || size_t(index) >= controller_->document().maneuverCount()) {
    fail(tr("the project has no maneuver %1").arg(index + 1), tr("Cannot run"));
    return false;
  }
  RunRequest r;
  r.kind = RunRequest::Kind::Maneuvers;
  r.maneuvers = {size_t(index)};
  r.title = shortManeuverName(size_t(index));
  return startRun(r);
}

bool MainWindow::runAllManeuvers() {
  if (!controller_->hasDocument()) return startRun({});
  RunRequest r;
  r.kind = RunRequest::Kind::Maneuvers;
  QStringList names;
  for (size_t i = 0; i < controller_->document().maneuverCount(); ++i) {
    r.maneuvers.push_back(i);
    names << shortManeuverName(i);
  }
  r.title = names.join(", ");
  return startRun(r);
}

bool MainWindow::runSensitivity() {
  RunRequest r;
  r.kind = RunRequest::Kind::Sensitivity;
  r.histories = 3;
  r.title = tr("sensitivity analysis");
  return startRun(r);
}

bool MainWindow::runStudy(const QString& name) {
  RunRequest r;
  r.kind = RunRequest::Kind::Study;
  r.study = name.toStdString();
  r.title = name.isEmpty() ? tr("all studies") : tr("study %1").arg(name);
  return startRun(r);
}

void MainWindow::cancelRun() {
  if (!runs_->busy()) return;
  runs_->cancel();
  runLabel_->setText(tr("Cancelling %1…").arg(runs_->currentTitle()));
}

void MainWindow::onStarted(int, const QString& title) {
  runLabel_->setText(tr("Running: %1").arg(title));
  progress_->setRange(0, 0);  // busy until the first report
  progress_->show();
  statusBar()->showMessage(tr("Running %1 (Esc cancels)").arg(title));
  logLine(tr("Started: %1").arg(title));
}

void MainWindow::onProgress(int, double fraction, const QString& note) {
  if (!runs_->busy()) return;  // a report that arrived after the end
  if (fraction < 0) {
    progress_->setRange(0, 0);
  } else {
    progress_->setRange(0, 1000);
    progress_->setValue(int(fraction * 1000));
  }
  runLabel_->setText(tr("Running: %1").arg(note.isEmpty() ? runs_->currentTitle() : note));
}

void MainWindow::onFinished(OutcomePtr outcome) {
  const Pending p = pending_.count(outcome->id) ? pending_[outcome->id] : Pending{};
  pending_.erase(outcome->id);
  progress_->hide();
  runLabel_->clear();
  const QString title = outcome->request.title;
  const QString took = QString::number(outcome->seconds, 'f', outcome->seconds < 10 ? 2 : 1);
  // Whatever finished before a cancel or a failure is kept (several maneuvers).
  for (size_t k = 0; k < outcome->runs.size(); ++k) {
    Result r;
    r.kind = RunRequest::Kind::Maneuvers;
    r.maneuver = outcome->runManeuvers[k];
    r.key = QString("maneuver:%1").arg(r.maneuver);
    r.signature = p.maneuverSignature.count(r.maneuver) ? p.maneuverSignature.at(r.maneuver) : std::string();
    r.run = outcome->runs[k];
    r.seconds = r.run->cpu_seconds;
    r.label = QString("%1: %2").arg(shortManeuverName(r.maneuver), p.values);
    addResult(std::move(r));
  }
  if (outcome->status == RunOutcome::Status::Ok && !outcome->results.is_null()) {
    Result r;
    r.kind = outcome->request.kind;
    r.signature = p.projectSignature;
    r.results = std::make_shared<const nlohmann::json>(outcome->results);
    r.seconds = outcome->seconds;
    if (r.kind == RunRequest::Kind::Sensitivity) {
      r.key = "sensitivity";
      r.label = tr("sensitivity: %1").arg(p.values);
    } else {
      r.key = "study:" + QString::fromStdString(outcome->request.study);
      r.label = QString("%1: %2").arg(title, p.values);
    }
    addResult(std::move(r));
  }
  switch (outcome->status) {
    case RunOutcome::Status::Ok:
      logLine(tr("Finished: %1 in %2 s").arg(title, took));
      statusBar()->showMessage(tr("Finished %1 in %2 s").arg(title, took), 8000);
      break;
    case RunOutcome::Status::Cancelled:
      logLine(tr("Cancelled: %1 after %2 s (stopped %3 ms after the request)")
                  .arg(title, took, QString::number(outcome->cancelLatency * 1000, 'f', 0)));
      statusBar()->showMessage(tr("Cancelled %1").arg(title), 8000);
      break;
    case RunOutcome::Status::Failed:
      fail(outcome->error, tr("Run failed: %1").arg(title));
      break;
  }
  updateStale();
  updateActions();
  emit runFinished(outcome);
  if (rerunAfterRun_ && !runs_->busy()) {
    rerunAfterRun_ = false;
    runAllManeuvers();
  }
}

void MainWindow::addResult(Result r) {
  r.number = ++resultNumber_;
  r.label = QString("#%1 %2").arg(r.number).arg(r.label);
  results_.push_back(std::move(r));
  const int index = int(results_.size()) - 1;
  const Result& res = results_.back();
  auto* item = new QListWidgetItem(res.label, runList_);
  item->setData(Qt::UserRole, index);
  item->setToolTip(tr("%1 s of computing").arg(res.seconds, 0, 'f', 2));
  showResult(index);
}

void MainWindow::showResult(int index) {
  if (index < 0 || index >= int(results_.size())) return;
  const Result& r = results_[size_t(index)];
  switch (r.kind) {
    case RunRequest::Kind::Maneuvers: {
      // A run already in the time-history panel is not added twice (double click in the list).
      if (shownScene_ < index) {
        // The channels the maneuver is judged by, unless the user chose others.
        const QStringList before = timeHistory_->channels();
        const bool userChose = !before.isEmpty() && before != defaultChannels_;
        timeHistory_->addRun(r.label, r.run);
        if (!userChose) {
          timeHistory_->setChannels(defaultChannelsFor(r.run->kind));
          defaultChannels_ = timeHistory_->channels();
        }
      }
      scene_->setRun(r.run);
      shownScene_ = std::max(shownScene_, index);
      const auto& t = r.run->result.channels.empty() ? std::vector<double>{} : r.run->result.channels[0].values;
      if (!t.empty()) {
        playback_->setRange(t.front(), t.back());
        playback_->setTime(t.front());
        scene_->setTime(t.front());
        timeHistory_->setCursorTime(t.front());
      }
      showView(View::TimeHistories);
      QTimer::singleShot(100, this, &MainWindow::checkGl);
      break;
    }
    case RunRequest::Kind::Sensitivity:
      sensitivity_->setResults(*r.results);
      shownSensitivity_ = index;
      showView(View::Sensitivity);
      break;
    case RunRequest::Kind::Study: {
      designSpace_->setResults(*r.results);
      history_->setResults(*r.results);
      shownStudy_ = index;
      bool hasMap = false;
      for (const auto& s : r.results->value("studies", nlohmann::json::array()))
        if (s.value("kind", "") == "sweep" || s.value("kind", "") == "pareto" || s.value("kind", "") == "multistart")
          hasMap = true;
      showView(hasMap || history_->studyCount() == 0 ? View::DesignSpace : View::OptimizationHistory);
      if (designSpace_->pointCount() == 0 && history_->studyCount() == 0 && r.results->contains("studies")) {
        for (const auto& s : (*r.results)["studies"])
          if (s.value("kind", "") == "sensitivity") {
            sensitivity_->setResults(*r.results);
            shownSensitivity_ = index;
            showView(View::Sensitivity);
          }
      }
      break;
    }
  }
  updateStale();
}

bool MainWindow::resultStale(int i) const {
  if (i < 0 || i >= int(results_.size()) || !controller_->hasDocument()) return false;
  const Result& r = results_[size_t(i)];
  const std::string now = r.kind == RunRequest::Kind::Maneuvers ? controller_->maneuverSignature(r.maneuver)
                                                                 : controller_->projectSignature();
  return now != r.signature;
}

QString MainWindow::resultLabel(int i) const {
  if (i < 0 || i >= int(results_.size())) return {};
  return resultStale(i) ? results_[size_t(i)].label + "  [" + tr("stale") + "]" : results_[size_t(i)].label;
}

int MainWindow::staleCount() const {
  std::map<QString, int> newest;
  for (int i = 0; i < int(results_.size()); ++i) newest[results_[size_t(i)].key] = i;
  int n = 0;
  for (const auto& [key, i] : newest)
    if (resultStale(i)) ++n;
  return n;
}

QString MainWindow::staleStatusText() const {
  const int n = staleCount();
  if (n == 0) return {};
  return n == 1 ? tr("1 result stale: re-run (F5, F6)") : tr("%1 results stale: re-run (F5, F6)").arg(n);
}

QString MainWindow::viewTitle(View view) const { return tabs_->tabText(int(view)); }

void MainWindow::updateStale() {
  for (int i = 0; i < runList_->count(); ++i) {
    QListWidgetItem* item = runList_->item(i);
    const int index = item->data(Qt::UserRole).toInt();
    const bool stale = resultStale(index);
    item->setText(resultLabel(index));
    item->setForeground(stale ? QBrush(kStaleColour) : QBrush(palette().color(QPalette::Text)));
  }
  // A view is stale when what it shows was computed with other values: for the time histories,
  // the newest run of any maneuver shown.
  std::map<size_t, int> newestRun;
  for (int i = 0; i < int(results_.size()); ++i)
    if (results_[size_t(i)].kind == RunRequest::Kind::Maneuvers) newestRun[results_[size_t(i)].maneuver] = i;
  bool historiesStale = false;
  for (const auto& [m, i] : newestRun) historiesStale = historiesStale || resultStale(i);
  const bool stale[4] = {historiesStale, resultStale(shownSensitivity_), resultStale(shownStudy_),
                         resultStale(shownStudy_)};
  for (int t = 0; t < 4; ++t) {
    tabs_->setTabText(t, stale[t] ? viewName(View(t)) + " (" + tr("stale") + ")" : viewName(View(t)));
    tabs_->tabBar()->setTabTextColor(t, stale[t] ? kStaleColour : palette().color(QPalette::WindowText));
  }
  sceneDock_->setWindowTitle(resultStale(shownScene_) ? tr("3D view (stale)") : tr("3D view"));
  staleLabel_->setText(staleStatusText());
}

void MainWindow::updateActions() {
  const bool doc = controller_->hasDocument();
  const bool busy = runs_->busy();
  saveAct_->setEnabled(doc);
  saveAsAct_->setEnabled(doc);
  runManeuverAct_->setEnabled(doc && !busy && form_->currentManeuver() >= 0);
  runAllAct_->setEnabled(doc && !busy);
  sensitivityAct_->setEnabled(doc && !busy);
  bool studies = false;
  if (doc) studies = !controller_->document().studyNames().empty();
  studyAllAct_->setEnabled(doc && !busy && studies);
  studyMenu_->setEnabled(doc && !busy && studies);
  cancelAct_->setEnabled(busy);
  if (doc && form_->currentManeuver() >= 0)
    runManeuverAct_->setText(tr("&Run %1").arg(shortManeuverName(size_t(form_->currentManeuver()))));
}

void MainWindow::rebuildStudyMenu() {
  studyMenu_->clear();
  if (!controller_->hasDocument()) return;
  for (const std::string& s : controller_->document().studyNames()) {
    const QString name = QString::fromStdString(s);
    QAction* a = studyMenu_->addAction(name, this, [this, name] { runStudy(name); });
    a->setStatusTip(tr("Run the study %1 of the project").arg(name));
  }
}

void MainWindow::onDesignPointActivated(const nlohmann::json& point) {
  if (shownStudy_ < 0) return;
  QString error;
  if (!controller_->applyDesignPoint(*results_[size_t(shownStudy_)].results, point, &error)) {
    fail(error, tr("Cannot apply the design point"));
    return;
  }
  logLine(tr("Applied: %1 (Ctrl+Z undoes it)").arg(controller_->valuesLabel()));
  if (runs_->busy()) {
    rerunAfterRun_ = true;
    statusBar()->showMessage(tr("Design point applied: the maneuvers re-run when the current run ends"), 8000);
  } else {
    runAllManeuvers();
  }
}

// ---------------------------------------------------------------------------------------------
// Views and export

void MainWindow::showView(View view) { tabs_->setCurrentIndex(int(view)); }

void MainWindow::setCameraPreset(const QString& name) {
  const int i = camera_->findData(name);
  if (i >= 0) camera_->setCurrentIndex(i);
}

void MainWindow::show3dView() {
  sceneDock_->show();
  sceneDock_->raise();
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::MouseButtonPress) {
    for (QChartView* v : findChildren<QChartView*>())
      if (v->viewport() == watched) lastChart_[tabs_->currentIndex()] = v;
  }
  return QMainWindow::eventFilter(watched, event);
}

QChartView* MainWindow::currentChartView() const {
  const int tab = tabs_->currentIndex();
  if (auto it = lastChart_.find(tab); it != lastChart_.end() && it->second) return it->second;
  switch (View(tab)) {
    case View::TimeHistories: return timeHistory_->chartView();
    case View::Sensitivity: return sensitivity_->rankingView();
    case View::DesignSpace: return designSpace_->designView();
    case View::OptimizationHistory: return history_->designView();
  }
  return nullptr;
}

bool MainWindow::exportChart(const QString& path, QSize size) {
  QChartView* view = currentChartView();
  if (!view || !view->chart()) {
    fail(tr("the current view has no chart"), tr("Cannot export"));
    return false;
  }
  QString error;
  const bool svg = path.endsWith(".svg", Qt::CaseInsensitive);
  const bool ok = svg ? panels::exportChartSvg(view, path, size, &error) : panels::exportChartPng(view, path, size, &error);
  if (!ok) {
    fail(error, tr("Cannot export the chart"));
    return false;
  }
  logLine(tr("Exported the chart to %1 (%2 × %3 px)").arg(path).arg(size.width()).arg(size.height()));
  return true;
}

bool MainWindow::exportScene(const QString& path, QSize size) {
  QString error;
  if (!scene_->exportPng(path, size, &error)) {
    fail(error, tr("Cannot export the 3D view"));
    return false;
  }
  logLine(tr("Exported the 3D view to %1").arg(path));
  return true;
}

bool MainWindow::exportCsv(const QString& path) {
  QString error;
  if (!timeHistory_->exportCsv(path, &error)) {
    fail(error, tr("Cannot export the series"));
    return false;
  }
  logLine(tr("Exported the series to %1").arg(path));
  return true;
}

void MainWindow::exportChartDialog() {
  const QString dir = QSettings().value("lastExportDirectory", QFileInfo(controller_->filePath()).absolutePath()).toString();
  const QString f = QFileDialog::getSaveFileName(this, tr("Export chart"), dir + "/chart.png",
                                                 tr("PNG image (*.png);;SVG drawing (*.svg)"));
  if (f.isEmpty()) return;
  QSettings().setValue("lastExportDirectory", QFileInfo(f).absolutePath());
  exportChart(f);
}

void MainWindow::exportSceneDialog() {
  const QString dir = QSettings().value("lastExportDirectory", QFileInfo(controller_->filePath()).absolutePath()).toString();
  const QString f = QFileDialog::getSaveFileName(this, tr("Export 3D view"), dir + "/view.png", tr("PNG image (*.png)"));
  if (f.isEmpty()) return;
  QSettings().setValue("lastExportDirectory", QFileInfo(f).absolutePath());
  exportScene(f);
}

void MainWindow::exportCsvDialog() {
  const QString dir = QSettings().value("lastExportDirectory", QFileInfo(controller_->filePath()).absolutePath()).toString();
  const QString f = QFileDialog::getSaveFileName(this, tr("Export series"), dir + "/series.csv", tr("CSV (*.csv)"));
  if (f.isEmpty()) return;
  QSettings().setValue("lastExportDirectory", QFileInfo(f).absolutePath());
  exportCsv(f);
}

}  // namespace camber::gui
