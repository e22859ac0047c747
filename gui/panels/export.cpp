// Chart export of the panels: the chart of a view rendered off screen by gui/charts/render.hpp
// (the report's renderer: the same pixels as a report figure) and written with QSaveFile.
#include <exception>

#include <QFileInfo>
#include <QtCharts/QChartView>

#include "gui/charts/render.hpp"
#include "gui/panels/panel_support.hpp"
#include "gui/panels/panels.hpp"

namespace camber::panels {

namespace {

bool checkView(QChartView* view, QSize size, QString* error) {
  if (!view || !view->chart()) return fail(error, QObject::tr("no chart view"));
  if (isPlaceholder(view->chart())) return fail(error, QObject::tr("the view shows no chart"));
  if (size.width() <= 0 || size.height() <= 0 || size.width() > 20000 || size.height() > 20000)
    return fail(error, QObject::tr("invalid size %1 x %2 px").arg(size.width()).arg(size.height()));
  return true;
}

}  // namespace

bool exportChartPng(QChartView* view, const QString& path, QSize size, QString* error) {
  if (!checkView(view, size, error)) return false;
  QByteArray bytes;
  try {
    bytes = charts::encodePng(charts::renderChartImage(*view->chart(), size));
  } catch (const std::exception& e) {
    return fail(error, QString::fromUtf8(e.what()));
  }
  view->update();
  return writeAtomically(path, bytes, error);
}

bool exportChartSvg(QChartView* view, const QString& path, QSize size, QString* error) {
  if (!checkView(view, size, error)) return false;
  QByteArray bytes;
  try {
    QString title = view->chart()->title();
    if (title.isEmpty()) title = QFileInfo(path).completeBaseName();
    bytes = charts::renderChartSvg(*view->chart(), size, title);
  } catch (const std::exception& e) {
    return fail(error, QString::fromUtf8(e.what()));
  }
  view->update();
  return writeAtomically(path, bytes, error);
}

}  // namespace camber::panels
