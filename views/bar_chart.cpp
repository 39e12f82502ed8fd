#include "views/bar_chart.h"

#include "core/errors.h"
#include "views/palette.h"
#include "views/save_file.h"

#include <QBuffer>

#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QChart>
#include <QFile>
#include <QLegend>
#include <QMouseEvent>
#include <QPainter>
#include <QStackedBarSeries>
#include <QSvgGenerator>
#include <QTextStream>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace amesh::views {

BarChart::BarChart(QWidget* parent) : QChartView(parent) {
  setRenderHint(QPainter::Antialiasing);
  setMinimumHeight(160);
  chart()->setMargins(QMargins(4, 4, 4, 4));
  chart()->legend()->setVisible(false);
  chart()->setAnimationOptions(QChart::NoAnimation);
  band_ = new QRubberBand(QRubberBand::Rectangle, this);
}

void BarChart::set_data(const QString& title, const QStringList& categories, const std::vector<BarSeriesData>& series,
                        const std::vector<QColor>& category_colours) {
  title_ = title;
  categories_ = categories;
  data_ = series;
  sets_.clear();
  selected_.clear();
  QChart* c = chart();
  c->removeAllSeries();
  for (QAbstractAxis* axis : c->axes()) {
    c->removeAxis(axis);
    delete axis;
  }
  c->setTitle(title);
  c->legend()->setVisible(false);
  // Nothing to show: no axes (an empty category axis would show made-up labels).
  if (categories.isEmpty() || series.empty()) return;
  per_category_ = series.size() == 1 && static_cast<int>(category_colours.size()) == categories.size();
  QAbstractBarSeries* bars = nullptr;
  double peak = 0;
  if (per_category_) {
    // One stacked set per category, each non-zero at its own category only: a colour per bar.
    auto* stacked = new QStackedBarSeries;
    for (int k = 0; k < categories.size(); ++k) {
      auto* set = new QBarSet(categories[k]);
      for (int j = 0; j < categories.size(); ++j)
        *set << (j == k ? series[0].values[static_cast<std::size_t>(k)] : 0.0);
      set->setColor(category_colours[static_cast<std::size_t>(k)]);
      set->setBorderColor(category_colours[static_cast<std::size_t>(k)].darker(130));
      set->setSelectedColor(QColor::fromRgbF(kHighlightColour[0], kHighlightColour[1], kHighlightColour[2]));
      stacked->append(set);
      sets_.push_back(set);
      peak = std::max(peak, series[0].values[static_cast<std::size_t>(k)]);
    }
    bars = stacked;
  } else {
    auto* grouped = new QBarSeries;
    for (const BarSeriesData& s : series) {
      auto* set = new QBarSet(s.name);
      for (const double v : s.values) {
        *set << v;
        peak = std::max(peak, v);
      }
      set->setColor(s.colour);
      set->setBorderColor(s.colour.darker(130));
      set->setSelectedColor(QColor::fromRgbF(kHighlightColour[0], kHighlightColour[1], kHighlightColour[2]));
      grouped->append(set);
      sets_.push_back(set);
    }
    grouped->setBarWidth(series.size() > 1 ? 0.9 : 0.95);
    bars = grouped;
    c->legend()->setVisible(series.size() > 1);
    c->legend()->setAlignment(Qt::AlignRight);
  }
  c->addSeries(bars);
  auto* x = new QBarCategoryAxis;
  x->append(categories);
  QFont small = x->labelsFont();
  small.setPointSizeF(std::max(6.0, small.pointSizeF() - 2));
  x->setLabelsFont(small);
  if (categories.size() > 12) x->setLabelsAngle(-60);
  c->addAxis(x, Qt::AlignBottom);
  bars->attachAxis(x);
  auto* y = new QValueAxis;
  y->setRange(0, peak > 0 ? peak * 1.08 : 1.0);
  bool whole = true;
  for (const BarSeriesData& s : series)
    for (const double v : s.values) whole = whole && v == std::floor(v);
  y->setLabelFormat(whole ? "%.0f" : "%.1f");
  y->setLabelsFont(small);
  c->addAxis(y, Qt::AlignLeft);
  bars->attachAxis(y);
}

void BarChart::set_selected(const std::set<int>& bars) {
  selected_ = bars;
  apply_selection();
}

void BarChart::apply_selection() {
  for (std::size_t s = 0; s < sets_.size(); ++s) {
    QBarSet* set = sets_[s];
    for (int k = 0; k < categories_.size(); ++k)
      set->setBarSelected(k, selected_.count(k) > 0 && (!per_category_ || static_cast<int>(s) == k));
  }
}

int BarChart::category_at(const QPointF& position) const {
  if (categories_.isEmpty() || sets_.empty()) return -1;
  const QRectF area = chart()->plotArea();
  const QPointF scene = mapToScene(position.toPoint());
  const QPointF in_chart = chart()->mapFromScene(scene);
  if (!area.contains(QPointF(in_chart.x(), area.center().y()))) return -1;
  const double fraction = (in_chart.x() - area.left()) / area.width();
  return std::clamp(static_cast<int>(std::floor(fraction * categories_.size())), 0,
                    static_cast<int>(categories_.size()) - 1);
}

void BarChart::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return QChartView::mousePressEvent(event);
  press_ = event->position().toPoint();
  press_category_ = category_at(event->position());
  dragging_ = false;
  band_->setGeometry(QRect(press_, QSize()));
  event->accept();
}

void BarChart::mouseMoveEvent(QMouseEvent* event) {
  if (!(event->buttons() & Qt::LeftButton) || press_category_ < 0) return QChartView::mouseMoveEvent(event);
  if ((event->position().toPoint() - press_).manhattanLength() > 4) dragging_ = true;
  if (dragging_) {
    const QRectF area = chart()->plotArea();
    const QPoint top = mapFromScene(chart()->mapToScene(area.topLeft()));
    const QPoint bottom = mapFromScene(chart()->mapToScene(area.bottomLeft()));
    band_->setGeometry(QRect(QPoint(std::min(press_.x(), event->position().toPoint().x()), top.y()),
                             QPoint(std::max(press_.x(), event->position().toPoint().x()), bottom.y())));
    band_->show();
  }
  event->accept();
}

void BarChart::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton || press_category_ < 0) return QChartView::mouseReleaseEvent(event);
  band_->hide();
  int release = category_at(event->position());
  if (release < 0) release = event->position().x() < press_.x() ? 0 : static_cast<int>(categories_.size()) - 1;
  if (dragging_ && release != press_category_) {
    emit range_selected(std::min(press_category_, release), std::max(press_category_, release));
  } else {
    emit bar_clicked(press_category_);
  }
  press_category_ = -1;
  event->accept();
}

QString BarChart::csv() const {
  QString out;
  QTextStream s(&out);
  const bool histogram = static_cast<int>(edges_.size()) == categories_.size() + 1;
  s << (histogram ? "lower,upper" : "category");
  for (const BarSeriesData& d : data_) s << ',' << (d.name.isEmpty() ? QStringLiteral("count") : d.name);
  s << '\n';
  for (int k = 0; k < categories_.size(); ++k) {
    if (histogram) {
      s << QString::number(edges_[static_cast<std::size_t>(k)], 'g', 10) << ','
        << QString::number(edges_[static_cast<std::size_t>(k) + 1], 'g', 10);
    } else {
      s << categories_[k].section('\n', 0, 0);  // (a label's further lines repeat the values)
    }
    for (const BarSeriesData& d : data_) s << ',' << QString::number(d.values[static_cast<std::size_t>(k)], 'g', 15);
    s << '\n';
  }
  return out;
}

// Every export goes through save_file.h (core's one writer): a failed or interrupted export
// leaves an existing file intact and says why.
void BarChart::save_png(const QString& path) { views::save_png(path, grab().toImage()); }

void BarChart::save_svg(const QString& path) {
  QBuffer buffer;
  buffer.open(QIODevice::WriteOnly);
  QSvgGenerator svg;
  svg.setOutputDevice(&buffer);
  svg.setSize(size());
  svg.setViewBox(QRect(QPoint(0, 0), size()));
  svg.setTitle(title_);
  QPainter painter;
  if (!painter.begin(&svg)) throw FileError(path.toStdString() + ": cannot draw the chart as SVG");
  render(&painter);
  painter.end();
  save_bytes(path, buffer.data());
}

void BarChart::save_csv(const QString& path) const { save_bytes(path, csv().toUtf8()); }

}  // namespace amesh::views
