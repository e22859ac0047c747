// The interactive chart view of the panels (see chart_view.hpp).
#include "gui/panels/chart_view.hpp"

#include <algorithm>
#include <cmath>

#include <QContextMenuEvent>
#include <QFontMetricsF>
#include <QFileDialog>
#include <QKeyEvent>
#include <QMenu>
#include <QMessageBox>
#include <QMouseEvent>
#include <QRubberBand>
#include <QWheelEvent>
#include <QtCharts/QAbstractAxis>
#include <QtCharts/QLegend>

#include "gui/panels/panel_support.hpp"
#include "gui/panels/panels.hpp"

namespace camber::panels {

ChartView::ChartView(QWidget* parent) : QChartView(parent) {
  setRenderHint(QPainter::Antialiasing);
  setRubberBand(QChartView::NoRubberBand);
  setDragMode(QGraphicsView::NoDrag);
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);
  viewport()->setMouseTracking(true);
  setFrameShape(QFrame::StyledPanel);
  setMinimumSize(240, 180);
  band_ = new QRubberBand(QRubberBand::Rectangle, viewport());
  setWhatsThis(tr("Drag a rectangle: zoom in. Wheel: zoom (Shift: x only, Ctrl: y only). "
                  "Middle drag or arrow keys: pan. + / -: zoom. Double click or Home: reset. "
                  "Right click or the Menu key: export to PNG, SVG or CSV."));
  showChart(nullptr);
}

ChartView::~ChartView() = default;

void ChartView::showChart(QChart* next, const QString& emptyText) {
  QChart* old = chart();
  content_ = next != nullptr;
  if (!next) next = placeholderChart(emptyText);
  mode_ = Mode::None;
  band_->hide();
  setChart(next);
  if (old && old != next) delete old;
  zoomed_ = false;
  captureHome();
  legendHome_ = next->legend() ? next->legend()->alignment() : Qt::Alignment();
  if (content_) connect(next, &QChart::plotAreaChanged, this, [this] { adaptLayout(); });
  adaptLayout();
  emit zoomChanged();
}

void ChartView::captureHome() {
  home_.clear();
  for (QAbstractAxis* a : chart()->axes())
    if (auto* v = qobject_cast<QValueAxis*>(a))
      home_.push_back({v, v->min(), v->max(), v->tickInterval(), v->tickAnchor(), v->tickType(), v->tickCount(),
                       v->labelFormat()});
}

namespace {
QString axisLabel(const QValueAxis* axis, double v) {
  const QString f = axis->labelFormat();
  if (f.isEmpty() || !f.contains(QLatin1Char('%'))) return QString::number(v, 'g', 6);
  return QString::asprintf(f.toUtf8().constData(), v);
}
}  // namespace

void ChartView::adaptLayout() {
  if (adapting_ || !content_) return;
  adapting_ = true;
  QChart* c = chart();
  // A legend beside the plot takes ~200 px: below a chart too narrow for both.
  if (c->legend() && (legendHome_ & (Qt::AlignLeft | Qt::AlignRight))) {
    const Qt::Alignment want = c->size().width() < 600 ? Qt::AlignBottom : legendHome_;
    if (c->legend()->alignment() != want) c->legend()->setAlignment(want);
  }
  const QRectF plot = c->plotArea();
  for (const AxisHome& h : home_) {
    QValueAxis* a = h.axis;
    if (!a) continue;
    const bool horizontal = a->orientation() == Qt::Horizontal;
    const double length = horizontal ? plot.width() : plot.height();
    const double span = a->max() - a->min();
    if (!(length > 0) || !(span > 0)) continue;
    // Room per label: the widest label and a gap across, or 1.8 lines up.
    const QFontMetricsF fm(a->labelsFont());
    const double room = horizontal ? std::max(fm.horizontalAdvance(axisLabel(a, a->min())),
                                              fm.horizontalAdvance(axisLabel(a, a->max()))) + 16
                                   : fm.height() * 1.8;
    const int fit = std::max(1, static_cast<int>(std::floor(length / room)));
    if (!zoomed_) {
      const double homeIntervals = h.type == QValueAxis::TicksDynamic && h.interval > 0
                                       ? (h.max - h.min) / h.interval
                                       : static_cast<double>(std::max(1, h.count - 1));
      if (homeIntervals <= fit + 1e-9) {  // the builder's ticks fit: as built
        if (a->tickType() != h.type) a->setTickType(h.type);
        if (a->tickAnchor() != h.anchor) a->setTickAnchor(h.anchor);
        if (a->tickInterval() != h.interval) a->setTickInterval(h.interval);
        if (a->tickCount() != h.count) a->setTickCount(h.count);
        if (a->labelFormat() != h.format) a->setLabelFormat(h.format);
        continue;
      }
    }
    int decimals = 0;
    const double step = niceStep(span, zoomed_ ? std::min(8, fit) : fit, &decimals);
    const QString format = QStringLiteral("%.%1f").arg(decimals);
    if (a->tickType() != QValueAxis::TicksDynamic) a->setTickType(QValueAxis::TicksDynamic);
    if (a->tickAnchor() != 0.0) a->setTickAnchor(0.0);
    if (a->tickInterval() != step) a->setTickInterval(step);
    if (a->labelFormat() != format) a->setLabelFormat(format);
  }
  adapting_ = false;
}

void ChartView::resetZoom() {
  for (const AxisHome& h : home_) {
    if (!h.axis) continue;
    h.axis->setRange(h.min, h.max);
    h.axis->setTickType(h.type);
    h.axis->setTickAnchor(h.anchor);
    h.axis->setTickInterval(h.interval);
    h.axis->setTickCount(h.count);
    h.axis->setLabelFormat(h.format);
  }
  zoomed_ = false;
  adaptLayout();
  emit zoomChanged();
}

void ChartView::zoomAround(double factor, QPointF centre, bool x, bool y) {
  if (!content_ || !(factor > 0) || !std::isfinite(factor)) return;
  const QRectF r = chart()->plotArea();
  if (!r.contains(centre)) centre = r.center();
  QRectF z = r;
  if (x) {
    z.setLeft(centre.x() - (centre.x() - r.left()) / factor);
    z.setWidth(r.width() / factor);
  }
  if (y) {
    z.setTop(centre.y() - (centre.y() - r.top()) / factor);
    z.setHeight(r.height() / factor);
  }
  chart()->zoomIn(z);
  zoomed_ = true;
  adaptLayout();
  emit zoomChanged();
}

void ChartView::panBy(QPointF pixels) {
  if (!content_) return;
  chart()->scroll(pixels.x(), pixels.y());
  zoomed_ = true;
  adaptLayout();
  emit zoomChanged();
}

QPointF ChartView::toChart(QPoint viewportPos) const { return chart()->mapFromScene(mapToScene(viewportPos)); }

QPoint ChartView::toViewport(QPointF chartPos) const { return mapFromScene(chart()->mapToScene(chartPos)); }

QPointF ChartView::valueAt(QPointF chartPos, QAbstractSeries* series) const {
  if (!series) {
    const auto all = chart()->series();
    if (all.isEmpty()) return QPointF(qQNaN(), qQNaN());
    series = all.front();
  }
  return chart()->mapToValue(chartPos, series);
}

void ChartView::mousePressEvent(QMouseEvent* event) {
  const QPoint pos = event->position().toPoint();
  // Qt 6.4's QChartView::mousePressEvent dereferences the item under the mouse without a check:
  // a press where there is none (outside the chart) must not reach it.
  if (!itemAt(pos)) {
    event->ignore();
    return;
  }
  if (!content_) {
    QChartView::mousePressEvent(event);
    return;
  }
  setFocus(Qt::MouseFocusReason);
  const QPointF c = toChart(pos);
  if (!zoomable_) {  // bar charts: the items (bars) take the clicks
    if (event->button() == Qt::LeftButton && chart()->plotArea().contains(c)) mode_ = Mode::Pending;
    QChartView::mousePressEvent(event);
    return;
  }
  if (event->button() == Qt::LeftButton) {
    origin_ = last_ = pos;
    if (grabPress && grabPress(c)) {
      mode_ = Mode::Grab;
      emit dragged(c);
    } else if (chart()->plotArea().contains(c)) {
      mode_ = Mode::Pending;
    } else {
      QChartView::mousePressEvent(event);  // legend markers and the like
      return;
    }
    event->accept();
    return;
  }
  if (event->button() == Qt::MiddleButton && zoomable_) {
    mode_ = Mode::Pan;
    last_ = pos;
    viewport()->setCursor(Qt::ClosedHandCursor);
    event->accept();
    return;
  }
  QChartView::mousePressEvent(event);
}

void ChartView::mouseMoveEvent(QMouseEvent* event) {
  const QPoint pos = event->position().toPoint();
  switch (mode_) {
    case Mode::Pending:
      if (zoomable_ && (pos - origin_).manhattanLength() > 4) {
        mode_ = Mode::Rubber;
        band_->setGeometry(QRect(origin_, pos).normalized());
        band_->show();
      }
      break;
    case Mode::Rubber:
      band_->setGeometry(QRect(origin_, pos).normalized());
      break;
    case Mode::Grab:
      emit dragged(toChart(pos));
      break;
    case Mode::Pan: {
      const QPoint d = pos - last_;
      last_ = pos;
      panBy(QPointF(-d.x(), d.y()));
      break;
    }
    case Mode::None:
      if (content_ && event->buttons() == Qt::NoButton) emit hovered(toChart(pos), pos);
      QChartView::mouseMoveEvent(event);
      return;
  }
  event->accept();
}

void ChartView::mouseReleaseEvent(QMouseEvent* event) {
  const QPoint pos = event->position().toPoint();
  const Mode mode = mode_;
  if (!zoomable_) {
    mode_ = Mode::None;
    if (mode == Mode::Pending && event->button() == Qt::LeftButton) emit clicked(toChart(pos));
    QChartView::mouseReleaseEvent(event);
    return;
  }
  if (mode == Mode::None || (mode == Mode::Pan && event->button() != Qt::MiddleButton) ||
      (mode != Mode::Pan && event->button() != Qt::LeftButton)) {
    QChartView::mouseReleaseEvent(event);
    return;
  }
  mode_ = Mode::None;
  switch (mode) {
    case Mode::Pending:
      emit clicked(toChart(pos));
      break;
    case Mode::Rubber: {
      band_->hide();
      const QRect g = band_->geometry();
      const QRectF r = QRectF(toChart(g.topLeft()), toChart(g.bottomRight())).normalized() & chart()->plotArea();
      if (r.width() > 2 && r.height() > 2) {
        chart()->zoomIn(r);
        zoomed_ = true;
        adaptLayout();
        emit zoomChanged();
      }
      break;
    }
    case Mode::Grab:
      emit dragFinished(toChart(pos));
      break;
    case Mode::Pan:
      viewport()->unsetCursor();
      break;
    case Mode::None:
      break;
  }
  event->accept();
}

void ChartView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (content_ && zoomable_ && event->button() == Qt::LeftButton) {
    mode_ = Mode::None;
    band_->hide();
    resetZoom();
    event->accept();
    return;
  }
  QChartView::mouseDoubleClickEvent(event);
}

void ChartView::wheelEvent(QWheelEvent* event) {
  if (!content_ || !zoomable_) {
    event->ignore();
    return;
  }
  const QPoint d = event->angleDelta();
  const int steps = d.y() != 0 ? d.y() : d.x();  // Shift+wheel arrives as horizontal on some platforms
  if (steps == 0) {
    event->ignore();
    return;
  }
  const bool shift = event->modifiers() & Qt::ShiftModifier, ctrl = event->modifiers() & Qt::ControlModifier;
  zoomAround(std::pow(1.2, steps / 120.0), toChart(event->position().toPoint()), !ctrl, !shift);
  event->accept();
}

void ChartView::keyPressEvent(QKeyEvent* event) {
  if (keyHook && keyHook(event)) {
    event->accept();
    return;
  }
  if (content_ && zoomable_) {
    const QRectF r = chart()->plotArea();
    const bool plain = !(event->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier | Qt::AltModifier));
    switch (event->key()) {
      case Qt::Key_Left:
        if (plain) return panBy(QPointF(-0.1 * r.width(), 0));
        break;
      case Qt::Key_Right:
        if (plain) return panBy(QPointF(0.1 * r.width(), 0));
        break;
      case Qt::Key_Up:
        if (plain) return panBy(QPointF(0, 0.1 * r.height()));
        break;
      case Qt::Key_Down:
        if (plain) return panBy(QPointF(0, -0.1 * r.height()));
        break;
      case Qt::Key_Plus:
      case Qt::Key_Equal:
        return zoomAround(1.25, r.center());
      case Qt::Key_Minus:
        return zoomAround(0.8, r.center());
      case Qt::Key_Home:
        return resetZoom();
      case Qt::Key_Escape:
        if (mode_ == Mode::Rubber) {
          band_->hide();
          mode_ = Mode::None;
          return;
        }
        break;
      default:
        break;
    }
  }
  QChartView::keyPressEvent(event);
}

void ChartView::contextMenuEvent(QContextMenuEvent* event) {
  QMenu menu(this);
  QAction* png = menu.addAction(tr("Export chart as &PNG…"));
  QAction* svg = menu.addAction(tr("Export chart as &SVG…"));
  QAction* csv = csvExporter ? menu.addAction(tr("Export shown series as &CSV…")) : nullptr;
  png->setEnabled(content_);
  svg->setEnabled(content_);
  if (csv) csv->setEnabled(content_);
  QAction* reset = nullptr;
  if (zoomable_) {
    menu.addSeparator();
    reset = menu.addAction(tr("&Reset zoom"));
    reset->setShortcut(QKeySequence(Qt::Key_Home));
    reset->setEnabled(zoomed_);
  }
  QAction* chosen = menu.exec(event->globalPos());
  if (!chosen) return;
  if (chosen == png) exportDialog(QStringLiteral("png"));
  else if (chosen == svg) exportDialog(QStringLiteral("svg"));
  else if (chosen == csv) exportDialog(QStringLiteral("csv"));
  else if (chosen == reset) resetZoom();
}

void ChartView::leaveEvent(QEvent* event) {
  emit hoverLeft();
  QChartView::leaveEvent(event);
}

bool ChartView::exportDialog(const QString& format) {
  const QString filter = format == QLatin1String("png")   ? tr("PNG image (*.png)")
                         : format == QLatin1String("svg") ? tr("SVG drawing (*.svg)")
                                                          : tr("CSV table (*.csv)");
  QString path = QFileDialog::getSaveFileName(this, tr("Export"), exportName + QLatin1Char('.') + format, filter);
  if (path.isEmpty()) return false;
  if (!path.contains(QLatin1Char('.'))) path += QLatin1Char('.') + format;
  QString error;
  bool ok = false;
  if (format == QLatin1String("png")) ok = exportChartPng(this, path, exportSize, &error);
  else if (format == QLatin1String("svg")) ok = exportChartSvg(this, path, exportSize, &error);
  else if (csvExporter) ok = csvExporter(path, &error);
  if (!ok) QMessageBox::warning(this, tr("Export failed"), tr("Could not write %1:\n%2").arg(path, error));
  return ok;
}

}  // namespace camber::panels
