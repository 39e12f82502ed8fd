// Rate-distortion chart of image meshing (Qt Charts): PSNR over the number of vertices (log axis)
// for both strategies, the threshold method's points labelled by threshold and the error-driven
// ones by budget, and the current setting marked. Clicking near a point emits it.
#pragma once

#include <QChartView>
#include <QString>

#include <vector>

class QLineSeries;
class QScatterSeries;
class QLogValueAxis;
class QValueAxis;

namespace amesh::views {

struct RatePoint {
  double vertices = 0;
  double psnr_db = 0;    // +inf: exact (drawn at the top of the axis)
  double parameter = 0;  // the threshold (percent) or the vertex budget that gave the point
};

class RateChart : public QChartView {
  Q_OBJECT
 public:
  explicit RateChart(QWidget* parent = nullptr);

  // series 0: the threshold strategy, 1: the error-driven strategy.
  void set_curves(const std::vector<RatePoint>& threshold, const std::vector<RatePoint>& error);
  const std::vector<RatePoint>& curve(int series) const { return series == 0 ? threshold_ : error_; }
  // The current setting (vertices, PSNR); vertices <= 0 hides the mark.
  void set_current(double vertices, double psnr_db);
  bool has_current() const { return current_vertices_ > 0; }
  // The mark's legend entry ("current setting: 1,500 vertices, 42.02 dB").
  QString current_label() const;
  // The point nearest to a widget position, as (series, index); (-1, -1) when there is none.
  std::pair<int, int> point_at(const QPointF& position) const;
  // The widget position of a point (for tests and for driving the chart with the mouse).
  QPoint position_of(int series, int index) const;

 signals:
  void point_clicked(int series, int index);

 protected:
  void mousePressEvent(QMouseEvent* event) override;

 private:
  void update_ranges();
  double shown_psnr(double psnr) const;
  QLineSeries *threshold_line_, *error_line_;
  QScatterSeries *threshold_points_, *error_points_, *current_;
  QLogValueAxis* x_;
  QValueAxis* y_;
  std::vector<RatePoint> threshold_, error_;
  double current_vertices_ = 0, current_psnr_ = 0, top_ = 60;
};

}  // namespace amesh::views
