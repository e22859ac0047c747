#pragma once
// The look shared by every Camber chart: the colour of each kind of point (feasible blue,
// infeasible red, failed grey, initial design black, ...), fonts sized for a 1000 x 700 px figure
// read at 100 % zoom, and small factories for the series and axes the builders combine.
// The colours are public so that tests (and the GUI's legends) can look for them. Pure black is
// reserved for the initial design, and the greys are tinted, so that neither is confused with the
// (neutral, dark grey 0x303030) antialiased text.
#include <string>
#include <vector>

#include <QColor>
#include <QString>
#include <QtCharts/QChart>
#include <QtCharts/QLineSeries>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>

namespace camber::charts {

namespace palette {
constexpr QRgb feasible = 0xff1f77b4;      // blue: feasible design points
constexpr QRgb infeasible = 0xffd62728;    // red: a constraint g > 0
constexpr QRgb failed = 0xff878c99;        // (cool) grey crosses: the evaluation failed
constexpr QRgb initial = 0xff000000;       // black: the initial design b0 (star, or line)
constexpr QRgb nondominated = 0xffff7f0e;  // orange rings: the sweep's non-dominated set
constexpr QRgb pareto = 0xff9467bd;        // purple: a Pareto front (line with markers)
constexpr QRgb bar = 0xff1f77b4;           // ranking bars
constexpr QRgb start = 0xff4a5a6a;         // slate: multistart start points and their joins
constexpr QRgb outline = 0xff404040;       // outline of the optimum and cluster markers
constexpr QRgb gamma = 0xffb8c4d6;         // light slate band under the objectives: minimax bound γ
// The optimum of the k-th optimize study (green first), and of the k-th multistart cluster.
QRgb optimum(size_t k);
// Colour of the i-th line of a chart with several lines of the same kind (tab10 order).
QRgb series(size_t i);
}  // namespace palette

QString qs(const std::string& s);

// Fonts, white background, square corners, legend at `legendAlign`, title.
void applyStyle(QChart* chart, const std::string& title, Qt::Alignment legendAlign = Qt::AlignBottom);
// An axis with the report's fonts and `title` (name and unit).
QValueAxis* valueAxis(const std::string& title);
void styleAxis(QAbstractAxis* axis, const std::string& title);
// Sets the axis to [lo, hi] extended to multiples of a round step (1, 2, 2.5 or 5 x 10^k) giving
// at most `intervals` intervals, ticks at those multiples, labels with the decimals the step needs.
// A degenerate span becomes +-0.5 or +-10 % around the value.
void setNiceRange(QValueAxis* axis, double lo, double hi, int intervals = 8);
// A tick step of 1, 2, 2.5 or 5 times a power of ten giving at most `intervals` intervals over
// `span`, and the decimals its labels need.
double niceStep(double span, int intervals, int* decimals = nullptr);
// The same after widening [lo, hi] by `pad` of its span on each side.
void setPaddedRange(QValueAxis* axis, double lo, double hi, double pad = 0.05, int intervals = 8);

// Series factories. Scatter marker sizes are in pixels.
QScatterSeries* scatterSeries(const std::string& name, QRgb colour, QScatterSeries::MarkerShape shape,
                              double size, QRgb outline = 0);
// Hollow circles (rings) of the given colour, drawn around other markers.
QScatterSeries* ringSeries(const std::string& name, QRgb colour, double size, double width = 2.5);
// Crosses (×), for failed points.
QScatterSeries* crossSeries(const std::string& name, QRgb colour, double size);
QLineSeries* lineSeries(const std::string& name, QRgb colour, double width = 2.0,
                        Qt::PenStyle style = Qt::SolidLine, bool points = false);

// Adds `series` to the chart and attaches it to the chart's x and y axes.
void addSeries(QChart* chart, QAbstractSeries* series, QAbstractAxis* x, QAbstractAxis* y);
// Hides the legend entry of a series (e.g. the 2nd..nth join line of a multistart).
void hideFromLegend(QChart* chart, QAbstractSeries* series);
// Time axes (t [s], 10 intervals; y padded by 5 %) attached to the chart with every line on them.
void attachTimeAxes(QChart* chart, const std::vector<QLineSeries*>& lines, const std::string& ylabel, double tlo, double thi,
                    double lo, double hi);
// The finite (t, v) pairs as points, widening [tlo, thi] and [lo, hi] to hold them.
QList<QPointF> finitePoints(const std::vector<double>& t, const std::vector<double>& v, double& tlo, double& thi,
                            double& lo, double& hi);

}  // namespace camber::charts
