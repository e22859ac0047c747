// Off-screen rendering of a chart in a scene of its own (see render.hpp for the QChartView pitfall).
#include "gui/charts/render.hpp"

#include <functional>
#include <stdexcept>

#include <QBuffer>
#include <QCoreApplication>
#include <QGraphicsLayout>
#include <QGraphicsScene>
#include <QPainter>
#include <QSvgGenerator>

namespace camber::charts {

namespace {

// Lays the chart out at `size` in a private scene, calls `draw` with that scene, and puts the
// chart back where it was.
void withChartInScene(QChart& chart, QSize size, const std::function<void(QGraphicsScene&)>& draw) {
  if (!QCoreApplication::instance())
    throw std::runtime_error("rendering a chart needs a QApplication (camber::report::HeadlessQt)");
  if (size.width() <= 0 || size.height() <= 0) throw std::invalid_argument("chart size must be positive");
  QGraphicsScene* previous = chart.scene();
  const QSizeF previousSize = chart.size();
  const QPointF previousPos = chart.pos();
  if (previous) previous->removeItem(&chart);
  QGraphicsScene scene;
  scene.setSceneRect(0, 0, size.width(), size.height());
  scene.setBackgroundBrush(Qt::white);
  scene.addItem(&chart);
  chart.setPos(0, 0);
  chart.resize(size);
  // The chart lays out its plot area, axes and legend in its layout; run it now instead of on
  // the next event-loop turn (that deferred layout is what leaves a view's image blank).
  // Only posted layout requests are delivered: no user input is processed in the middle of a render.
  if (QGraphicsLayout* layout = chart.layout()) layout->activate();
  QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
  try {
    draw(scene);
  } catch (...) {
    scene.removeItem(&chart);
    throw;
  }
  scene.removeItem(&chart);
  if (previous) {
    previous->addItem(&chart);
    chart.setPos(previousPos);
    chart.resize(previousSize);
  }
}

}  // namespace

QImage renderChartImage(QChart& chart, QSize size) {
  QImage image(size, QImage::Format_ARGB32);
  image.fill(Qt::white);
  withChartInScene(chart, size, [&](QGraphicsScene& scene) {
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing);
    p.setRenderHint(QPainter::TextAntialiasing);
    const QRectF r(0, 0, size.width(), size.height());
    scene.render(&p, r, r);
  });
  return image;
}

QByteArray renderChartSvg(QChart& chart, QSize size, const QString& title) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  withChartInScene(chart, size, [&](QGraphicsScene& scene) {
    QSvgGenerator gen;
    gen.setOutputDevice(&buffer);
    gen.setSize(size);
    gen.setViewBox(QRect(QPoint(0, 0), size));
    gen.setResolution(96);  // the SVG's width and height (in mm) are then `size` CSS pixels
    gen.setTitle(title);
    gen.setDescription(QStringLiteral("Camber report figure"));
    QPainter p(&gen);
    p.setRenderHint(QPainter::Antialiasing);
    const QRectF r(0, 0, size.width(), size.height());
    p.fillRect(r, Qt::white);
    scene.render(&p, r, r);
  });
  return bytes;
}

QByteArray encodePng(const QImage& image) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) throw std::runtime_error("PNG encoding failed");
  return bytes;
}

}  // namespace camber::charts
