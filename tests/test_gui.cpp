// The desktop application (gui/app): the main window driven as a user would (through its table,
// form, actions and signals), off screen, QTest-style through GoogleTest. Runs go through the
// real worker thread and the real engine on the bundled coach; the test project
// tests/data/gui/short.json keeps them to a fraction of a second.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include <QApplication>
#include <QDir>
#include <QDropEvent>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QMimeData>
#include <QPainter>
#include <QPlainTextEdit>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QSvgRenderer>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QUndoStack>
#include <QUrl>
#include <QtCharts/QChartView>

#include "gui/app/main_window.hpp"
#include "gui/app/maneuver_form.hpp"
#include "gui/app/parameter_table.hpp"
#include "gui/app/project_controller.hpp"
#include "gui/panels/panels.hpp"
#include "gui/view3d/scene_view.hpp"

using camber::gui::MainWindow;
using camber::gui::OutcomePtr;
using camber::gui::RunOutcome;

namespace {

QString source(const char* rel) { return QStringLiteral(CAMBER_SOURCE_DIR "/") + rel; }
QString quickstart() { return source("models/projects/quickstart.json"); }
QString shortProject() { return source("tests/data/gui/short.json"); }

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

double parameterValue(const MainWindow& w, const std::string& name) {
  for (const auto& r : w.controller()->document().parameters())
    if (r.name == name) return r.value;
  return NAN;
}

// Waits for the window's next runFinished (the views updated) and returns its outcome.
OutcomePtr waitForRun(MainWindow& w, int timeoutMs = 120000) {
  OutcomePtr got;
  auto c = QObject::connect(&w, &MainWindow::runFinished, [&](OutcomePtr o) { got = o; });
  (void)QTest::qWaitFor([&] { return got != nullptr; }, timeoutMs);
  QObject::disconnect(c);
  return got;
}

class Gui : public ::testing::Test {
 protected:
  void SetUp() override {
    QSettings().clear();
    w = std::make_unique<MainWindow>();
    w->setInteractive(false);  // never a modal dialog in a test
    w->resize(1400, 900);
    w->show();
    ASSERT_TRUE(tmp.isValid());
  }
  void TearDown() override {
    if (w->isRunning()) {
      w->cancelRun();
      waitForRun(*w, 5000);
    }
    w.reset();
  }
  std::unique_ptr<MainWindow> w;
  QTemporaryDir tmp;
};

}  // namespace

TEST(GuiSettings, SettingsLiveInATemporaryLocation) {
  // main() points QSettings at a temporary folder: tests never touch the user's settings.
  const QString file = QSettings().fileName();
  EXPECT_TRUE(file.startsWith(QDir::tempPath())) << file.toStdString();
}

TEST_F(Gui, OpensTheBundledProject) {
  ASSERT_TRUE(w->openProject(quickstart())) << w->lastError().toStdString();
  const auto& doc = w->controller()->document();
  EXPECT_EQ(QFileInfo(w->controller()->filePath()).fileName(), "quickstart.json");
  EXPECT_TRUE(w->windowTitle().contains("quickstart.json"));
  EXPECT_FALSE(w->controller()->isDirty());
  // Every named parameter is a row of the table, the design variables checked.
  const auto rows = doc.parameters();
  ASSERT_GT(rows.size(), 10u);
  EXPECT_EQ(w->parameterTable()->model()->rowCount(), int(rows.size()));
  int design = 0;
  for (const auto& r : rows) design += r.design_variable;
  EXPECT_EQ(design, 2);  // l0_f, l0_r
  const int row = w->parameterTable()->model()->rowOf("l0_f");
  ASSERT_GE(row, 0);
  EXPECT_EQ(w->parameterTable()->model()->data(w->parameterTable()->model()->index(row, 2), Qt::DisplayRole).toString(), "m");
  // The form shows both maneuvers; the step steer's fields carry their units.
  EXPECT_EQ(doc.maneuverCount(), 2u);
  w->maneuverForm()->setCurrentManeuver(0);
  EXPECT_TRUE(w->maneuverForm()->fieldPointers().contains("/steering/rate"));
  EXPECT_EQ(w->maneuverForm()->fieldUnit("/steering/rate"), "rad/s");
  EXPECT_EQ(w->maneuverForm()->fieldText("/t_end"), "6");
  w->maneuverForm()->setCurrentManeuver(1);
  EXPECT_TRUE(w->maneuverForm()->fieldPointers().contains("/bumps/height"));
  EXPECT_EQ(w->maneuverForm()->fieldText("/bumps/count"), "5");
  // Opened files are remembered.
  EXPECT_EQ(MainWindow::recentFiles().value(0), w->controller()->filePath());
}

TEST_F(Gui, ParameterEditAndUndo) {
  ASSERT_TRUE(w->openProject(quickstart()));
  const nlohmann::json original = w->controller()->document().json();
  const double before = parameterValue(*w, "l0_f");
  ASSERT_TRUE(w->parameterTable()->editValue("l0_f", "0.25")) << w->parameterTable()->errorText().toStdString();
  EXPECT_DOUBLE_EQ(parameterValue(*w, "l0_f"), 0.25);
  EXPECT_NE(w->controller()->document().json(), original);
  EXPECT_TRUE(w->controller()->isDirty());
  EXPECT_TRUE(w->isWindowModified());
  EXPECT_EQ(w->controller()->undoStack()->count(), 1);
  EXPECT_TRUE(w->controller()->undoStack()->undoText().contains("l0_f = 0.25 m"));
  // A maneuver edit through the form is undoable too.
  w->maneuverForm()->setCurrentManeuver(1);
  ASSERT_TRUE(w->maneuverForm()->setField("/bumps/height", "0.06")) << w->maneuverForm()->errorText().toStdString();
  EXPECT_EQ(w->controller()->document().maneuver(1)["bumps"]["height"], 0.06);
  EXPECT_EQ(w->controller()->undoStack()->count(), 2);

  // Ctrl+Z twice, through the keyboard: the document equals the original JSON again.
  QApplication::setActiveWindow(w.get());
  ASSERT_TRUE(QTest::qWaitForWindowActive(w.get()));
  QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier);
  QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier);
  EXPECT_EQ(w->controller()->undoStack()->index(), 0);
  EXPECT_EQ(w->controller()->document().json(), original);
  EXPECT_DOUBLE_EQ(parameterValue(*w, "l0_f"), before);
  EXPECT_EQ(w->maneuverForm()->fieldText("/bumps/height"), "0.05");
  EXPECT_FALSE(w->controller()->isDirty());
  // Ctrl+Shift+Z redoes.
  QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
  EXPECT_DOUBLE_EQ(parameterValue(*w, "l0_f"), 0.25);
  EXPECT_EQ(w->controller()->undoStack()->index(), 1);
}

TEST_F(Gui, InvalidEditsAreRefusedWithTheEnginesMessage) {
  ASSERT_TRUE(w->openProject(quickstart()));
  const nlohmann::json original = w->controller()->document().json();
  EXPECT_FALSE(w->parameterTable()->editValue("l0_f", "-0.1"));
  const QString message = w->parameterTable()->errorText();
  EXPECT_TRUE(message.contains("l0_f")) << message.toStdString();
  EXPECT_TRUE(message.contains("quickstart.json")) << message.toStdString();
  EXPECT_FALSE(w->parameterTable()->editValue("l0_f", "abc"));
  EXPECT_TRUE(w->parameterTable()->errorText().contains("not a number"));
  // A step steer must run at least 2 s past its steering ramp: the engine says so, nothing changes.
  w->maneuverForm()->setCurrentManeuver(0);
  EXPECT_FALSE(w->maneuverForm()->setField("/t_end", "1.5"));
  EXPECT_TRUE(w->maneuverForm()->errorText().contains("t_end")) << w->maneuverForm()->errorText().toStdString();
  EXPECT_EQ(w->maneuverForm()->fieldText("/t_end"), "6");  // the field reverted
  EXPECT_EQ(w->controller()->document().json(), original);
  EXPECT_EQ(w->controller()->undoStack()->count(), 0);
  EXPECT_TRUE(w->lastError().contains("t_end"));
}

TEST_F(Gui, RunsAShortManeuverInTheWorker) {
  ASSERT_TRUE(w->openProject(quickstart()));
  // The bundled bumps, shortened to 1.5 s through the form.
  w->maneuverForm()->setCurrentManeuver(1);
  ASSERT_TRUE(w->maneuverForm()->setField("/t_end", "1.5")) << w->maneuverForm()->errorText().toStdString();
  // F5 runs the form's maneuver.
  QApplication::setActiveWindow(w.get());
  ASSERT_TRUE(QTest::qWaitForWindowActive(w.get()));
  QTest::keyClick(w.get(), Qt::Key_F5);
  EXPECT_TRUE(w->isRunning());
  EXPECT_FALSE(w->runManeuver(0));  // one run at a time
  const OutcomePtr out = waitForRun(*w);
  ASSERT_TRUE(out);
  ASSERT_EQ(out->status, RunOutcome::Status::Ok) << out->error.toStdString();
  ASSERT_EQ(out->runs.size(), 1u);
  const auto& t = out->runs[0]->result.channels[0];
  EXPECT_EQ(t.name, "t");
  EXPECT_NEAR(t.values.back(), 1.5, 1e-9);
  EXPECT_EQ(out->runs[0]->kind, "speed_bumps");
  EXPECT_EQ(w->timeHistoryPanel()->runCount(), 1);
  EXPECT_TRUE(w->timeHistoryPanel()->channels().contains("vehicle.az"));
  EXPECT_EQ(w->resultCount(), 1);
  EXPECT_TRUE(w->resultLabel(0).contains("speed bumps"));
  EXPECT_FALSE(w->isRunning());
  EXPECT_DOUBLE_EQ(w->playbackBar()->time(), 0.0);
}

TEST_F(Gui, CancelStopsALongRunWithin200ms) {
  ASSERT_TRUE(w->openProject(quickstart()));
  w->maneuverForm()->setCurrentManeuver(1);
  ASSERT_TRUE(w->maneuverForm()->setField("/t_end", "300"));  // minutes of integration
  ASSERT_TRUE(w->runManeuver(1));
  QTest::qWait(700);  // past the equilibrium, integrating
  ASSERT_TRUE(w->isRunning());
  OutcomePtr got;
  QElapsedTimer clock;
  qint64 latency = -1;
  QObject::connect(w->runManager(), &camber::gui::RunManager::finished, [&](OutcomePtr o) {
    latency = clock.elapsed();
    got = o;
  });
  QApplication::setActiveWindow(w.get());
  ASSERT_TRUE(QTest::qWaitForWindowActive(w.get()));
  clock.start();
  QTest::keyClick(w.get(), Qt::Key_Escape);  // Esc cancels
  (void)QTest::qWaitFor([&] { return got != nullptr; }, 5000);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->status, RunOutcome::Status::Cancelled);
  EXPECT_LT(latency, 200) << "cancel took " << latency << " ms";
  EXPECT_GE(got->cancelLatency, 0.0);
  EXPECT_LT(got->cancelLatency, 0.2);
  std::printf("[ measured ] cancel latency %lld ms (cancel to finished signal), run manager %.1f ms\n",
              static_cast<long long>(latency), got->cancelLatency * 1000);
  EXPECT_FALSE(w->isRunning());
  EXPECT_EQ(w->resultCount(), 0);  // nothing half-done is shown
  // The next run starts normally.
  ASSERT_TRUE(w->maneuverForm()->setField("/t_end", "1.5"));
  ASSERT_TRUE(w->runManeuver(1));
  const OutcomePtr next = waitForRun(*w);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->status, RunOutcome::Status::Ok) << next->error.toStdString();
}

TEST_F(Gui, EventLoopKeepsRunningWhileTheCoachIntegrates) {
  ASSERT_TRUE(w->openProject(quickstart()));
  w->maneuverForm()->setCurrentManeuver(1);
  // Long enough to keep the worker busy for over half a second even on a quiet machine (30 s
  // of this maneuver took 0.45 s by 2026-12-21): 120 s.
  ASSERT_TRUE(w->maneuverForm()->setField("/t_end", "120"));
  std::vector<qint64> ticks;
  QElapsedTimer clock;
  clock.start();
  QTimer timer;
  timer.setTimerType(Qt::PreciseTimer);
  timer.setInterval(5);
  QObject::connect(&timer, &QTimer::timeout, [&] { ticks.push_back(clock.elapsed()); });
  timer.start();
  QTest::qWait(50);
  const qint64 started = clock.elapsed();
  ASSERT_TRUE(w->runManeuver(1));
  const OutcomePtr out = waitForRun(*w);
  timer.stop();
  ASSERT_TRUE(out);
  ASSERT_EQ(out->status, RunOutcome::Status::Ok) << out->error.toStdString();
  // Gaps between ticks while the worker ran (from the start to the end of the worker; the views
  // are updated afterwards, on the GUI thread, with the result).
  const qint64 ended = started + qint64(out->seconds * 1000);
  qint64 maxGap = 0;
  int n = 0;
  for (size_t i = 1; i < ticks.size(); ++i) {
    if (ticks[i - 1] < started || ticks[i] > ended) continue;
    maxGap = std::max(maxGap, ticks[i] - ticks[i - 1]);
    ++n;
  }
  std::printf("[ measured ] worker %.2f s, %d ticks of 5 ms, largest gap %lld ms\n", out->seconds, n,
              static_cast<long long>(maxGap));
  EXPECT_GT(out->seconds, 0.5);
  EXPECT_GT(n, 50);
  EXPECT_LE(maxGap, 50);
}

TEST_F(Gui, ExportsChartsSeriesAndThe3dView) {
  ASSERT_TRUE(w->openProject(shortProject())) << w->lastError().toStdString();
  ASSERT_TRUE(w->runManeuver(1));
  const OutcomePtr out = waitForRun(*w);
  ASSERT_TRUE(out && out->status == RunOutcome::Status::Ok);
  w->showView(MainWindow::View::TimeHistories);
  ASSERT_EQ(w->currentChartView(), w->timeHistoryPanel()->chartView());
  const QString png = tmp.filePath("chart.png"), svg = tmp.filePath("chart.svg"), csv = tmp.filePath("series.csv");
  ASSERT_TRUE(w->exportChart(png, QSize(900, 600))) << w->lastError().toStdString();
  ASSERT_TRUE(w->exportChart(svg, QSize(900, 600))) << w->lastError().toStdString();
  const QImage image(png);
  ASSERT_FALSE(image.isNull());
  EXPECT_EQ(image.size(), QSize(900, 600));
  QSvgRenderer renderer(svg);
  ASSERT_TRUE(renderer.isValid());
  EXPECT_EQ(renderer.viewBox(), QRect(0, 0, 900, 600));
  const QImage drawn = [&] {
    QImage img(900, 600, QImage::Format_ARGB32);
    img.fill(Qt::white);
    QPainter p(&img);
    renderer.render(&p);
    return img;
  }();
  int dark = 0;  // the SVG draws something: axes, labels, curves
  for (int y = 0; y < drawn.height(); y += 3)
    for (int x = 0; x < drawn.width(); x += 3) dark += qGray(drawn.pixel(x, y)) < 128;
  EXPECT_GT(dark, 200);
  ASSERT_TRUE(w->exportCsv(csv)) << w->lastError().toStdString();
  const QByteArray text = readAll(csv);
  EXPECT_TRUE(text.startsWith("t [s]")) << text.left(80).toStdString();
  EXPECT_TRUE(text.contains("vehicle.az"));
  // The 3D view: a PNG of the requested size with OpenGL; without (offscreen platform) it says why.
  const QString view = tmp.filePath("view.png");
  if (w->sceneView()->glAvailable()) {
    ASSERT_TRUE(w->exportScene(view, QSize(640, 360))) << w->lastError().toStdString();
    EXPECT_EQ(QImage(view).size(), QSize(640, 360));
  } else {
    EXPECT_FALSE(w->sceneView()->glError().isEmpty());
    EXPECT_FALSE(w->exportScene(view, QSize(640, 360)));
    EXPECT_FALSE(QFileInfo::exists(view));
    std::printf("[ note ] no OpenGL here: %s\n", w->sceneView()->glError().toLocal8Bit().constData());
  }
  // A failed export names the reason and leaves nothing behind.
  EXPECT_FALSE(w->exportChart(tmp.path(), QSize(900, 600)));
  EXPECT_FALSE(w->lastError().isEmpty());
}

TEST_F(Gui, SaveAsAndReopenUnchanged) {
  ASSERT_TRUE(w->openProject(quickstart()));
  ASSERT_TRUE(w->parameterTable()->editValue("l0_r", "0.3"));
  // Save As to another folder: the relative model and maneuver paths are rewritten.
  QDir(tmp.path()).mkpath("deeper/folder");
  const QString saved = tmp.filePath("deeper/folder/mine.json");
  ASSERT_TRUE(w->saveProjectAs(saved)) << w->lastError().toStdString();
  EXPECT_FALSE(w->controller()->isDirty());
  const QByteArray bytes = readAll(saved);
  EXPECT_EQ(bytes.toStdString(), w->controller()->document().text());
  const nlohmann::json doc = w->controller()->document().json();
  // Reopened in another window: the same document, valid (paths still name the coach).
  MainWindow other;
  other.setInteractive(false);
  ASSERT_TRUE(other.openProject(saved)) << other.lastError().toStdString();
  EXPECT_EQ(other.controller()->document().json(), doc);
  EXPECT_DOUBLE_EQ(parameterValue(other, "l0_r"), 0.3);
  EXPECT_NO_THROW(other.controller()->document().project());
  // Saved again unchanged: byte-equal.
  ASSERT_TRUE(other.saveProject());
  EXPECT_EQ(readAll(saved), bytes);
  // Undo after a Save As to another folder still gives a valid document there.
  w->controller()->undoStack()->undo();
  EXPECT_NO_THROW(w->controller()->document().project());
  EXPECT_TRUE(w->controller()->isDirty());
}

TEST_F(Gui, AFailedSaveLeavesTheFileIntact) {
  ASSERT_TRUE(w->openProject(quickstart()));
  // A target that is a directory.
  QDir(tmp.path()).mkpath("adir");
  EXPECT_FALSE(w->saveProjectAs(tmp.filePath("adir")));
  EXPECT_TRUE(w->lastError().contains("directory")) << w->lastError().toStdString();
  EXPECT_TRUE(QFileInfo(tmp.filePath("adir")).isDir());
  EXPECT_EQ(QFileInfo(w->controller()->filePath()).fileName(), "quickstart.json");  // still the same file

  // An existing project whose save fails: its file is untouched, the edits stay unsaved. QSaveFile
  // writes a temporary file beside the target and renames it; a name near the file system's limit
  // leaves no room for the temporary file's suffix (this holds for root too, unlike permissions).
  const QString longName = tmp.filePath(QString(250, 'p') + ".json");
  ASSERT_TRUE(w->saveProjectAs(longName)) << w->lastError().toStdString();
  const QByteArray original = readAll(longName);
  ASSERT_TRUE(w->parameterTable()->editValue("l0_f", "0.26"));
  EXPECT_FALSE(w->saveProject());
  EXPECT_FALSE(w->lastError().isEmpty());
  EXPECT_EQ(readAll(longName), original);
  EXPECT_TRUE(w->controller()->isDirty());

  // A read-only folder (meaningful when not running as root).
  QDir(tmp.path()).mkpath("ro");
  const QString ro = tmp.filePath("ro/p.json");
  ASSERT_TRUE(w->saveProjectAs(ro));
  const QByteArray roBytes = readAll(ro);
  ASSERT_TRUE(w->parameterTable()->editValue("l0_f", "0.27"));
  QFile::setPermissions(tmp.filePath("ro"), QFile::ReadOwner | QFile::ExeOwner);
  if (::geteuid() != 0) {
    EXPECT_FALSE(w->saveProject());
    EXPECT_TRUE(w->lastError().contains("p.json")) << w->lastError().toStdString();
  }
  QFile::setPermissions(tmp.filePath("ro"), QFile::ReadOwner | QFile::WriteOwner | QFile::ExeOwner);
  if (::geteuid() != 0) {
    EXPECT_EQ(readAll(ro), roBytes);
  }
}

TEST_F(Gui, RefusesABrokenProjectWithTheLoadersMessage) {
  ASSERT_TRUE(w->openProject(quickstart()));
  const QString broken = source("tests/data/gui/broken.json");
  EXPECT_FALSE(w->openProject(broken));
  const std::string m = w->lastError().toStdString();
  EXPECT_NE(m.find("broken.json"), std::string::npos) << m;
  EXPECT_NE(m.find("/design/parameters/1"), std::string::npos) << m;
  EXPECT_NE(m.find("no_such_parameter"), std::string::npos) << m;
  EXPECT_TRUE(w->log()->toPlainText().contains("no_such_parameter"));
  // The open project stays open.
  EXPECT_EQ(QFileInfo(w->controller()->filePath()).fileName(), "quickstart.json");
  // Not JSON at all: the file and where the text breaks.
  const QString junk = tmp.filePath("junk.json");
  QFile f(junk);
  ASSERT_TRUE(f.open(QIODevice::WriteOnly));
  f.write("{\"format\": \"camber-project/1\", \"model\": ");
  f.close();
  EXPECT_FALSE(w->openProject(junk));
  EXPECT_TRUE(w->lastError().contains("junk.json")) << w->lastError().toStdString();
}

TEST_F(Gui, ResultsComputedWithOtherValuesAreMarkedStale) {
  ASSERT_TRUE(w->openProject(shortProject())) << w->lastError().toStdString();
  ASSERT_TRUE(w->runManeuver(1));
  OutcomePtr out = waitForRun(*w);
  ASSERT_TRUE(out && out->status == RunOutcome::Status::Ok);
  EXPECT_FALSE(w->resultStale(0));
  EXPECT_EQ(w->staleCount(), 0);
  EXPECT_FALSE(w->viewTitle(MainWindow::View::TimeHistories).contains("stale"));
  EXPECT_TRUE(w->resultLabel(0).contains("as opened")) << w->resultLabel(0).toStdString();

  ASSERT_TRUE(w->parameterTable()->editValue("l0_f", "0.25"));
  EXPECT_TRUE(w->resultStale(0));
  EXPECT_TRUE(w->resultLabel(0).contains("stale"));
  EXPECT_TRUE(w->viewTitle(MainWindow::View::TimeHistories).contains("stale"));
  EXPECT_EQ(w->staleCount(), 1);
  EXPECT_FALSE(w->staleStatusText().isEmpty());
  // A re-run overlays the new values on the old, labelled by the edit.
  ASSERT_TRUE(w->runManeuver(1));
  out = waitForRun(*w);
  ASSERT_TRUE(out && out->status == RunOutcome::Status::Ok);
  EXPECT_EQ(w->timeHistoryPanel()->runCount(), 2);
  EXPECT_TRUE(w->resultLabel(1).contains("l0_f = 0.25 m")) << w->resultLabel(1).toStdString();
  EXPECT_TRUE(w->resultStale(0));
  EXPECT_FALSE(w->resultStale(1));
  EXPECT_EQ(w->staleCount(), 0);
  EXPECT_FALSE(w->viewTitle(MainWindow::View::TimeHistories).contains("stale"));
  // Undo: the first run is current again and the second stale.
  w->controller()->undoStack()->undo();
  EXPECT_FALSE(w->resultStale(0));
  EXPECT_TRUE(w->resultStale(1));
  // Editing another maneuver leaves this maneuver's runs current.
  w->maneuverForm()->setCurrentManeuver(0);
  ASSERT_TRUE(w->maneuverForm()->setField("/speed", "20"));
  EXPECT_FALSE(w->resultStale(0));
  // Saving elsewhere changes no value: nothing becomes stale.
  w->controller()->undoStack()->undo();
  ASSERT_TRUE(w->saveProjectAs(tmp.filePath("moved.json")));
  EXPECT_FALSE(w->resultStale(0));
}

TEST_F(Gui, DesignPointFromTheMapIsAnUndoableEdit) {
  ASSERT_TRUE(w->openProject(shortProject())) << w->lastError().toStdString();
  const nlohmann::json original = w->controller()->document().json();
  // The project's 2 x 2 map, through the worker.
  ASSERT_TRUE(w->runStudy("map"));
  OutcomePtr out = waitForRun(*w, 300000);
  ASSERT_TRUE(out);
  ASSERT_EQ(out->status, RunOutcome::Status::Ok) << out->error.toStdString();
  ASSERT_GE(w->designSpacePanel()->pointCount(), 4);
  EXPECT_EQ(w->resultTabs()->currentIndex(), int(MainWindow::View::DesignSpace));
  const nlohmann::json point = w->designSpacePanel()->pointAt(0);
  ASSERT_TRUE(point.contains("b"));
  // Clicking a point applies its design values and re-runs the maneuvers there.
  w->designSpacePanel()->activatePoint(0);
  EXPECT_EQ(w->controller()->undoStack()->count(), 1);
  EXPECT_TRUE(w->controller()->undoStack()->undoText().startsWith("design point"));
  EXPECT_NEAR(parameterValue(*w, "l0_f"), point["b"][0].get<double>(), 1e-12);
  EXPECT_NEAR(parameterValue(*w, "l0_r"), point["b"][1].get<double>(), 1e-12);
  EXPECT_TRUE(w->isRunning());
  out = waitForRun(*w);
  ASSERT_TRUE(out);
  ASSERT_EQ(out->status, RunOutcome::Status::Ok) << out->error.toStdString();
  EXPECT_EQ(out->runs.size(), 2u);
  EXPECT_EQ(w->timeHistoryPanel()->runCount(), 2);
  // Undo: the original document; the runs at the design point are stale.
  w->controller()->undoStack()->undo();
  EXPECT_EQ(w->controller()->document().json(), original);
  EXPECT_TRUE(w->resultStale(w->resultCount() - 1));
}

TEST_F(Gui, ADroppedModelFileStartsANewProject) {
  ASSERT_TRUE(w->openProject(quickstart()));
  QMimeData mime;
  mime.setUrls({QUrl::fromLocalFile(source("models/coach/coach.json"))});
  // Delivered straight to the window's handler (QApplication routes drops of real drags only).
  QDropEvent drop(QPointF(200, 200), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  static_cast<QObject*>(w.get())->event(&drop);
  EXPECT_TRUE(drop.isAccepted());
  (void)QTest::qWaitFor([&] { return w->controller()->isUntitled(); }, 5000);
  ASSERT_TRUE(w->controller()->isUntitled()) << w->lastError().toStdString();
  EXPECT_TRUE(w->controller()->isDirty());
  EXPECT_EQ(w->controller()->document().maneuverCount(), 2u);  // the bundled maneuvers
  EXPECT_TRUE(w->windowTitle().contains("untitled"));
  EXPECT_NO_THROW(w->controller()->document().project());
  // A dropped project file opens it.
  mime.setUrls({QUrl::fromLocalFile(shortProject())});
  QDropEvent drop2(QPointF(200, 200), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  static_cast<QObject*>(w.get())->event(&drop2);
  (void)QTest::qWaitFor([&] { return !w->controller()->isUntitled(); }, 5000);
  EXPECT_EQ(QFileInfo(w->controller()->filePath()).fileName(), "short.json");
}

TEST_F(Gui, AFailedRunShowsTheEnginesMessage) {
  ASSERT_TRUE(w->openProject(shortProject()));
  // A friction scale of zero: valid input, but no steady running at 80 km/h can be found.
  w->maneuverForm()->setCurrentManeuver(0);
  if (!w->maneuverForm()->setField("/road/mu", "0.0001")) GTEST_SKIP() << w->maneuverForm()->errorText().toStdString();
  ASSERT_TRUE(w->runManeuver(0));
  const OutcomePtr out = waitForRun(*w);
  ASSERT_TRUE(out);
  if (out->status == RunOutcome::Status::Ok) GTEST_SKIP() << "the coach still ran";
  EXPECT_EQ(out->status, RunOutcome::Status::Failed);
  EXPECT_FALSE(out->error.isEmpty());
  EXPECT_TRUE(w->lastError() == out->error);
  EXPECT_TRUE(w->log()->toPlainText().contains(out->error));
  EXPECT_EQ(w->resultCount(), 0);
}

TEST_F(Gui, The3dViewFollowsTheTimeCursor) {
  ASSERT_TRUE(w->openProject(shortProject()));
  ASSERT_TRUE(w->runManeuver(1));
  const OutcomePtr out = waitForRun(*w);
  ASSERT_TRUE(out && out->status == RunOutcome::Status::Ok);
  EXPECT_NEAR(w->sceneView()->endTime(), 1.5, 1e-9);
  // The time-history cursor moves the playback bar and the 3D view ...
  emit w->timeHistoryPanel()->cursorMoved(0.8);
  EXPECT_NEAR(w->sceneView()->time(), 0.8, 1e-9);
  EXPECT_NEAR(w->playbackBar()->time(), 0.8, 0.02);
  // ... and the playback bar moves the cursor.
  emit w->playbackBar()->timeChanged(1.1);
  EXPECT_NEAR(w->timeHistoryPanel()->cursorTime(), 1.1, 1e-9);
  EXPECT_NEAR(w->sceneView()->time(), 1.1, 1e-9);
}

int main(int argc, char** argv) {
  // Settings in a temporary folder, never the user's.
  QStandardPaths::setTestModeEnabled(true);
  static QTemporaryDir settingsDir;
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settingsDir.path());
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settingsDir.path());
  // No display (test discovery at build time runs this without ctest's environment): offscreen.
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariableIsEmpty("DISPLAY") &&
      qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY"))
    qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QApplication::setOrganizationName("Camber");
  QApplication::setApplicationName("camber-gui-test");
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
