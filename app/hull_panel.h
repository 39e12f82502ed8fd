// The Hull Extraction panel: for the selected mesh, the boundary, the region interfaces or both;
// the report of `amesh hull --json` (faces, vertices, components, Euler characteristic and genus,
// closed and manifold, area, enclosed volume against the cells' volume), computed in the
// background as the choice changes (while the panel is shown); the region pairs with their colours (the view colours
// the created hull by pair); Create hull adds the hull to the document (undoable).
#pragma once

#include <QWidget>

#include "app/document.h"
#include "app/jobs.h"
#include "app/operations.h"

class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace amesh::app {

class HullPanel : public QWidget {
  Q_OBJECT
 public:
  HullPanel(Document* document, Operations* operations, QWidget* parent = nullptr);
  ~HullPanel() override;

  void set_item(ItemId id);
  ItemId item() const { return item_; }
  HullSelection selection() const;
  void set_selection(HullSelection s);
  // Adds the hull of the current choice to the document (through the operation).
  void create();

  QComboBox* selection_combo() const { return choice_; }
  QPushButton* create_button() const { return create_; }
  QTableWidget* report_table() const { return report_; }
  QTableWidget* pairs_table() const { return pairs_; }
  JobRunner* preview_jobs() const { return preview_; }
  // The last report shown (preview or created).
  const std::optional<HullReport>& report() const { return report_data_; }

 private:
  // Shows item `id` (title, cleared report); true when it is a new mesh with a hull to measure.
  bool show_item(ItemId id);
  void refresh();
  // The preview job of the item and choice now (empty when there is no mesh).
  JobRunner::Work preview_work();
  void show_report(const HullReport& r, const HullPairs& pairs, const QString& caption);
  void showEvent(QShowEvent* event) override;
  Document* doc_;
  Operations* ops_;
  JobRunner* preview_;
  ItemId item_ = 0;
  bool stale_ = false;  // the report waits for the panel to be shown
  std::optional<HullReport> report_data_;
  QLabel *title_, *caption_;
  QComboBox* choice_;
  QPushButton* create_;
  QTableWidget *report_, *pairs_;
};

}  // namespace amesh::app
