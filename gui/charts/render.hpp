#pragma once
// Off-screen rendering of a QChart to PNG (QImage) and SVG (QSvgGenerator), in memory.
//
// Pitfall on Qt 6.4 with the offscreen platform: a QChartView rendered before it is shown is not
// laid out, and the image is a blank page with a thumbnail-sized chart in its middle. These
// functions therefore never go through a view: they put the chart in a QGraphicsScene of their
// own, resize the chart to the requested size there, let its layout run, and render the scene.
// A chart that already sits in a scene (shown in a QChartView) is borrowed and given back, with
// its size, afterwards. Needs a QApplication (see gui/report/report.hpp, HeadlessQt).
#include <QByteArray>
#include <QImage>
#include <QSize>
#include <QString>
#include <QtCharts/QChart>

namespace camber::charts {

// The chart drawn at `size` pixels on a white background (ARGB32, antialiased).
QImage renderChartImage(QChart& chart, QSize size);
// The chart as an SVG document of `size` pixels (view box 0 0 w h) with the given title.
QByteArray renderChartSvg(QChart& chart, QSize size, const QString& title);
// PNG bytes of renderChartImage.
QByteArray encodePng(const QImage& image);

}  // namespace camber::charts
