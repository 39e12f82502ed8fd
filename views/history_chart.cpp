#include "views/history_chart.h"

#include "views/save_file.h"

#include <QLegendMarker>
#include <QLineSeries>
#include <QMouseEvent>
#include <QScatterSeries>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace amesh::views {

HistoryChart::HistoryChart(QWidget* parent) : QChartView(parent) {
  auto* c = new QChart;
  c->setTitle("Refinement history");
  c->legend()->setAlignment(Qt::AlignBottom);
  c->setMargins(QMargins(4, 4, 4, 4));
  worst_line_ = new QLineSeries;
  worst_line_->setName("worst");
  worst_line_->setColor(QColor(200, 40, 40));
  worst_points_ = new QScatterSeries;
  worst_points_->setMarkerSize(7);
  worst_points_->setColor(QColor(200, 40, 40));
  worst_points_->setBorderColor(QColor(200, 40, 40));
  missing_line_ = new QLineSeries;
  missing_line_->setName("cells missing the target");
  missing_line_->setColor(QColor(40, 90, 200));
  marker_ = new QLineSeries;
  marker_->setName("shown");
  QPen pen(QColor(90, 90, 90));
  pen.setStyle(Qt::DashLine);
  marker_->setPen(pen);
  threshold_line_ = new QLineSeries;
  threshold_line_->setName("target");
  QPen target_pen(QColor(200, 40, 40));
  target_pen.setStyle(Qt::DotLine);
  threshold_line_->setPen(target_pen);
  for (QAbstractSeries* s :
       std::initializer_list<QAbstractSeries*>{worst_line_, worst_points_, missing_line_, marker_, threshold_line_})
    c->addSeries(s);
  x_ = new QValueAxis;
  x_->setTitleText("iteration");
  x_->setLabelFormat("%d");
  // Ticks at whole iterations (a fixed count of ticks put them between iterations).
  x_->setTickType(QValueAxis::TicksDynamic);
  x_->setTickAnchor(0);
  y_worst_ = new QValueAxis;
  y_worst_->setTitleText("worst");
  y_missing_ = new QValueAxis;
  y_missing_->setTitleText("missing");
  y_missing_->setLabelFormat("%d");
  c->addAxis(x_, Qt::AlignBottom);
  c->addAxis(y_worst_, Qt::AlignLeft);
  c->addAxis(y_missing_, Qt::AlignRight);
  for (QAbstractSeries* s :
       std::initializer_list<QAbstractSeries*>{worst_line_, worst_points_, marker_, threshold_line_}) {
    s->attachAxis(x_);
    s->attachAxis(y_worst_);
  }
  missing_line_->attachAxis(x_);
  missing_line_->attachAxis(y_missing_);
  // The scatter points share the line's legend entry.
  c->legend()->markers(worst_points_).front()->setVisible(false);
  setChart(c);
  setRenderHint(QPainter::Antialiasing);
  setMinimumHeight(200);
  set_history("quality", {}, {});
}

void HistoryChart::set_history(const QString& measure, const std::vector<double>& worst,
                               const std::vector<double>& missing, double threshold, double floor, double ceiling) {
  worst_ = worst;
  missing_ = missing;
  threshold_ = threshold;
  y_worst_->setTitleText(measure);
  QList<QPointF> w, m;
  double lo = HUGE_VAL, hi = -HUGE_VAL, top = 0;
  for (std::size_t k = 0; k < worst.size(); ++k) {
    if (std::isfinite(worst[k])) {
      w.append(QPointF(static_cast<double>(k), worst[k]));
      lo = std::min(lo, worst[k]);
      hi = std::max(hi, worst[k]);
    }
  }
  for (std::size_t k = 0; k < missing.size(); ++k) {
    m.append(QPointF(static_cast<double>(k), missing[k]));
    top = std::max(top, missing[k]);
  }
  worst_line_->replace(w);
  worst_points_->replace(w);
  missing_line_->replace(m);
  const int n = std::max<int>(1, static_cast<int>(worst.size()) - 1);
  x_->setRange(0, n);
  x_->setTickInterval(std::max(1, (n + 9) / 10));
  if (std::isfinite(threshold) && lo <= hi) {
    lo = std::min(lo, threshold);
    hi = std::max(hi, threshold);
  }
  if (!(lo <= hi)) {
    lo = std::isfinite(floor) ? floor : 0;
    hi = std::isfinite(ceiling) ? ceiling : lo + 1;
  }
  // (One value alone: a margin of its own size, not a span of 1e-6 with ten ticks in it.)
  const double pad = hi > lo ? 0.08 * (hi - lo) : std::max(1e-3, 0.1 * std::abs(hi));
  y_worst_->setRange(std::max(floor, lo - pad), std::min(ceiling, hi + pad));
  y_worst_->applyNiceNumbers();
  if (y_worst_->min() < floor || y_worst_->max() > ceiling)
    y_worst_->setRange(std::max(floor, y_worst_->min()), std::min(ceiling, y_worst_->max()));
  QList<QPointF> line;
  if (std::isfinite(threshold)) line = {QPointF(0, threshold), QPointF(n, threshold)};
  threshold_line_->replace(line);
  threshold_line_->setVisible(!line.isEmpty());
  y_missing_->setRange(0, std::max(5.0, std::ceil(top * 1.05)));
  y_missing_->setTickCount(6);
  if (marked_ >= static_cast<int>(worst.size())) marked_ = -1;
  update_marker();
}

std::pair<double, double> HistoryChart::worst_range() const { return {y_worst_->min(), y_worst_->max()}; }

void HistoryChart::set_marked(int iteration) {
  marked_ = iteration >= 0 && iteration < static_cast<int>(worst_.size()) ? iteration : -1;
  update_marker();
}

void HistoryChart::update_marker() {
  QList<QPointF> points;
  if (marked_ >= 0) {
    points.append(QPointF(marked_, y_worst_->min()));
    points.append(QPointF(marked_, y_worst_->max()));
  }
  marker_->replace(points);
}

int HistoryChart::iteration_at(const QPointF& position) const {
  if (worst_.empty()) return -1;
  const QPointF scene = mapToScene(position.toPoint());
  const QPointF value = chart()->mapToValue(chart()->mapFromScene(scene), worst_line_);
  const int k = static_cast<int>(std::lround(value.x()));
  return std::clamp(k, 0, static_cast<int>(worst_.size()) - 1);
}

void HistoryChart::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton && chart()->plotArea().contains(mapToScene(event->pos()))) {
    const int k = iteration_at(event->position());
    if (k >= 0) {
      set_marked(k);
      emit iteration_clicked(k);
      return;
    }
  }
  QChartView::mousePressEvent(event);
}

void HistoryChart::save_png(const QString& path) { views::save_png(path, grab().toImage()); }

}  // namespace amesh::views
