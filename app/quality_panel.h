// The Quality panel and its linked charts: for the selected mesh item the measure, the summary
// (count, min with cell id, mean, max), a highlight threshold, a class filter with a minimum
// degree, "Go to worst cell"; the quality histogram, the angle / dihedral histogram and the class
// chart, linked to the viewport both ways.
#pragma once

#include <QWidget>

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "app/document.h"
#include "app/scene.h"
#include "core/evaluation.h"
#include "core/quality.h"
#include "views/bar_chart.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QVBoxLayout;

namespace amesh::app {

class QualityPanel : public QWidget {
  Q_OBJECT
 public:
  QualityPanel(Document* document, Scene* scene, views::BarChart* histogram, views::BarChart* angles,
               views::BarChart* classes, QWidget* parent = nullptr);

  void set_item(ItemId id);
  ItemId item() const { return item_; }
  // A second item whose histograms are overlaid (0: none).
  void set_compare(ItemId other);
  // The viewport picked a cell: select its bars, highlight it, describe it.
  void cell_picked(ItemId item, Index cell);
  // "cell 12: shape 0.41, dagger 73 %, angles 12.1 30.2 137.7" for the status bar.
  QString describe(ItemId item, Index cell);
  void go_to_worst();
  void clear_highlight();
  // Highlights these cells of `item` (the cell table's selected rows).
  void highlight_cells(ItemId item, std::vector<Index> cells, const QString& why);
  // The item's evaluation (computed here when its job did not bring one; null: no quality view).
  std::shared_ptr<const MeshEvaluation> evaluation_of(ItemId id);
  // Highlights the cells of these classes with at least `min_degree` percent (what the class
  // check boxes and "Highlight classes" do).
  void highlight_classes(const std::vector<CellClass>& classes, double min_degree);
  // Histograms as shares of each mesh's cells (percent) instead of counts (for comparisons).
  void set_shares(bool on);
  QCheckBox* shares_check() const { return shares_; }

  const std::vector<Index>& highlighted() const { return highlight_; }
  const QualitySummary* summary() const;
  QComboBox* measure_combo() const { return measure_; }
  QDoubleSpinBox* threshold_spin() const { return threshold_; }
  QCheckBox* threshold_check() const { return use_threshold_; }
  QPushButton* worst_button() const { return worst_; }
  QDoubleSpinBox* min_degree_spin() const { return min_degree_; }
  std::vector<QCheckBox*> class_checks() const { return class_checks_; }

 signals:
  void message(const QString& text);
  // After every change of the highlight (of the panel's item).
  void highlight_changed(amesh::app::ItemId item, const std::vector<amesh::Index>& cells);

 private:
  // The constructor's parts.
  void build_measure_box(QVBoxLayout* layout);
  void build_highlight_box(QVBoxLayout* layout);
  void connect_controls();
  void connect_charts();
  struct Evaluation {
    std::shared_ptr<const MeshEvaluation> base;  // the item's (computed by the job that made it)
    std::vector<double> values;                  // the selected measure
    QualityMeasure measure = QualityMeasure::Shape;
    QualitySummary summary;
  };
  Evaluation* evaluation(ItemId id);
  void recompute();
  void update_charts(bool histogram_only = false);
  void set_highlight(std::vector<Index> cells, const QString& why,
                     std::optional<std::set<int>> histogram_bins = std::nullopt);
  void highlight_from_threshold();
  void highlight_from_classes();
  // Highlights the cells with an angle in the angle chart's bins first .. last (and selects them).
  void highlight_angle_bins(int first, int last);
  void rebuild_class_checks();

  Document* doc_;
  Scene* scene_;
  views::BarChart* histogram_;
  views::BarChart* angles_;
  views::BarChart* classes_;
  ItemId item_ = 0, compare_ = 0;
  std::map<ItemId, std::unique_ptr<Evaluation>> cache_;
  std::vector<Index> highlight_;
  int bins_ = 20;

  QLabel* title_;
  QComboBox* measure_;
  QSpinBox* bins_spin_;
  QLabel *count_, *min_, *mean_, *max_, *highlight_label_;
  QCheckBox* use_threshold_;
  QCheckBox* shares_;
  QDoubleSpinBox* threshold_;
  QWidget* class_box_;
  std::vector<QCheckBox*> class_checks_;
  std::vector<CellClass> class_order_;
  QDoubleSpinBox* min_degree_;
  QPushButton *apply_classes_, *worst_, *clear_;
  bool threshold_highlight_ = false;  // set_highlight called for the threshold
};

}  // namespace amesh::app
