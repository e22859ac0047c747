#pragma once
// The chart view every panel uses (internal to gui/panels): a QChartView that takes over the
// charts of the builders (gui/charts) and adds what a window needs and a report does not:
//   zoom: drag a rectangle with the left button, the wheel (Shift: time / x axis only, Ctrl: y
//         only), + and - keys; pan: drag with the middle button, arrow keys; reset: double click
//         or Home (the builder's ranges and ticks come back; while zoomed, ticks follow the range);
//   a layout that fits the size: the builders draw for the report's 1000 x 700 px, a window may
//         be smaller, so ticks are thinned where their labels would not fit and a legend on the
//         right moves below a narrow chart (at the report's size, e.g. in an export, the chart is
//         the builder's again);
//   clicks and hovers reported in chart coordinates (the panels map them to points or times);
//   a context menu (right click, Menu key, Shift+F10) to export the chart to PNG or SVG and the
//   shown series to CSV, and to reset the zoom.
// Without a chart it shows a placeholder chart with a one-line reason.
#include <functional>
#include <vector>

#include <QPointer>
#include <QtCharts/QChartView>
#include <QtCharts/QValueAxis>

#include "gui/charts/style.hpp"

class QRubberBand;

namespace camber::panels {

class ChartView : public QChartView {
  Q_OBJECT
 public:
  explicit ChartView(QWidget* parent = nullptr);
  ~ChartView() override;

  // Shows `chart` (the view takes it; the previous chart is deleted). nullptr: the placeholder
  // with `emptyText` as its title.
  void showChart(QChart* chart, const QString& emptyText = QString());
  bool hasContent() const { return content_; }  // a real chart, not the placeholder
  // Zoom and pan by mouse and keys (off for bar charts).
  void setZoomable(bool on) { zoomable_ = on; }
  bool zoomable() const { return zoomable_; }
  bool isZoomed() const { return zoomed_; }
  void resetZoom();
  // Zooms by `factor` (> 1 in) around `centre` (chart coordinates) on the x and / or y axes.
  void zoomAround(double factor, QPointF centre, bool x = true, bool y = true);
  void panBy(QPointF pixels);  // moves the view by pixels (x right, y up)

  // Chart coordinates of a viewport position, and back.
  QPointF toChart(QPoint viewportPos) const;
  QPoint toViewport(QPointF chartPos) const;
  // The value (x, y) of a chart position on the axes of `series` (the first series when null).
  QPointF valueAt(QPointF chartPos, QAbstractSeries* series = nullptr) const;

  // Hooks of the owning panel.
  // A left press at a chart position: return true to take the drag (press, moves, release are
  // then reported by dragged/dragFinished instead of zooming).
  std::function<bool(QPointF)> grabPress;
  // Keys the panel handles before the view (return true when handled).
  std::function<bool(QKeyEvent*)> keyHook;
  // "Export CSV…" in the context menu (absent when not set).
  std::function<bool(const QString& path, QString* error)> csvExporter;
  QString exportName = QStringLiteral("chart");  // default file stem of the export dialogs
  QSize exportSize = QSize(1000, 700);            // the report's figure size

  // The export dialogs (also the context menu's actions); true when written.
  bool exportDialog(const QString& format);

 signals:
  void clicked(QPointF chartPos);   // left click without drag
  void dragged(QPointF chartPos);   // while a grabbed press moves (see grabPress)
  void dragFinished(QPointF chartPos);
  void hovered(QPointF chartPos, QPoint viewportPos);  // mouse moves with no button down
  void hoverLeft();
  void zoomChanged();  // after every zoom, pan or reset

 protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void contextMenuEvent(QContextMenuEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  struct AxisHome {
    QPointer<QValueAxis> axis;
    double min, max, interval, anchor;
    QValueAxis::TickType type;
    int count;
    QString format;
  };
  void captureHome();
  void adaptLayout();  // ticks and legend for the chart's current size (see above)
  enum class Mode { None, Pending, Rubber, Grab, Pan };
  Mode mode_ = Mode::None;
  QPoint origin_, last_;
  QRubberBand* band_ = nullptr;
  bool zoomable_ = true, zoomed_ = false, content_ = false, adapting_ = false;
  Qt::Alignment legendHome_;
  std::vector<AxisHome> home_;
};

// A nice tick step (1, 2, 2.5 or 5 x 10^k) for `span` in at most `intervals` intervals, with
// the decimals its labels need.
using camber::charts::niceStep;  // gui/charts/style.hpp

}  // namespace camber::panels
