// The Cells table (a tab of the Charts dock): a spreadsheet of the selected mesh's cells (id,
// region, shape, min and max angle, class, degree, area or volume), sortable by any column,
// filtered by one condition and by "highlighted only", exported as CSV. A model over the mesh's
// evaluation, not a widget per cell: a million cells sort in well under a second and scroll
// freely. Linked both ways with the view and the charts through the Quality panel's highlight:
// selecting rows highlights their cells; a picked cell (or Go to worst cell) selects its row.
#pragma once

#include <QAbstractTableModel>
#include <QWidget>

#include <memory>
#include <vector>

#include "app/document.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QTableView;

namespace amesh::app {

class QualityPanel;

class CellTableModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column { Cell, Region, Shape, MinAngle, MaxAngle, Class, Degree, Size, ColumnCount };
  struct Filter {
    int column = -1;  // -1: none
    enum Op { AtMost, AtLeast, Equal } op = AtMost;
    double value = 0.0;
    int class_value = -1;  // Column::Class with Equal: the CellClass
  };

  explicit CellTableModel(QObject* parent = nullptr);
  // The mesh and its evaluation (null: an empty table).
  void set_mesh(std::shared_ptr<const Mesh> mesh, std::shared_ptr<const MeshEvaluation> evaluation);
  // Rows: the cells passing `filter` (and in `only`, when given), in the current sort order.
  void set_filter(const Filter& filter, const std::vector<Index>* only);
  Index cell_at(int row) const { return rows_[static_cast<std::size_t>(row)]; }
  // The row of `cell` (-1: filtered out).
  int row_of(Index cell) const;
  std::size_t cell_count() const { return mesh_ ? mesh_->cell_count() : 0; }
  // The table as shown (header, then every row in order), comma separated.
  QByteArray csv() const;
  QString column_name(int column) const;
  // The value of a numeric column (NaN: none) and the text shown.
  double value(Index cell, int column) const;
  QString text(Index cell, int column) const;

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
  void sort(int column, Qt::SortOrder order) override;

 private:
  void apply_sort();
  std::shared_ptr<const Mesh> mesh_;
  std::shared_ptr<const MeshEvaluation> evaluation_;
  std::vector<double> sizes_;
  std::vector<Index> rows_;
  mutable std::vector<int> row_of_;  // built on demand, cleared when rows_ change
  int sort_column_ = Cell;
  Qt::SortOrder sort_order_ = Qt::AscendingOrder;
};

class CellTable : public QWidget {
  Q_OBJECT
 public:
  CellTable(Document* document, QualityPanel* quality, QWidget* parent = nullptr);
  void set_item(ItemId id);
  ItemId item() const { return item_; }
  // Writes the table as shown; throws amesh::FileError.
  void export_csv(const QString& path) const;

  CellTableModel* model() const { return model_; }
  QTableView* view() const { return view_; }
  QComboBox* filter_column() const { return column_; }
  QComboBox* filter_op() const { return op_; }
  QLineEdit* filter_value() const { return value_; }
  QCheckBox* highlighted_only() const { return only_; }
  QLabel* status() const { return status_; }

 signals:
  void export_requested();

 private:
  void apply_filter();
  void rows_selected();
  void highlight_changed(ItemId item, const std::vector<Index>& cells);
  Document* doc_;
  QualityPanel* quality_;
  ItemId item_ = 0;
  CellTableModel* model_;
  QTableView* view_;
  QComboBox *column_, *op_;
  QLineEdit* value_;
  QCheckBox* only_;
  QPushButton* export_;
  QLabel* status_;
  std::vector<Index> highlighted_;
  bool selecting_ = false;  // our own selection is being applied as the highlight
};

}  // namespace amesh::app
