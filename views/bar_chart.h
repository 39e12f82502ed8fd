// A bar chart for histograms and class counts (Qt Charts), linked to the viewport: clicking a bar
// emits its index, dragging across bars emits the range; bars can be marked selected (the bins of
// the picked cell, the highlighted range). Exports PNG, SVG and the counts as CSV.
#pragma once

#include <QChartView>
#include <QColor>
#include <QRubberBand>
#include <QString>
#include <QStringList>

#include <set>
#include <vector>

class QBarSet;
class QAbstractBarSeries;

namespace amesh::views {

struct BarSeriesData {
  QString name;
  std::vector<double> values;  // one per category
  QColor colour;
};

class BarChart : public QChartView {
  Q_OBJECT
 public:
  explicit BarChart(QWidget* parent = nullptr);

  // `category_colours` (one per category, single series only) colours each bar on its own.
  void set_data(const QString& title, const QStringList& categories, const std::vector<BarSeriesData>& series,
                const std::vector<QColor>& category_colours = {});
  // Bin edges (categories + 1 values) for the CSV export of histograms.
  void set_bin_edges(const std::vector<double>& edges) { edges_ = edges; }
  void set_selected(const std::set<int>& bars);
  const std::set<int>& selected() const { return selected_; }
  const std::vector<BarSeriesData>& series_data() const { return data_; }
  const QStringList& categories() const { return categories_; }
  QString title() const { return title_; }
  int category_at(const QPointF& position) const;  // -1 outside

  QString csv() const;
  // Exports; throw amesh::FileError with the reason.
  void save_png(const QString& path);
  void save_svg(const QString& path);
  void save_csv(const QString& path) const;

 signals:
  void bar_clicked(int index);
  void range_selected(int first, int last);

 protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  void apply_selection();
  QString title_;
  QStringList categories_;
  std::vector<BarSeriesData> data_;
  std::vector<double> edges_;
  std::vector<QBarSet*> sets_;
  bool per_category_ = false;
  std::set<int> selected_;
  QRubberBand* band_ = nullptr;
  QPoint press_;
  int press_category_ = -1;
  bool dragging_ = false;
};

}  // namespace amesh::views
