// The shared look of the charts (see style.hpp): palette, fonts, axis ranges, series factories.
#include "gui/charts/style.hpp"

#include <algorithm>
#include <cmath>

#include <QFont>
#include <QImage>
#include <QPainter>
#include <QPen>
#include <QtCharts/QLegend>
#include <QtCharts/QLegendMarker>

namespace camber::charts {

namespace {
QFont font(int pixels, bool bold = false) {
  QFont f;
  f.setPixelSize(pixels);
  f.setBold(bold);
  return f;
}
const QColor kText(0x30, 0x30, 0x30);
}  // namespace

namespace palette {
QRgb optimum(size_t k) {
  static const QRgb c[] = {0xff2ca02c, 0xff8c564b, 0xffe377c2, 0xffbcbd22, 0xff17becf};
  return c[k % (sizeof c / sizeof c[0])];
}
QRgb series(size_t i) {
  static const QRgb c[] = {0xff1f77b4, 0xffff7f0e, 0xff2ca02c, 0xffd62728, 0xff9467bd,
                           0xff8c564b, 0xffe377c2, 0xff7f7f7f, 0xffbcbd22, 0xff17becf};
  return c[i % (sizeof c / sizeof c[0])];
}
}  // namespace palette

QString qs(const std::string& s) { return QString::fromStdString(s); }

void applyStyle(QChart* chart, const std::string& title, Qt::Alignment legendAlign) {
  chart->setTheme(QChart::ChartThemeLight);
  chart->setAnimationOptions(QChart::NoAnimation);
  chart->setBackgroundBrush(Qt::white);
  chart->setBackgroundRoundness(0);
  chart->setDropShadowEnabled(false);
  chart->setMargins(QMargins(8, 8, 8, 8));
  chart->setTitle(qs(title));
  chart->setTitleFont(font(19, true));
  chart->setTitleBrush(kText);
  QLegend* legend = chart->legend();
  legend->setFont(font(14));
  legend->setLabelColor(kText);
  legend->setAlignment(legendAlign);
  legend->setMarkerShape(QLegend::MarkerShapeFromSeries);
}

void styleAxis(QAbstractAxis* axis, const std::string& title) {
  axis->setTitleText(qs(title));
  axis->setTitleFont(font(15, true));
  axis->setTitleBrush(kText);
  axis->setLabelsFont(font(13));
  axis->setLabelsColor(kText);
}

QValueAxis* valueAxis(const std::string& title) {
  auto* axis = new QValueAxis;
  styleAxis(axis, title);
  return axis;
}

double niceStep(double span, int intervals, int* decimals) {
  if (!(span > 0) || !std::isfinite(span)) span = 1;
  // 1, 2, 2.5 or 5 times a power of ten, for at most `intervals` intervals.
  const double raw = span / std::max(1, intervals);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double mult = 10;
  for (double m : {1.0, 2.0, 2.5, 5.0})
    if (m * mag >= raw * (1 - 1e-9)) {
      mult = m;
      break;
    }
  const double step = mult * mag;
  if (decimals) {  // enough for the step (2.5e-k needs one more than 1e-k, 2e-k or 5e-k)
    int d = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
    if (mult == 2.5 && mag < 10) ++d;
    *decimals = d;
  }
  return step;
}

void setNiceRange(QValueAxis* axis, double lo, double hi, int intervals) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    lo = 0;
    hi = 1;
  }
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
    const double d = lo == 0 ? 0.5 : 0.1 * std::abs(lo);
    lo -= d;
    hi += d;
  }
  int decimals = 0;
  const double step = niceStep(hi - lo, intervals, &decimals);
  const double a = std::floor(lo / step + 1e-9) * step, b = std::ceil(hi / step - 1e-9) * step;
  axis->setRange(a, b);
  axis->setTickType(QValueAxis::TicksDynamic);
  axis->setTickAnchor(0.0);
  axis->setTickInterval(step);
  axis->setLabelFormat(QString("%.%1f").arg(decimals));
}

void setPaddedRange(QValueAxis* axis, double lo, double hi, double pad, int intervals) {
  const double span = std::isfinite(hi - lo) ? hi - lo : 0;
  setNiceRange(axis, lo - pad * span, hi + pad * span, intervals);
}

QScatterSeries* scatterSeries(const std::string& name, QRgb colour, QScatterSeries::MarkerShape shape,
                              double size, QRgb outline) {
  auto* s = new QScatterSeries;
  s->setName(qs(name));
  s->setMarkerShape(shape);
  s->setMarkerSize(size);
  s->setColor(QColor::fromRgba(colour));
  s->setBorderColor(outline ? QColor::fromRgba(outline) : QColor::fromRgba(colour));
  QPen pen = s->pen();
  pen.setWidthF(outline ? 1.5 : 1.0);
  pen.setColor(outline ? QColor::fromRgba(outline) : QColor::fromRgba(colour));
  s->setPen(pen);
  return s;
}

QScatterSeries* ringSeries(const std::string& name, QRgb colour, double size, double width) {
  auto* s = new QScatterSeries;
  s->setName(qs(name));
  s->setMarkerShape(QScatterSeries::MarkerShapeCircle);
  s->setMarkerSize(size);
  s->setBrush(Qt::NoBrush);
  s->setPen(QPen(QColor::fromRgba(colour), width));
  return s;
}

QScatterSeries* crossSeries(const std::string& name, QRgb colour, double size) {
  // Qt Charts has no cross marker: the marker is an image (an <image> in SVG output).
  const int px = static_cast<int>(std::ceil(size));
  QImage img(px, px, QImage::Format_ARGB32_Premultiplied);
  img.fill(Qt::transparent);
  {
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    p.setPen(QPen(QColor::fromRgba(colour), std::max(2.0, size / 5.0), Qt::SolidLine, Qt::FlatCap));
    const double a = 1.5, b = px - 1.5;
    p.drawLine(QPointF(a, a), QPointF(b, b));
    p.drawLine(QPointF(a, b), QPointF(b, a));
  }
  auto* s = new QScatterSeries;
  s->setName(qs(name));
  s->setMarkerSize(size);
  s->setColor(QColor::fromRgba(colour));  // the legend's marker
  s->setBorderColor(QColor::fromRgba(colour));
  s->setLightMarker(img);
  return s;
}

QLineSeries* lineSeries(const std::string& name, QRgb colour, double width, Qt::PenStyle style, bool points) {
  auto* s = new QLineSeries;
  s->setName(qs(name));
  QPen pen(QColor::fromRgba(colour), width, style, Qt::RoundCap, Qt::RoundJoin);
  s->setPen(pen);
  s->setColor(QColor::fromRgba(colour));
  s->setPointsVisible(points);
  // A line series draws its points with the marker size as radius (Qt 6.4), not as diameter.
  if (points) s->setMarkerSize(std::max(3.0, 1.6 * width));
  return s;
}

void addSeries(QChart* chart, QAbstractSeries* series, QAbstractAxis* x, QAbstractAxis* y) {
  chart->addSeries(series);
  series->attachAxis(x);
  series->attachAxis(y);
}

void hideFromLegend(QChart* chart, QAbstractSeries* series) {
  for (QLegendMarker* m : chart->legend()->markers(series)) m->setVisible(false);
}

QList<QPointF> finitePoints(const std::vector<double>& t, const std::vector<double>& v, double& tlo, double& thi,
                            double& lo, double& hi) {
  QList<QPointF> pts;
  pts.reserve(static_cast<qsizetype>(t.size()));
  for (size_t i = 0; i < t.size() && i < v.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(v[i])) continue;
    pts.append(QPointF(t[i], v[i]));
    tlo = std::min(tlo, t[i]);
    thi = std::max(thi, t[i]);
    lo = std::min(lo, v[i]);
    hi = std::max(hi, v[i]);
  }
  return pts;
}

void attachTimeAxes(QChart* chart, const std::vector<QLineSeries*>& lines, const std::string& ylabel, double tlo, double thi,
                    double lo, double hi) {
  auto* ax = valueAxis("t  [s]");
  auto* ay = valueAxis(ylabel);
  setNiceRange(ax, tlo, thi, 10);
  setPaddedRange(ay, lo, hi, 0.05);
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);
  for (QLineSeries* s : lines) addSeries(chart, s, ax, ay);
}

}  // namespace camber::charts
