#include "views/rate_chart.h"

#include <QLegendMarker>
#include <QLocale>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QMouseEvent>
#include <QScatterSeries>
#include <QValueAxis>

#include <algorithm>
#include <cmath>
#include <limits>

namespace amesh::views {

RateChart::RateChart(QWidget* parent) : QChartView(parent) {
  auto* c = new QChart;
  c->setTitle("Rate-distortion");
  c->legend()->setAlignment(Qt::AlignBottom);
  c->setMargins(QMargins(4, 4, 4, 4));
  auto line = [&](const QString& name, QColor colour) {
    auto* s = new QLineSeries;
    s->setName(name);
    s->setColor(colour);
    return s;
  };
  auto points = [&](QColor colour, double size) {
    auto* s = new QScatterSeries;
    s->setMarkerSize(size);
    s->setColor(colour);
    s->setBorderColor(colour);
    return s;
  };
  threshold_line_ = line("threshold (thesis)", QColor(40, 90, 200));
  threshold_points_ = points(QColor(40, 90, 200), 7);
  error_line_ = line("error-driven", QColor(200, 60, 30));
  error_points_ = points(QColor(200, 60, 30), 7);
  current_ = points(QColor(20, 20, 20), 13);
  current_->setMarkerShape(QScatterSeries::MarkerShapeRectangle);
  current_->setColor(Qt::transparent);
  current_->setPen(QPen(QColor(20, 20, 20), 2));
  current_->setName("current setting");
  x_ = new QLogValueAxis;
  x_->setTitleText("vertices");
  x_->setBase(10);
  x_->setLabelFormat("%g");
  x_->setMinorTickCount(8);
  y_ = new QValueAxis;
  y_->setTitleText("PSNR (dB)");
  c->addAxis(x_, Qt::AlignBottom);
  c->addAxis(y_, Qt::AlignLeft);
  for (QAbstractSeries* s : std::initializer_list<QAbstractSeries*>{threshold_line_, threshold_points_, error_line_,
                                                                    error_points_, current_}) {
    c->addSeries(s);
    s->attachAxis(x_);
    s->attachAxis(y_);
  }
  c->legend()->markers(threshold_points_).front()->setVisible(false);
  c->legend()->markers(error_points_).front()->setVisible(false);
  setChart(c);
  setRenderHint(QPainter::Antialiasing);
  setMinimumHeight(220);
  update_ranges();
}

QString RateChart::current_label() const { return current_->name(); }

double RateChart::shown_psnr(double psnr) const { return std::isfinite(psnr) ? psnr : top_; }

void RateChart::set_curves(const std::vector<RatePoint>& threshold, const std::vector<RatePoint>& error) {
  threshold_ = threshold;
  error_ = error;
  update_ranges();
}

void RateChart::set_current(double vertices, double psnr_db) {
  current_vertices_ = vertices;
  current_psnr_ = psnr_db;
  // The numbers in the legend: the mark's height is read against the axis, and next to a curve
  // point (of other parameters: curves are kept until recomputed) it is easily misread.
  const QLocale en(QLocale::English);
  current_->setName(vertices > 0 ? QStringLiteral("current setting: %1 vertices, %2")
                                       .arg(en.toString(static_cast<qlonglong>(std::llround(vertices))),
                                            std::isfinite(psnr_db) ? QString::number(psnr_db, 'f', 2) + " dB"
                                                                   : QStringLiteral("exact"))
                                 : QStringLiteral("current setting"));
  update_ranges();
}

void RateChart::update_ranges() {
  double lo = std::numeric_limits<double>::infinity(), hi = 0, plo = std::numeric_limits<double>::infinity(), phi = 0;
  auto extend = [&](double v, double p) {
    if (!(v > 0)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    if (std::isfinite(p)) {
      plo = std::min(plo, p);
      phi = std::max(phi, p);
    }
  };
  for (const auto* curve : {&threshold_, &error_})
    for (const RatePoint& p : *curve) extend(p.vertices, p.psnr_db);
  if (current_vertices_ > 0) extend(current_vertices_, current_psnr_);
  if (!(lo <= hi)) {
    lo = 100;
    hi = 100000;
  }
  if (!(plo <= phi)) {
    plo = 20;
    phi = 50;
  }
  top_ = std::ceil(phi + 0.1 * std::max(5.0, phi - plo));  // exact meshes are drawn here
  x_->setRange(std::pow(10.0, std::floor(std::log10(lo))), std::pow(10.0, std::ceil(std::log10(hi * 1.0001))));
  y_->setRange(std::floor(plo - 2), top_ + 1);
  auto fill = [&](const std::vector<RatePoint>& curve, QLineSeries* l, QScatterSeries* s) {
    QList<QPointF> pts;
    for (const RatePoint& p : curve)
      if (p.vertices > 0) pts.append(QPointF(p.vertices, shown_psnr(p.psnr_db)));
    l->replace(pts);
    s->replace(pts);
  };
  fill(threshold_, threshold_line_, threshold_points_);
  fill(error_, error_line_, error_points_);
  QList<QPointF> cur;
  if (current_vertices_ > 0) cur.append(QPointF(current_vertices_, shown_psnr(current_psnr_)));
  current_->replace(cur);
}

QPoint RateChart::position_of(int series, int index) const {
  const auto& c = curve(series);
  if (index < 0 || index >= static_cast<int>(c.size())) return {};
  const RatePoint& p = c[static_cast<std::size_t>(index)];
  const QPointF in_chart =
      chart()->mapToPosition(QPointF(p.vertices, shown_psnr(p.psnr_db)), series == 0 ? threshold_line_ : error_line_);
  return mapFromScene(chart()->mapToScene(in_chart));
}

std::pair<int, int> RateChart::point_at(const QPointF& position) const {
  std::pair<int, int> best{-1, -1};
  double nearest = 20.0 * 20.0;  // within 20 pixels
  for (int series = 0; series < 2; ++series)
    for (int i = 0; i < static_cast<int>(curve(series).size()); ++i) {
      const QPointF d = QPointF(position_of(series, i)) - position;
      const double d2 = d.x() * d.x() + d.y() * d.y();
      if (d2 < nearest) {
        nearest = d2;
        best = {series, i};
      }
    }
  return best;
}

void RateChart::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    const auto [series, index] = point_at(event->position());
    if (series >= 0) {
      emit point_clicked(series, index);
      return;
    }
  }
  QChartView::mousePressEvent(event);
}

}  // namespace amesh::views
