// The result views of the desktop application (gui/panels): time histories of runs simulated
// here (the A01 pendulum, and the coach's step steer for the vehicle channels), the sensitivity
// ranking, the design and objective space and the optimization history of real results
// documents (tests/data/panels/, trimmed from `camber run` outputs: see the README there), and
// documents with missing members and failed points. Drives the widgets as a user would (mouse
// clicks and drags, keys) on the offscreen platform and checks what they show and export.
//
// CAMBER_TEST_PANELS_DIR=DIR writes a screenshot of every panel (QWidget::grab) into DIR.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QPainter>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QSplitter>
#include <QSvgRenderer>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>
#include <QToolTip>
#include <QTreeWidget>
#include <QtCharts/QBarSet>
#include <QtCharts/QChartView>
#include <QtCharts/QHorizontalBarSeries>
#include <QtCharts/QLineSeries>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>

#include "engine/io/model_loader.hpp"
#include "engine/maneuvers/maneuver.hpp"
#include "gui/charts/json_access.hpp"
#include "gui/panels/panels.hpp"

namespace camber {
namespace {

using Json = nlohmann::json;
using panels::RunPtr;

const std::string kSource = CAMBER_SOURCE_DIR;

Json loadJson(const std::string& relative) {
  std::ifstream in(kSource + "/" + relative);
  EXPECT_TRUE(in.good()) << relative;
  return Json::parse(in);
}

const Json& quickstart() {
  static const Json j = loadJson("tests/data/panels/quickstart-results.json");
  return j;
}
const Json& sensitivity() {
  static const Json j = loadJson("tests/data/panels/sensitivity-results.json");
  return j;
}

// The A01 pendulum for `t_end` s, sampled every `dt` s, with rod length L.
RunPtr pendulumRun(double L = 1.0, double t_end = 2.0, double dt = 0.01) {
  auto run = std::make_shared<session::ManeuverRun>();
  run->maneuver = "pendulum";
  run->kind = "straight";
  run->model = loadModel(kSource + "/models/benchmarks/a01-pendulum.json", {{"L", L}});
  SimulationOptions o;
  o.t_end = t_end;
  o.dt_out = dt;
  o.integrator.rtol = 1e-8;
  o.integrator.atol = 1e-10;
  run->result = simulate(run->model, o);
  return run;
}

// The coach through the ISO 7401 step steer (vehicle and tire channels).
RunPtr coachRun() {
  static RunPtr cached = [] {
    auto run = std::make_shared<session::ManeuverRun>();
    const Maneuver man = loadManeuver(kSource + "/models/maneuvers/step-steer.json");
    run->maneuver = man.name;
    run->kind = "step_steer";
    run->model = applyManeuver(loadModel(kSource + "/models/coach/coach.json"), man);
    run->result = simulate(run->model, maneuverOptions(man));
    return RunPtr(run);
  }();
  return cached;
}

std::vector<std::string> channelNames(const RunPtr& run) {
  std::vector<std::string> out;
  for (size_t k = 1; k < run->result.channels.size(); ++k) out.push_back(run->result.channels[k].name);
  return out;
}

const Channel& channel(const RunPtr& run, const std::string& name) {
  const Channel* c = run->result.find(name);
  EXPECT_NE(c, nullptr) << name;
  return *c;
}

// Shows a widget at a size and lets its layout (and the charts' layouts) run.
void showAt(QWidget& w, int width, int height) {
  w.resize(width, height);
  w.show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(&w));
  for (int i = 0; i < 3; ++i) QApplication::processEvents();
}

QList<QLineSeries*> lineSeries(QChartView* view) {
  QList<QLineSeries*> out;
  for (QAbstractSeries* s : view->chart()->series())
    if (auto* l = qobject_cast<QLineSeries*>(s)) out << l;
  return out;
}

QValueAxis* timeAxis(QChartView* view) {
  const auto axes = view->chart()->axes(Qt::Horizontal);
  return axes.isEmpty() ? nullptr : qobject_cast<QValueAxis*>(axes.front());
}

// The viewport position of the value (x, y) on the axes of the first series.
QPoint viewportPosOf(QChartView* view, QPointF value) {
  QChart* chart = view->chart();
  const QPointF p = chart->mapToPosition(value, chart->series().front());
  return view->mapFromScene(chart->mapToScene(p));
}

// The viewport position of time t at the middle of the first value axis.
QPoint viewportPosAtTime(QChartView* view, double t) {
  const auto v = view->chart()->axes(Qt::Vertical);
  auto* y = v.isEmpty() ? nullptr : qobject_cast<QValueAxis*>(v.front());
  return viewportPosOf(view, QPointF(t, y ? 0.5 * (y->min() + y->max()) : 0.0));
}

QStringList readLines(const QString& path) {
  QFile f(path);
  EXPECT_TRUE(f.open(QIODevice::ReadOnly)) << path.toStdString();
  QStringList lines = QString::fromUtf8(f.readAll()).split('\n');
  if (!lines.isEmpty() && lines.back().isEmpty()) lines.pop_back();
  return lines;
}

void screenshot(QWidget& w, const char* name) {
  const char* dir = std::getenv("CAMBER_TEST_PANELS_DIR");
  if (!dir || !*dir) return;
  QDir().mkpath(dir);
  for (int i = 0; i < 3; ++i) QApplication::processEvents();
  EXPECT_TRUE(w.grab().save(QString::fromUtf8(dir) + "/" + name + ".png"));
}

// ---------------------------------------------------------------------------------------------
// Time histories

TEST(TimeHistoryPanel, ChannelTreeGroupsEveryChannelAndFilters) {
  panels::TimeHistoryPanel panel;
  EXPECT_EQ(panel.visibleChannelCount(), 0);
  const RunPtr run = pendulumRun();
  panel.addRun("initial", run);
  EXPECT_EQ(panel.runCount(), 1);
  const auto names = channelNames(run);
  EXPECT_EQ(panel.visibleChannelCount(), static_cast<int>(names.size()));  // every channel but t
  // Grouped by the prefix of the name.
  auto* tree = panel.findChild<QTreeWidget*>();
  ASSERT_NE(tree, nullptr);
  QStringList groups;
  for (int i = 0; i < tree->topLevelItemCount(); ++i) groups << tree->topLevelItem(i)->text(0);
  EXPECT_EQ(groups, (QStringList{"Joints", "Bodies", "Energy, momentum, checks"}));
  // The joint's coordinates under the joint, with their units.
  const auto found = tree->findItems("q.pivot.angle", Qt::MatchExactly | Qt::MatchRecursive);
  ASSERT_EQ(found.size(), 1);
  EXPECT_EQ(found.front()->parent()->text(0), "pivot");
  EXPECT_EQ(found.front()->parent()->parent()->text(0), "Joints");
  EXPECT_EQ(found.front()->text(1), "rad");
  // A first channel is shown by default (no vehicle: the first coordinate).
  EXPECT_EQ(panel.channels(), QStringList{"q.pivot.angle"});
  EXPECT_EQ(found.front()->checkState(0), Qt::Checked);

  // Filter: substring, case-insensitive; several words must all match.
  panel.setFilter("energy");
  EXPECT_EQ(panel.visibleChannelCount(), 3);
  panel.setFilter("ENERGY kin");
  EXPECT_EQ(panel.visibleChannelCount(), 1);
  panel.setFilter("pos.bob");
  EXPECT_EQ(panel.visibleChannelCount(), 3);
  panel.setFilter("no such channel");
  EXPECT_EQ(panel.visibleChannelCount(), 0);
  for (int i = 0; i < tree->topLevelItemCount(); ++i) EXPECT_TRUE(tree->topLevelItem(i)->isHidden());
  panel.setFilter("");
  EXPECT_EQ(panel.visibleChannelCount(), static_cast<int>(names.size()));
  // The filter line is the panel's own: typing in it filters too.
  auto* edit = panel.findChild<QLineEdit*>();
  ASSERT_NE(edit, nullptr);
  QTest::keyClicks(edit, "momentum angular");
  EXPECT_EQ(panel.visibleChannelCount(), 3);
}

TEST(TimeHistoryPanel, VehicleChannelsOfTheCoach) {
  const RunPtr run = coachRun();
  panels::TimeHistoryPanel panel;
  panel.addRun("initial", run);
  auto* tree = panel.findChild<QTreeWidget*>();
  QStringList groups;
  for (int i = 0; i < tree->topLevelItemCount(); ++i) groups << tree->topLevelItem(i)->text(0);
  EXPECT_EQ(groups.mid(0, 5), (QStringList{"Vehicle", "Tires", "Joints", "Bodies", "Forces"}));
  // The lateral acceleration first.
  EXPECT_EQ(panel.channels(), QStringList{"vehicle.ay"});
  int tires = 0, vehicle = 0;
  for (const std::string& n : channelNames(run)) {
    tires += n.rfind("tire.", 0) == 0 && n.size() > 3 && n.substr(n.size() - 3) == ".fz";
    vehicle += n.rfind("vehicle.", 0) == 0;
  }
  ASSERT_GE(tires, 4);
  panel.setFilter("tire fz");
  EXPECT_EQ(panel.visibleChannelCount(), tires);
  panel.setFilter("vehicle");
  EXPECT_GE(panel.visibleChannelCount(), vehicle);
  panel.setFilter("lateral acceleration");  // the description is searched too
  EXPECT_EQ(panel.visibleChannelCount(), 1);
  panel.setFilter("");
  panel.setChannels({"vehicle.ay", "vehicle.roll", "tire.fl.fz", "tire.fr.fz"});
  showAt(panel, 1300, 760);
  screenshot(panel, "time-history-coach");
}

TEST(TimeHistoryPanel, AxisTitlesCarryUnitsOneAxisPerUnit) {
  panels::TimeHistoryPanel panel;
  const RunPtr run = pendulumRun();
  panel.addRun("initial", run);
  panel.setChannels({"q.pivot.angle", "energy.kinetic", "energy.potential", "unknown.channel"});
  EXPECT_EQ(panel.channels(), (QStringList{"q.pivot.angle", "energy.kinetic", "energy.potential"}));
  QChart* chart = panel.chartView()->chart();
  const auto h = chart->axes(Qt::Horizontal);
  ASSERT_EQ(h.size(), 1);
  EXPECT_EQ(h.front()->titleText(), "t  [s]");
  const auto v = chart->axes(Qt::Vertical);
  ASSERT_EQ(v.size(), 2);  // rad and J
  EXPECT_TRUE(v[0]->titleText().endsWith("[rad]")) << v[0]->titleText().toStdString();
  EXPECT_TRUE(v[0]->titleText().contains("q.pivot.angle"));
  EXPECT_TRUE(v[1]->titleText().endsWith("[J]")) << v[1]->titleText().toStdString();
  EXPECT_TRUE(v[1]->titleText().contains("energy.kinetic") && v[1]->titleText().contains("energy.potential"));
  // Each line on the axis of its unit, with the data of its channel.
  const auto lines = lineSeries(panel.chartView());
  ASSERT_EQ(lines.size(), 3);
  EXPECT_EQ(lines[0]->name(), "initial: q.pivot.angle");
  EXPECT_EQ(lines[0]->attachedAxes().back(), v[0]);
  EXPECT_EQ(lines[1]->attachedAxes().back(), v[1]);
  const Channel& q = channel(run, "q.pivot.angle");
  ASSERT_EQ(lines[0]->count(), static_cast<qsizetype>(q.values.size()));
  EXPECT_DOUBLE_EQ(lines[0]->at(100).y(), q.values[100]);
  // Units in the tooltips too: the tree's, and the hover text of the chart.
  auto* tree = panel.findChild<QTreeWidget*>();
  const auto item = tree->findItems("energy.kinetic", Qt::MatchExactly | Qt::MatchRecursive);
  ASSERT_EQ(item.size(), 1);
  EXPECT_TRUE(item.front()->toolTip(0).contains("[J]"));
}

TEST(TimeHistoryPanel, OverlaysOneSeriesPerRunAndChannel) {
  panels::TimeHistoryPanel panel;
  panel.addRun("initial", pendulumRun(1.0));
  panel.addRun("after edit 1", pendulumRun(0.8));
  panel.setChannels({"q.pivot.angle", "energy.total"});
  EXPECT_EQ(panel.runCount(), 2);
  auto lines = lineSeries(panel.chartView());
  ASSERT_EQ(lines.size(), 4);
  QStringList names;
  for (auto* l : lines) names << l->name();
  EXPECT_EQ(names, (QStringList{"initial: q.pivot.angle", "after edit 1: q.pivot.angle", "initial: energy.total",
                                "after edit 1: energy.total"}));
  // The two runs differ (a shorter rod swings faster): the overlay shows two curves.
  EXPECT_NE(lines[0]->at(50).y(), lines[1]->at(50).y());
  // A run under a label already shown replaces it.
  panel.addRun("initial", pendulumRun(1.2));
  EXPECT_EQ(panel.runCount(), 2);
  EXPECT_EQ(panel.runLabels(), (QStringList{"after edit 1", "initial"}));
  // At most maxRuns(), the oldest dropped.
  for (int k = 2; k <= 7; ++k) panel.addRun(QString("after edit %1").arg(k), pendulumRun(1.0 + 0.05 * k, 0.5));
  EXPECT_EQ(panel.runCount(), panel.maxRuns());
  EXPECT_EQ(panel.runLabels().front(), "after edit 2");
  EXPECT_EQ(lineSeries(panel.chartView()).size(), 2 * panel.maxRuns());
  // One channel: a colour per run.
  panel.setChannels({"q.pivot.angle"});
  lines = lineSeries(panel.chartView());
  ASSERT_EQ(lines.size(), panel.maxRuns());
  EXPECT_NE(lines[0]->color(), lines[1]->color());
  showAt(panel, 1200, 650);
  screenshot(panel, "time-history-overlays");
  panel.clearRuns();
  EXPECT_EQ(panel.runCount(), 0);
  EXPECT_EQ(panel.visibleChannelCount(), 0);
  EXPECT_TRUE(lineSeries(panel.chartView()).isEmpty());
  screenshot(panel, "time-history-empty");
}

TEST(TimeHistoryPanel, CursorFollowsClicksDragsAndKeysAndEmits) {
  panels::TimeHistoryPanel panel;
  panel.addRun("initial", pendulumRun());
  showAt(panel, 1200, 700);
  QChartView* view = panel.chartView();
  QSignalSpy spy(&panel, &panels::TimeHistoryPanel::cursorMoved);
  // Set from outside (the 3D view's animation): moves, does not emit.
  panel.setCursorTime(0.5);
  EXPECT_DOUBLE_EQ(panel.cursorTime(), 0.5);
  EXPECT_EQ(spy.count(), 0);
  // A click in the plot at t = 1.2 s.
  const QPoint at = viewportPosAtTime(view, 1.2);
  QTest::mouseClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, at);
  ASSERT_EQ(spy.count(), 1);
  const double t = spy.takeFirst().at(0).toDouble();
  EXPECT_NEAR(t, 1.2, 0.01);
  EXPECT_DOUBLE_EQ(panel.cursorTime(), t);
  // Dragging the cursor line: emits on the way.
  QTest::mousePress(view->viewport(), Qt::LeftButton, Qt::NoModifier, at);
  QTest::mouseMove(view->viewport(), viewportPosAtTime(view, 1.5));
  QTest::mouseRelease(view->viewport(), Qt::LeftButton, Qt::NoModifier, viewportPosAtTime(view, 1.6));
  ASSERT_GE(spy.count(), 2);
  EXPECT_NEAR(spy.back().at(0).toDouble(), 1.5, 0.01);
  EXPECT_NEAR(panel.cursorTime(), 1.5, 0.01);
  // No zoom happened (the drag moved the cursor).
  EXPECT_DOUBLE_EQ(timeAxis(view)->min(), 0.0);
  // Keys: Shift+Right one sample later.
  spy.clear();
  const double before = panel.cursorTime();
  view->setFocus();
  QTest::keyClick(view, Qt::Key_Right, Qt::ShiftModifier);
  ASSERT_EQ(spy.count(), 1);
  EXPECT_NEAR(panel.cursorTime(), before + 0.01, 1e-9);
  // The readout under the chart names the value at the cursor with its unit.
  bool readout = false;
  for (QLabel* l : panel.findChildren<QLabel*>())
    readout = readout || (l->text().contains("q.pivot.angle:") && l->text().contains("initial = ") && l->text().contains(" rad"));
  EXPECT_TRUE(readout);
  screenshot(panel, "time-history-pendulum");
}

TEST(TimeHistoryPanel, ZoomPanAndResetByMouseAndKeys) {
  panels::TimeHistoryPanel panel;
  panel.addRun("initial", pendulumRun());
  showAt(panel, 1200, 700);
  QChartView* view = panel.chartView();
  QValueAxis* t = timeAxis(view);
  ASSERT_NE(t, nullptr);
  const double lo = t->min(), hi = t->max();
  // A rubber band from t = 0.5 to 1.0 s.
  const QPoint a = viewportPosAtTime(view, 0.5) - QPoint(0, 100), b = viewportPosAtTime(view, 1.0) + QPoint(0, 100);
  QTest::mousePress(view->viewport(), Qt::LeftButton, Qt::NoModifier, a);
  QTest::mouseMove(view->viewport(), (a + b) / 2);
  QTest::mouseMove(view->viewport(), b);
  QTest::mouseRelease(view->viewport(), Qt::LeftButton, Qt::NoModifier, b);
  EXPECT_NEAR(t->min(), 0.5, 0.02);
  EXPECT_NEAR(t->max(), 1.0, 0.02);
  EXPECT_GT(t->tickInterval(), 0);
  EXPECT_LE(t->tickInterval(), 0.1 + 1e-12);  // ticks follow the zoom
  // Arrow keys pan.
  view->setFocus();
  const double zoomedLo = t->min();
  QTest::keyClick(view, Qt::Key_Right);
  EXPECT_GT(t->min(), zoomedLo);
  // Home resets.
  QTest::keyClick(view, Qt::Key_Home);
  EXPECT_DOUBLE_EQ(t->min(), lo);
  EXPECT_DOUBLE_EQ(t->max(), hi);
  // The wheel zooms in around the mouse, a double click resets.
  QWheelEvent wheel(QPointF(viewportPosAtTime(view, 1.0)), view->viewport()->mapToGlobal(QPointF(0, 0)),
                    QPoint(), QPoint(0, 240), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(view->viewport(), &wheel);
  EXPECT_GT(t->min(), lo);
  EXPECT_LT(t->max(), hi);
  QTest::mouseDClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, viewportPosAtTime(view, 1.0));
  EXPECT_DOUBLE_EQ(t->min(), lo);
  EXPECT_DOUBLE_EQ(t->max(), hi);
}

TEST(TimeHistoryPanel, CsvHasUnitsInTheHeaderAndOneRowPerSample) {
  QTemporaryDir dir;
  panels::TimeHistoryPanel panel;
  const RunPtr a = pendulumRun(1.0), b = pendulumRun(0.8);
  panel.addRun("initial", a);
  panel.addRun("after edit 1", b);
  panel.setChannels({"q.pivot.angle", "energy.total"});
  const QString path = dir.filePath("th.csv");
  QString error;
  ASSERT_TRUE(panel.exportCsv(path, &error)) << error.toStdString();
  const QStringList lines = readLines(path);
  ASSERT_FALSE(lines.isEmpty());
  EXPECT_EQ(lines.front(), "t [s],initial: q.pivot.angle [rad],after edit 1: q.pivot.angle [rad],"
                           "initial: energy.total [J],after edit 1: energy.total [J]");
  const Channel& t = channel(a, "t");
  ASSERT_EQ(lines.size(), static_cast<qsizetype>(t.values.size()) + 1);
  const QStringList row = lines[101].split(',');
  ASSERT_EQ(row.size(), 5);
  EXPECT_NEAR(row[0].toDouble(), t.values[100], 1e-12);
  EXPECT_NEAR(row[1].toDouble(), channel(a, "q.pivot.angle").values[100], 1e-9);
  EXPECT_NEAR(row[2].toDouble(), channel(b, "q.pivot.angle").values[100], 1e-9);
  EXPECT_NEAR(row[4].toDouble(), channel(b, "energy.total").values[100], 1e-9);

  // Runs on different time grids: the union of the times, empty cells where a run has no sample.
  panel.addRun("coarse", pendulumRun(1.0, 1.0, 0.02));
  panel.setChannels({"q.pivot.angle"});
  ASSERT_TRUE(panel.exportCsv(path, &error)) << error.toStdString();
  const QStringList mixed = readLines(path);
  EXPECT_EQ(mixed.size(), static_cast<qsizetype>(t.values.size()) + 1);  // the 0.02 s grid is within the 0.01 s one
  EXPECT_TRUE(mixed.back().endsWith(','));                                 // t = 2 s: no sample of the 1 s run
  // Nothing shown: refused, and the earlier file left as it was.
  panel.clearRuns();
  EXPECT_FALSE(panel.exportCsv(path, &error));
  EXPECT_FALSE(error.isEmpty());
  EXPECT_EQ(readLines(path), mixed);
}

TEST(Export, PngAndSvgDecodeAtTheRequestedSize) {
  QTemporaryDir dir;
  panels::TimeHistoryPanel panel;
  panel.addRun("initial", pendulumRun());
  showAt(panel, 900, 600);
  const QString png = dir.filePath("chart.png"), svg = dir.filePath("chart.svg");
  QString error;
  ASSERT_TRUE(panels::exportChartPng(panel.chartView(), png, QSize(800, 500), &error)) << error.toStdString();
  QImage image(png);
  ASSERT_FALSE(image.isNull());
  EXPECT_EQ(image.size(), QSize(800, 500));
  // Not blank: the line's colour (palette::series(0) for one run not called "initial": black).
  int dark = 0;
  for (int y = 0; y < image.height(); y += 2)
    for (int x = 0; x < image.width(); x += 2) dark += qGray(image.pixel(x, y)) < 60;
  EXPECT_GT(dark, 200);
  ASSERT_TRUE(panels::exportChartSvg(panel.chartView(), svg, QSize(640, 480), &error)) << error.toStdString();
  // The drawing is 640 x 480 px: its view box, and its width and height in mm at 96 px per inch
  // (CSS pixels; QSvgRenderer's defaultSize() counts mm at 90 dpi, so it is not the check).
  QSvgRenderer renderer(svg);
  ASSERT_TRUE(renderer.isValid());
  EXPECT_EQ(renderer.viewBoxF(), QRectF(0, 0, 640, 480));
  {
    QFile f(svg);
    ASSERT_TRUE(f.open(QIODevice::ReadOnly));
    const QString text = QString::fromUtf8(f.read(400));
    const QRegularExpressionMatch w = QRegularExpression("width=\"([0-9.]+)mm\"").match(text);
    const QRegularExpressionMatch h = QRegularExpression("height=\"([0-9.]+)mm\"").match(text);
    ASSERT_TRUE(w.hasMatch() && h.hasMatch()) << text.toStdString();
    EXPECT_NEAR(w.captured(1).toDouble() / 25.4 * 96, 640, 0.01);
    EXPECT_NEAR(h.captured(1).toDouble() / 25.4 * 96, 480, 0.01);
  }
  // Decoded: drawn into a 640 x 480 image, it shows the chart (dark axis text and line).
  QImage drawn(640, 480, QImage::Format_ARGB32);
  drawn.fill(Qt::white);
  {
    QPainter painter(&drawn);
    renderer.render(&painter);
  }
  int ink = 0;
  for (int y = 0; y < drawn.height(); y += 2)
    for (int x = 0; x < drawn.width(); x += 2) ink += qGray(drawn.pixel(x, y)) < 100;
  EXPECT_GT(ink, 200);
  // The view is intact after the export (the chart is given back at its size).
  EXPECT_EQ(panel.chartView()->chart()->scene(), panel.chartView()->scene());
  EXPECT_NEAR(panel.chartView()->chart()->size().width(), panel.chartView()->viewport()->width(), 2);
  // Failures leave the target untouched.
  const QByteArray before = [&] {
    QFile f(png);
    f.open(QIODevice::ReadOnly);
    return f.readAll();
  }();
  panels::TimeHistoryPanel empty;
  EXPECT_FALSE(panels::exportChartPng(empty.chartView(), png, QSize(800, 500), &error));  // placeholder only
  EXPECT_FALSE(error.isEmpty());
  EXPECT_FALSE(panels::exportChartPng(panel.chartView(), png, QSize(0, 500), &error));
  EXPECT_FALSE(panels::exportChartSvg(panel.chartView(), dir.filePath("no/such/dir/x.svg"), QSize(640, 480), &error));
  QFile f(png);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  EXPECT_EQ(f.readAll(), before);
  EXPECT_FALSE(panels::exportChartPng(nullptr, png, QSize(10, 10), &error));
}

// ---------------------------------------------------------------------------------------------
// Sensitivity ranking

QTableView* tableOf(panels::SensitivityPanel& p) { return p.findChild<QTableView*>(); }

TEST(SensitivityPanel, TableSortsAndParameterAtFollowsTheOrder) {
  panels::SensitivityPanel panel;
  EXPECT_EQ(panel.maneuverCount(), 0);
  EXPECT_EQ(panel.rowCount(), 0);
  const Json& doc = sensitivity();
  panel.setResults(doc);
  const Json& study = doc["studies"][0];
  ASSERT_EQ(panel.maneuverCount(), static_cast<int>(study["maneuvers"].size()));
  const Json& ranking = study["maneuvers"][0]["ranking"];
  ASSERT_EQ(panel.rowCount(), static_cast<int>(ranking.size()));
  for (int r = 0; r < panel.rowCount(); ++r)
    EXPECT_EQ(panel.parameterAt(r).toStdString(), ranking[static_cast<size_t>(r)]["name"].get<std::string>());
  QTableView* table = tableOf(panel);
  ASSERT_NE(table, nullptr);
  // By name.
  table->sortByColumn(1, Qt::AscendingOrder);
  std::vector<std::string> names;
  for (const Json& e : ranking) names.push_back(e["name"]);
  std::sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
    return QString::fromStdString(a).toLower() < QString::fromStdString(b).toLower();
  });
  EXPECT_EQ(panel.parameterAt(0).toStdString(), names.front());
  EXPECT_EQ(panel.parameterAt(panel.rowCount() - 1).toStdString(), names.back());
  // By normalised sensitivity, smallest first: numerically, not as text.
  table->sortByColumn(3, Qt::AscendingOrder);
  EXPECT_EQ(panel.parameterAt(0).toStdString(), ranking.back()["name"].get<std::string>());
  EXPECT_EQ(panel.parameterAt(panel.rowCount() - 1), "l0_f");
  // A click on the header of "#" sorts by rank again (and a second click reverses).
  showAt(panel, 1300, 800);
  QHeaderView* header = table->horizontalHeader();
  const QPoint rankHeader(header->sectionViewportPosition(0) + header->sectionSize(0) / 2, header->height() / 2);
  QTest::mouseClick(header->viewport(), Qt::LeftButton, Qt::NoModifier, rankHeader);
  const QString first = panel.parameterAt(0);
  QTest::mouseClick(header->viewport(), Qt::LeftButton, Qt::NoModifier, rankHeader);
  EXPECT_NE(panel.parameterAt(0), first);
  EXPECT_TRUE(panel.parameterAt(0) == "l0_f" || first == "l0_f");
  // Out of range: empty.
  EXPECT_TRUE(panel.parameterAt(-1).isEmpty());
  EXPECT_TRUE(panel.parameterAt(panel.rowCount()).isEmpty());
  // Column headers carry units.
  EXPECT_TRUE(table->model()->headerData(3, Qt::Horizontal).toString().contains("[m or rad]"));
  EXPECT_TRUE(table->model()->headerData(6, Qt::Horizontal).toString().contains("[s]"));
}

// A ranking by a channel (rank_by): the value columns name its symbol and unit, the location
// column the channel.
TEST(SensitivityPanel, HeadersFollowTheRankedChannel) {
  Json doc = sensitivity();
  for (Json& e : doc["studies"][0]["maneuvers"][0]["ranking"]) {
    e["coordinate"] = "vehicle.cg.ay";
    e["channel_unit"] = "m/s²";
  }
  panels::SensitivityPanel panel;
  panel.setResults(doc);
  QTableView* table = tableOf(panel);
  ASSERT_NE(table, nullptr);
  const QString normalised = table->model()->headerData(3, Qt::Horizontal).toString();
  EXPECT_TRUE(normalised.contains("∂y/∂x") && normalised.contains("[m/s²]")) << normalised.toStdString();
  EXPECT_EQ(table->model()->headerData(5, Qt::Horizontal).toString(), "channel");
}

TEST(SensitivityPanel, SelectionShowsTheParametersHistories) {
  panels::SensitivityPanel panel;
  panel.setResults(sensitivity());
  showAt(panel, 1400, 850);
  QStringList selected;
  QObject::connect(&panel, &panels::SensitivityPanel::parameterSelected, [&](const QString& n) { selected << n; });
  // Before a selection: the histories of the top parameters, as the report draws them.
  ASSERT_FALSE(lineSeries(panel.historyView()).isEmpty());
  EXPECT_EQ(lineSeries(panel.historyView()).size(), 3);
  panel.selectParameter("l0_r");
  EXPECT_EQ(selected, QStringList{"l0_r"});
  EXPECT_EQ(panel.selectedParameter(), "l0_r");
  const auto lines = lineSeries(panel.historyView());
  ASSERT_EQ(lines.size(), 3);
  QLineSeries* chosen = nullptr;
  for (QLineSeries* l : lines)
    if (l->name() == "l0_r") chosen = l;
  ASSERT_NE(chosen, nullptr);
  for (QLineSeries* l : lines)
    if (l != chosen) {
      EXPECT_GT(chosen->pen().widthF(), l->pen().widthF());
    }
  EXPECT_EQ(lines.back(), chosen);  // drawn on top
  // The history has the study's values.
  const Json& h = sensitivity()["studies"][0]["maneuvers"][0]["histories"][2];
  ASSERT_EQ(h["parameter"], "l0_r");
  ASSERT_EQ(chosen->count(), static_cast<qsizetype>(h["t"].size()));
  EXPECT_DOUBLE_EQ(chosen->at(10).y(), h["values"][10].get<double>());
  // The table follows, and the bar of the parameter is selected.
  QTableView* table = tableOf(panel);
  ASSERT_TRUE(table->selectionModel()->currentIndex().isValid());
  EXPECT_EQ(panel.parameterAt(table->selectionModel()->currentIndex().row()), "l0_r");
  QBarSet* set = nullptr;
  for (QAbstractSeries* s : panel.rankingView()->chart()->series())
    if (auto* b = qobject_cast<QHorizontalBarSeries*>(s)) set = b->barSets().front();
  ASSERT_NE(set, nullptr);
  ASSERT_EQ(set->selectedBars().size(), 1);
  EXPECT_EQ(set->count(), 10);
  EXPECT_EQ(set->selectedBars().front(), 7);  // 3rd largest of 10, largest on top (index 9)
  // A click on a bar selects its parameter (index 9: the largest, l0_f; index 8: k_f).
  emit set->clicked(9);
  EXPECT_EQ(selected.back(), "l0_f");
  {
    QChartView* rv = panel.rankingView();
    QAbstractSeries* bars = rv->chart()->series().front();
    const QPointF onBar = rv->chart()->mapToPosition(QPointF(set->at(8) * 0.5, 8), bars);
    QTest::mouseClick(rv->viewport(), Qt::LeftButton, Qt::NoModifier, rv->mapFromScene(rv->chart()->mapToScene(onBar)));
    EXPECT_EQ(selected.back(), "k_f");
  }
  // A row clicked in the table.
  const int row = [&] {
    for (int r = 0; r < panel.rowCount(); ++r)
      if (panel.parameterAt(r) == "k_f") return r;
    return -1;
  }();
  ASSERT_GE(row, 0);
  const QRect cell = table->visualRect(table->model()->index(row, 1));
  QTest::mouseClick(table->viewport(), Qt::LeftButton, Qt::NoModifier, cell.center());
  EXPECT_EQ(selected.back(), "k_f");
  // The keyboard moves the selection.
  table->setFocus();
  QTest::keyClick(table, Qt::Key_Down);
  EXPECT_EQ(selected.back(), panel.parameterAt(row + 1));
  // A parameter without stored histories says so.
  panel.selectParameter("k_stab_f");
  bool said = false;
  for (QLabel* l : panel.findChildren<QLabel*>()) said = said || l->text().contains("No time history of k_stab_f");
  EXPECT_TRUE(said);
  screenshot(panel, "sensitivity");
  // Unknown names are ignored.
  const auto n = selected.size();
  panel.selectParameter("no_such_parameter");
  EXPECT_EQ(selected.size(), n);
  // The other maneuver: its own ranking and histories.
  panel.setManeuver(1);
  const Json& m1 = sensitivity()["studies"][0]["maneuvers"][1];
  EXPECT_EQ(panel.rowCount(), static_cast<int>(m1["ranking"].size()));
  EXPECT_EQ(panel.parameterAt(0).toStdString(), m1["ranking"][0]["name"].get<std::string>());
  EXPECT_TRUE(panel.historyView()->chart()->title().contains("speed bumps"));
}

TEST(SensitivityPanel, CsvOfTheRanking) {
  QTemporaryDir dir;
  panels::SensitivityPanel panel;
  panel.setResults(sensitivity());
  const QString path = dir.filePath("ranking.csv");
  QString error;
  ASSERT_TRUE(panel.exportCsv(path, &error)) << error.toStdString();
  const QStringList lines = readLines(path);
  ASSERT_EQ(lines.size(), panel.rowCount() + 1);
  EXPECT_TRUE(lines[0].startsWith("rank,parameter,unit,max |∂q/∂x| [m or rad]"));
  EXPECT_TRUE(lines[1].startsWith("1,l0_f,m,15.239630"));
}

// ---------------------------------------------------------------------------------------------
// Design space and objective space

TEST(DesignSpacePanel, DrawsEveryPointOfTheDocument) {
  panels::DesignSpacePanel panel;
  EXPECT_EQ(panel.pointCount(), 0);
  const Json& doc = quickstart();
  panel.setResults(doc);
  const Json& points = doc["studies"][0]["points"];
  ASSERT_EQ(points.size(), 16u);
  // The sweep's 16 points, the optimum of the one optimize study, the initial design.
  EXPECT_EQ(panel.pointCount(), 16 + 1 + 1);
  // The chart draws the same: feasible, infeasible and failed points add up to the sweep.
  qsizetype drawn = 0;
  for (QAbstractSeries* s : panel.designView()->chart()->series()) {
    auto* sc = qobject_cast<QScatterSeries*>(s);
    if (sc && (sc->name().startsWith("feasible") || sc->name().startsWith("infeasible") || sc->name().startsWith("failed")))
      drawn += sc->count();
  }
  EXPECT_EQ(drawn, 16);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(panel.pointAt(i), points[static_cast<size_t>(i)]) << i;
  EXPECT_EQ(panel.pointAt(16), doc["studies"][1]["optimum"]);
  EXPECT_EQ(panel.pointAt(17)["x"], doc["studies"][1]["initial"]["x"]);
  EXPECT_TRUE(panel.pointAt(18).is_null());
  EXPECT_EQ(panel.sweepCount(), 1);
}

TEST(DesignSpacePanel, TooltipsNameDesignValuesWithUnitsAndObjectives) {
  panels::DesignSpacePanel panel;
  const Json& doc = quickstart();
  panel.setResults(doc);
  const Json& p = doc["studies"][0]["points"][1];  // ok, feasible
  const QString tip = panel.tooltipForPoint(1);
  auto value = [](double v) { return QString::fromStdString(charts::formatNumber(v, 5)); };
  EXPECT_TRUE(tip.contains("point 2 of 16: feasible")) << tip.toStdString();
  EXPECT_TRUE(tip.contains("l0_f = " + value(p["b"][0]) + " m")) << tip.toStdString();
  EXPECT_TRUE(tip.contains("l0_r = " + value(p["b"][1]) + " m")) << tip.toStdString();
  EXPECT_TRUE(tip.contains("handling ψ = " + value(p["psi"][0]) + " m/s")) << tip.toStdString();
  EXPECT_TRUE(tip.contains("comfort ψ = " + value(p["psi"][1]) + " m/s^1.5")) << tip.toStdString();
  EXPECT_TRUE(tip.contains("(f = ")) << tip.toStdString();
  EXPECT_TRUE(tip.contains("grip")) << tip.toStdString();
  // A failed point: its design, the state and the cause; no objective values.
  const QString failed = panel.tooltipForPoint(2);
  EXPECT_TRUE(failed.contains(": failed"));
  EXPECT_TRUE(failed.contains("l0_f = "));
  EXPECT_TRUE(failed.contains("cause: "));
  EXPECT_FALSE(failed.contains("ψ ="));
  // The optimum.
  EXPECT_TRUE(panel.tooltipForPoint(16).contains("Optimum of \"minimax\""));
  EXPECT_TRUE(panel.tooltipForPoint(16).contains("γ = "));
  EXPECT_TRUE(panel.tooltipForPoint(99).isEmpty());
}

TEST(DesignSpacePanel, ClickingAPointEmitsItsEval) {
  panels::DesignSpacePanel panel;
  const Json& doc = quickstart();
  panel.setResults(doc);
  showAt(panel, 1500, 700);
  std::vector<Json> emitted;
  QObject::connect(&panel, &panels::DesignSpacePanel::designPointActivated, [&](const Json& j) { emitted.push_back(j); });
  panel.activatePoint(5);
  ASSERT_EQ(emitted.size(), 1u);
  EXPECT_EQ(emitted.back(), doc["studies"][0]["points"][5]);
  panel.activatePoint(-1);
  panel.activatePoint(1000);
  EXPECT_EQ(emitted.size(), 1u);
  // A mouse click on point 2 (x = 0.75, 0.25) in the design view.
  QChartView* view = panel.designView();
  QTest::mouseClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, viewportPosOf(view, QPointF(0.75, 0.25)));
  ASSERT_EQ(emitted.size(), 2u);
  EXPECT_EQ(emitted.back(), doc["studies"][0]["points"][1]);
  // Hovering shows the point's tooltip.
  QTest::mouseMove(view->viewport(), viewportPosOf(view, QPointF(0.75, 0.25)));
  QApplication::processEvents();
  EXPECT_TRUE(QToolTip::isVisible());
  EXPECT_TRUE(QToolTip::text().contains("l0_f = ")) << QToolTip::text().toStdString();
  EXPECT_EQ(QToolTip::text().left(panel.tooltipForPoint(1).size()), panel.tooltipForPoint(1));
  // Next to nothing: no emission (and no zoom: a click is not a drag).
  QTest::mouseClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, viewportPosOf(view, QPointF(0.97, 0.5)));
  EXPECT_EQ(emitted.size(), 2u);
  // In the objective view: the optimum, at its f.
  QChartView* ov = panel.objectiveView();
  const Json& opt = doc["studies"][1]["optimum"];
  QTest::mouseClick(ov->viewport(), Qt::LeftButton, Qt::NoModifier,
                    viewportPosOf(ov, QPointF(opt["f"][0].get<double>(), opt["f"][1].get<double>())));
  ASSERT_EQ(emitted.size(), 3u);
  EXPECT_EQ(emitted.back(), opt);
  // Keyboard: Page Down to the point after the one clicked, Enter uses it; Page Up back.
  view->setFocus();
  QTest::keyClick(view, Qt::Key_PageDown);
  QTest::keyClick(view, Qt::Key_Return);
  ASSERT_EQ(emitted.size(), 4u);
  EXPECT_EQ(emitted.back(), doc["studies"][0]["points"][2]);
  QTest::keyClick(view, Qt::Key_PageUp);
  QTest::keyClick(view, Qt::Key_PageUp);
  QTest::keyClick(view, Qt::Key_Enter);
  ASSERT_EQ(emitted.size(), 5u);
  EXPECT_EQ(emitted.back(), doc["studies"][0]["points"][0]);
  screenshot(panel, "design-space");
}

TEST(DesignSpacePanel, CsvOfThePoints) {
  QTemporaryDir dir;
  panels::DesignSpacePanel panel;
  panel.setResults(quickstart());
  const QString path = dir.filePath("points.csv");
  QString error;
  ASSERT_TRUE(panel.exportCsv(path, &error)) << error.toStdString();
  const QStringList lines = readLines(path);
  ASSERT_EQ(lines.size(), panel.pointCount() + 1);
  EXPECT_TRUE(lines[0].contains("l0_f [m]"));
  EXPECT_TRUE(lines[0].contains("psi.handling [m/s]"));
  EXPECT_TRUE(lines[3].contains(",failed,false,"));
}

// ---------------------------------------------------------------------------------------------
// Optimization history

TEST(HistoryPanel, OneEntryPerOptimizeStudy) {
  panels::HistoryPanel panel;
  EXPECT_EQ(panel.studyCount(), 0);
  panel.setResults(quickstart());
  EXPECT_EQ(panel.studyCount(), 1);
  ASSERT_FALSE(lineSeries(panel.designView()).isEmpty());
  ASSERT_FALSE(lineSeries(panel.objectiveView()).isEmpty());
  EXPECT_TRUE(panel.designView()->chart()->title().contains("minimax"));
  // Two studies: the second shown on request.
  Json two = quickstart();
  Json second = two["studies"][1];
  second["name"] = "again";
  two["studies"].push_back(second);
  panel.setResults(two);
  EXPECT_EQ(panel.studyCount(), 2);
  panel.setStudy(1);
  EXPECT_TRUE(panel.designView()->chart()->title().contains("again"));
  panel.setStudy(7);  // ignored
  EXPECT_TRUE(panel.designView()->chart()->title().contains("again"));
  // Wide: the two charts side by side; tall: one above the other.
  auto* split = panel.findChild<QSplitter*>();
  ASSERT_NE(split, nullptr);
  showAt(panel, 1000, 1000);
  EXPECT_EQ(split->orientation(), Qt::Vertical);
  showAt(panel, 1600, 800);
  EXPECT_EQ(split->orientation(), Qt::Horizontal);
  panel.setStudy(0);
  screenshot(panel, "history");
  QTemporaryDir dir;
  QString error;
  ASSERT_TRUE(panel.exportCsv(dir.filePath("h.csv"), &error)) << error.toStdString();
  EXPECT_TRUE(readLines(dir.filePath("h.csv")).front().startsWith("iteration,status,feasible,"));
  panel.setResults(sensitivity());
  EXPECT_EQ(panel.studyCount(), 0);
  EXPECT_TRUE(lineSeries(panel.designView()).isEmpty());
}

// ---------------------------------------------------------------------------------------------
// Incomplete and odd documents: shown where possible, never a crash.

TEST(Panels, DocumentsMissingMembersOrWithFailedPoints) {
  Json failedSweep = {{"format", "camber-results/1"},
                      {"design_variables", {{{"name", "a"}, {"unit", "m"}}, {{"name", "b"}}}},
                      {"studies",
                       {{{"kind", "sweep"},
                         {"points",
                          {{{"x", {0.2, 0.3}}, {"status", "failed"}, {"psi", nullptr}, {"f", nullptr}},
                           {{"x", {0.4, nullptr}}, {"status", "ok"}},
                           {{"status", "ok"}, {"f", {0.1, 0.2}}},
                           "not an object",
                           {{"x", {0.6, 0.7}}, {"f", {0.1, 0.2}}, {"psi", {1, 2}}, {"g", {0.5}}}}}}}}};
  std::vector<Json> docs = {Json(),
                            Json::object(),
                            Json::array({1, 2}),
                            {{"studies", "bad"}},
                            {{"studies", {{{"kind", "sweep"}}, {{"kind", "optimize"}}, {{"kind", "sensitivity"}}}}},
                            {{"studies", {{{"kind", "sensitivity"}, {"maneuvers", {{{"ranking", {{{"name", 5}}}}}, 3}}}}}},
                            {{"design_variables", 5}, {"studies", {{{"kind", "optimize"}, {"history", {1, {{"iteration", 0}}}}}}}},
                            failedSweep};
  // A trimmed real document: members removed one at a time.
  for (const char* key : {"design_variables", "objectives", "constraints", "runs", "normalisation"}) {
    Json d = quickstart();
    d.erase(key);
    docs.push_back(d);
  }
  {
    Json d = sensitivity();
    d["studies"][0]["maneuvers"][0].erase("histories");
    d["studies"][0]["maneuvers"][1].erase("ranking");
    docs.push_back(d);
  }
  panels::SensitivityPanel sens;
  panels::DesignSpacePanel space;
  panels::HistoryPanel history;
  for (const Json& d : docs) {
    sens.setResults(d);
    for (int m = 0; m < sens.maneuverCount(); ++m) {
      sens.setManeuver(m);
      if (sens.rowCount() > 0) sens.selectParameter(sens.parameterAt(0));
    }
    space.setResults(d);
    for (int i = 0; i < space.pointCount(); ++i) {
      (void)space.tooltipForPoint(i);
      space.activatePoint(i);
    }
    history.setResults(d);
    for (int s = 0; s < history.studyCount(); ++s) history.setStudy(s);
  }
  // The failed sweep: the points with two x are drawn (the failed one as a cross).
  space.setResults(failedSweep);
  EXPECT_EQ(space.pointCount(), 2);
  EXPECT_TRUE(space.tooltipForPoint(0).contains("failed"));
  EXPECT_TRUE(space.tooltipForPoint(0).contains("a = ") && space.tooltipForPoint(0).contains(" m"));
  EXPECT_TRUE(space.tooltipForPoint(1).contains("infeasible"));
  space.clear();
  EXPECT_EQ(space.pointCount(), 0);
  // A sensitivity document has no design space: the views say so.
  space.setResults(sensitivity());
  EXPECT_EQ(space.pointCount(), 0);
  EXPECT_FALSE(space.designView()->chart()->title().isEmpty());
  sens.clear();
  EXPECT_EQ(sens.rowCount(), 0);
  EXPECT_EQ(sens.maneuverCount(), 0);
  // A run without channels, or null: ignored.
  panels::TimeHistoryPanel th;
  th.addRun("empty", std::make_shared<session::ManeuverRun>());
  th.addRun("null", nullptr);
  EXPECT_EQ(th.runCount(), 0);
  th.setChannels({"x"});
  th.setCursorTime(std::nan(""));
  EXPECT_EQ(th.cursorTime(), 0.0);
}

}  // namespace
}  // namespace camber

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
