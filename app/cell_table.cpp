#include "app/cell_table.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelection>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QPushButton>
#include <QScrollBar>
#include <QTableView>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "app/quality_panel.h"
#include "core/classify.h"
#include "core/geometry.h"
#include "views/save_file.h"

namespace amesh::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

QString q(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<int>(s.size())); }

}  // namespace

CellTableModel::CellTableModel(QObject* parent) : QAbstractTableModel(parent) {}

void CellTableModel::set_mesh(std::shared_ptr<const Mesh> mesh, std::shared_ptr<const MeshEvaluation> evaluation) {
  beginResetModel();
  mesh_ = evaluation ? std::move(mesh) : nullptr;
  evaluation_ = mesh_ ? std::move(evaluation) : nullptr;
  sizes_ = mesh_ ? cell_measures(*mesh_) : std::vector<double>{};
  rows_.resize(cell_count());
  std::iota(rows_.begin(), rows_.end(), Index{0});
  row_of_.clear();
  apply_sort();
  endResetModel();
}

void CellTableModel::set_filter(const Filter& filter, const std::vector<Index>* only) {
  beginResetModel();
  rows_.clear();
  row_of_.clear();
  auto passes = [&](Index c) {
    if (filter.column < 0) return true;
    if (filter.column == Class) {
      const auto k = static_cast<int>(evaluation_->cells.classification.classes[static_cast<std::size_t>(c)]);
      return filter.op == Filter::Equal ? k == filter.class_value : true;
    }
    const double v = value(c, filter.column);
    if (!std::isfinite(v)) return false;
    switch (filter.op) {
      case Filter::AtMost:
        return v <= filter.value;
      case Filter::AtLeast:
        return v >= filter.value;
      case Filter::Equal:
        return v == filter.value;
    }
    return true;
  };
  if (mesh_) {
    if (only) {
      for (Index c : *only)
        if (c >= 0 && static_cast<std::size_t>(c) < cell_count() && passes(c)) rows_.push_back(c);
    } else {
      for (std::size_t c = 0; c < cell_count(); ++c)
        if (passes(static_cast<Index>(c))) rows_.push_back(static_cast<Index>(c));
    }
  }
  apply_sort();
  endResetModel();
}

int CellTableModel::row_of(Index cell) const {
  if (!mesh_ || cell < 0 || static_cast<std::size_t>(cell) >= cell_count()) return -1;
  if (row_of_.empty()) {
    row_of_.assign(cell_count(), -1);
    for (std::size_t r = 0; r < rows_.size(); ++r) row_of_[static_cast<std::size_t>(rows_[r])] = static_cast<int>(r);
  }
  return row_of_[static_cast<std::size_t>(cell)];
}

QString CellTableModel::column_name(int column) const {
  const bool tets = mesh_ && mesh_->cell_dimension == 3;
  switch (column) {
    case Cell:
      return "cell";
    case Region:
      return "region";
    case Shape:
      return "shape";
    case MinAngle:
      return tets ? "min dihedral" : "min angle";
    case MaxAngle:
      return tets ? "max dihedral" : "max angle";
    case Class:
      return "class";
    case Degree:
      return "degree %";
    case Size:
      return tets ? "volume" : "area";
  }
  return {};
}

double CellTableModel::value(Index cell, int column) const {
  const auto c = static_cast<std::size_t>(cell);
  const CellEvaluation& e = evaluation_->cells;
  switch (column) {
    case Cell:
      return static_cast<double>(cell);
    case Region:
      return mesh_->has_regions() ? static_cast<double>(mesh_->regions[c]) : kNaN;
    case Shape:
      return e.shape[c];
    case MinAngle:
      return e.min_angle[c];
    case MaxAngle:
      return e.max_angle[c];
    case Class:
      return static_cast<double>(e.classification.classes[c]);
    case Degree:
      return static_cast<double>(e.classification.degrees[c]);
    case Size:
      return sizes_[c];
  }
  return kNaN;
}

QString CellTableModel::text(Index cell, int column) const {
  const double v = value(cell, column);
  switch (column) {
    case Cell:
      return QString::number(cell);
    case Region:
      return std::isfinite(v) ? QString::number(static_cast<long long>(v)) : QStringLiteral("-");
    case Class:
      return q(class_name(evaluation_->cells.classification.classes[static_cast<std::size_t>(cell)]));
    case Shape:
      return std::isfinite(v) ? QString::number(v, 'f', 4) : QStringLiteral("degenerate");
    case MinAngle:
    case MaxAngle:
      return std::isfinite(v) ? QString::number(v, 'f', 2) : QStringLiteral("-");
    case Degree:
      return QString::number(v, 'f', 0);
    case Size:
      return QString::number(v, 'g', 6);
  }
  return {};
}

int CellTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(rows_.size());
}
int CellTableModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : ColumnCount; }

QVariant CellTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || !mesh_ || index.row() >= static_cast<int>(rows_.size())) return {};
  if (role == Qt::DisplayRole) return text(rows_[static_cast<std::size_t>(index.row())], index.column());
  if (role == Qt::TextAlignmentRole)
    return static_cast<int>((index.column() == Class ? Qt::AlignLeft : Qt::AlignRight) | Qt::AlignVCenter);
  return {};
}

QVariant CellTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation == Qt::Horizontal && role == Qt::DisplayRole) return column_name(section);
  return {};
}

void CellTableModel::sort(int column, Qt::SortOrder order) {
  if (column < 0 || column >= ColumnCount) return;
  emit layoutAboutToBeChanged();
  sort_column_ = column;
  sort_order_ = order;
  apply_sort();
  emit layoutChanged();
}

void CellTableModel::apply_sort() {
  row_of_.clear();
  if (!mesh_ || rows_.empty()) return;
  const bool descending = sort_order_ == Qt::DescendingOrder;
  if (sort_column_ == Cell) {
    std::sort(rows_.begin(), rows_.end());
    if (descending) std::reverse(rows_.begin(), rows_.end());
    return;
  }
  // Keys first (one pass over the column), then a stable sort of the rows by them; cells without
  // a value (degenerate, no region) last in either order, ties by cell id.
  std::vector<std::pair<double, Index>> keyed(rows_.size());
  for (std::size_t r = 0; r < rows_.size(); ++r) keyed[r] = {value(rows_[r], sort_column_), rows_[r]};
  std::sort(keyed.begin(), keyed.end(), [descending](const auto& a, const auto& b) {
    const bool fa = std::isfinite(a.first), fb = std::isfinite(b.first);
    if (fa != fb) return fa;
    if (fa && a.first != b.first) return descending ? a.first > b.first : a.first < b.first;
    return a.second < b.second;
  });
  for (std::size_t r = 0; r < rows_.size(); ++r) rows_[r] = keyed[r].second;
}

QByteArray CellTableModel::csv() const {
  QByteArray out;
  QStringList header;
  for (int c = 0; c < ColumnCount; ++c) header << column_name(c);
  out += header.join(',').toUtf8() + '\n';
  if (!mesh_) return out;
  out.reserve(static_cast<qsizetype>(rows_.size() * 64));
  for (const Index cell : rows_) {
    for (int c = 0; c < ColumnCount; ++c) {
      if (c) out += ',';
      const double v = value(cell, c);
      if (c == Class)
        out += text(cell, c).toUtf8();
      else if (std::isfinite(v))
        // Full precision: the file is for computation, not for the eye.
        out +=
            (c == Cell || c == Region ? QByteArray::number(static_cast<qlonglong>(v)) : QByteArray::number(v, 'g', 17));
    }
    out += '\n';
  }
  return out;
}

CellTable::CellTable(Document* document, QualityPanel* quality, QWidget* parent)
    : QWidget(parent), doc_(document), quality_(quality) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel("Show cells where", this));
  column_ = new QComboBox(this);
  column_->setObjectName("cell_filter_column");
  op_ = new QComboBox(this);
  op_->setObjectName("cell_filter_op");
  op_->addItems({"<=", ">=", "="});
  value_ = new QLineEdit(this);
  value_->setObjectName("cell_filter_value");
  value_->setPlaceholderText("value or class name");
  value_->setMaximumWidth(160);
  only_ = new QCheckBox("highlighted only", this);
  only_->setObjectName("cell_filter_highlighted");
  export_ = new QPushButton("Export CSV...", this);
  export_->setObjectName("cell_export");
  status_ = new QLabel(this);
  for (QWidget* w : std::initializer_list<QWidget*>{column_, op_, value_, only_}) bar->addWidget(w);
  bar->addStretch(1);
  bar->addWidget(status_);
  bar->addWidget(export_);
  layout->addLayout(bar);
  model_ = new CellTableModel(this);
  view_ = new QTableView(this);
  view_->setObjectName("cell_table");
  view_->setModel(model_);
  view_->setSortingEnabled(true);
  view_->horizontalHeader()->setSortIndicator(CellTableModel::Cell, Qt::AscendingOrder);
  view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  view_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  view_->verticalHeader()->hide();
  // Fixed row heights: the view never measures a million rows.
  view_->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
  view_->verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 6);
  view_->horizontalHeader()->setStretchLastSection(true);
  view_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  view_->setWordWrap(false);
  layout->addWidget(view_, 1);

  connect(column_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    const bool by_class = column_->currentData().toInt() == CellTableModel::Class;
    if (by_class) op_->setCurrentIndex(2);
    op_->setEnabled(!by_class);
    apply_filter();
  });
  connect(op_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { apply_filter(); });
  connect(value_, &QLineEdit::editingFinished, this, [this] { apply_filter(); });
  connect(only_, &QCheckBox::toggled, this, [this] { apply_filter(); });
  connect(view_->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] { rows_selected(); });
  connect(export_, &QPushButton::clicked, this, [this] { emit export_requested(); });
  connect(quality_, &QualityPanel::highlight_changed, this, &CellTable::highlight_changed);
  set_item(0);
}

void CellTable::set_item(ItemId id) {
  const Item* item = doc_->find(id);
  std::shared_ptr<const MeshEvaluation> evaluation =
      item && item->mesh ? quality_->evaluation_of(id) : std::shared_ptr<const MeshEvaluation>{};
  if (id == item_ && evaluation && model_->cell_count() == item->mesh->cell_count()) return;
  item_ = evaluation ? id : 0;
  highlighted_.clear();
  {
    const QSignalBlocker block(column_);
    const int was = column_->count() ? column_->currentData().toInt() : -1;
    column_->clear();
    column_->addItem("(all cells)", -1);
    model_->set_mesh(evaluation ? item->mesh : nullptr, evaluation);
    for (int c = 0; c < CellTableModel::ColumnCount; ++c)
      if (c != CellTableModel::Region || (evaluation && item->mesh->has_regions()))
        column_->addItem(model_->column_name(c), c);
    column_->setCurrentIndex(std::max(0, column_->findData(was)));
  }
  view_->setColumnHidden(CellTableModel::Region, !(evaluation && item->mesh->has_regions()));
  setEnabled(item_ != 0);
  apply_filter();
}

void CellTable::apply_filter() {
  CellTableModel::Filter f;
  f.column = column_->currentData().toInt();
  f.op = static_cast<CellTableModel::Filter::Op>(op_->currentIndex());
  QString problem;
  const QString text = value_->text().trimmed();
  if (f.column >= 0 && text.isEmpty()) {
    f.column = -1;  // no value yet: every cell
  } else if (f.column == CellTableModel::Class) {
    f.op = CellTableModel::Filter::Equal;
    for (const CellClass c : classes_for_dimension(item_ ? doc_->find(item_)->mesh->cell_dimension : 3))
      if (text.compare(QString::fromUtf8(std::string(class_name(c)).c_str()), Qt::CaseInsensitive) == 0)
        f.class_value = static_cast<int>(c);
    if (f.class_value < 0) {
      problem = QStringLiteral("\"%1\" is no class of these cells").arg(text);
      f.column = -1;
    }
  } else if (f.column >= 0) {
    bool ok = false;
    f.value = QLocale::c().toDouble(text, &ok);
    if (!ok) f.value = QLocale().toDouble(text, &ok);
    if (!ok) {
      problem = QStringLiteral("\"%1\" is not a number").arg(text);
      f.column = -1;
    }
  }
  value_->setStyleSheet(problem.isEmpty() ? QString() : QStringLiteral("QLineEdit { background: #fbdada; }"));
  value_->setToolTip(problem);
  {
    const QSignalBlocker block(view_->selectionModel());
    model_->set_filter(f, only_->isChecked() ? &highlighted_ : nullptr);
  }
  const QLocale en(QLocale::English);
  status_->setText(item_ ? QStringLiteral("%1 of %2 cells%3")
                               .arg(en.toString(static_cast<qulonglong>(model_->rowCount())),
                                    en.toString(static_cast<qulonglong>(model_->cell_count())),
                                    problem.isEmpty() ? QString() : " (" + problem + ")")
                         : QStringLiteral("Select a mesh with triangles or tetrahedra."));
}

void CellTable::rows_selected() {
  if (!item_) return;
  std::vector<Index> cells;
  for (const QItemSelectionRange& range : view_->selectionModel()->selection())
    for (int r = range.top(); r <= range.bottom(); ++r) cells.push_back(model_->cell_at(r));
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  selecting_ = true;
  if (cells.size() == 1) {
    quality_->cell_picked(item_, cells.front());
  } else {
    quality_->highlight_cells(item_, cells,
                              QStringLiteral("%1 rows of the cell table")
                                  .arg(QLocale(QLocale::English).toString(static_cast<qulonglong>(cells.size()))));
  }
  selecting_ = false;
}

// The Quality panel's highlight changed (a bar, a class, a threshold, a pick in the view).
void CellTable::highlight_changed(ItemId item, const std::vector<Index>& cells) {
  if (selecting_ || item != item_) return;
  highlighted_ = cells;
  if (only_->isChecked()) apply_filter();
  const QSignalBlocker block(view_->selectionModel());
  view_->clearSelection();
  if (cells.size() == 1) {
    // A picked cell: its row, selected and scrolled to.
    if (const int row = model_->row_of(cells.front()); row >= 0) {
      view_->selectRow(row);
      view_->scrollTo(model_->index(row, 0), QAbstractItemView::PositionAtCenter);
    }
  }
  view_->viewport()->update();
}

void CellTable::export_csv(const QString& path) const { views::save_bytes(path, model_->csv()); }

}  // namespace amesh::app
