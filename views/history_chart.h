// The refinement history (Qt Charts): per iteration the worst quality (left axis, line with
// points) and the cells missing the target (right axis), the shown iteration marked by a vertical
// line; clicking near an iteration emits it. Exports PNG.
#pragma once

#include <cmath>
#include <utility>

#include <QChartView>
#include <QString>

#include <vector>

class QLineSeries;
class QScatterSeries;
class QValueAxis;

namespace amesh::views {

class HistoryChart : public QChartView {
  Q_OBJECT
 public:
  explicit HistoryChart(QWidget* parent = nullptr);

  // One value per iteration (iteration k at x = k); `measure` names the left axis. The target's
  // threshold (NaN: none) is drawn as a dashed line and kept in view; the axis stays within the
  // measure's range [floor, ceiling] (angles: 0..180).
  void set_history(const QString& measure, const std::vector<double>& worst, const std::vector<double>& missing,
                   double threshold = NAN, double floor = -HUGE_VAL, double ceiling = HUGE_VAL);
  double threshold() const { return threshold_; }
  std::pair<double, double> worst_range() const;
  void set_marked(int iteration);  // -1: none
  int marked() const { return marked_; }
  int iterations() const { return static_cast<int>(worst_.size()); }
  // The iteration nearest to a position in widget coordinates (-1: no history).
  int iteration_at(const QPointF& position) const;
  void save_png(const QString& path);  // throws amesh::FileError

 signals:
  void iteration_clicked(int iteration);

 protected:
  void mousePressEvent(QMouseEvent* event) override;

 private:
  void update_marker();
  QLineSeries *worst_line_, *missing_line_, *marker_, *threshold_line_;
  QScatterSeries* worst_points_;
  QValueAxis *x_, *y_worst_, *y_missing_;
  std::vector<double> worst_, missing_;
  int marked_ = -1;
  double threshold_ = NAN;
};

}  // namespace amesh::views
