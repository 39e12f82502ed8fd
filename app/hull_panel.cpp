#include "app/hull_panel.h"

#include <QComboBox>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QPainter>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "core/image/render.h"

namespace amesh::app {
namespace {

QString count(std::size_t v) { return QLocale(QLocale::English).toString(static_cast<qulonglong>(v)); }
QString number(double v) { return QLocale(QLocale::English).toString(v, 'g', 8); }

QTableWidget* make_table(QWidget* parent, int columns) {
  auto* t = new QTableWidget(0, columns, parent);
  t->verticalHeader()->setVisible(false);
  t->horizontalHeader()->setStretchLastSection(true);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->setSelectionMode(QAbstractItemView::NoSelection);
  return t;
}

QIcon swatch(std::size_t k) {
  QPixmap pixmap(14, 14);
  const image::Rgba c = image::region_palette(k);
  pixmap.fill(QColor(static_cast<int>(c[0]), static_cast<int>(c[1]), static_cast<int>(c[2])));
  return QIcon(pixmap);
}

}  // namespace

HullPanel::HullPanel(Document* document, Operations* operations, QWidget* parent)
    : QWidget(parent), doc_(document), ops_(operations), preview_(new JobRunner(this)) {
  auto* layout = new QVBoxLayout(this);
  title_ = new QLabel(this);
  title_->setWordWrap(true);
  layout->addWidget(title_);
  auto* form = new QFormLayout;
  choice_ = new QComboBox(this);
  choice_->addItem("boundary faces", static_cast<int>(HullSelection::Boundary));
  choice_->addItem("region interfaces", static_cast<int>(HullSelection::Interfaces));
  choice_->addItem("boundary and interfaces", static_cast<int>(HullSelection::Both));
  form->addRow("Extract", choice_);
  layout->addLayout(form);
  create_ = new QPushButton("Create hull", this);
  create_->setToolTip("Add the faces to the document, under the mesh (Ctrl+H)");
  layout->addWidget(create_);
  caption_ = new QLabel(this);
  layout->addWidget(caption_);
  report_ = make_table(this, 2);
  report_->horizontalHeader()->setVisible(false);
  report_->setMinimumHeight(240);
  layout->addWidget(report_, 2);
  layout->addWidget(new QLabel("Region pairs (colours of the created hull when coloured by region)", this));
  pairs_ = make_table(this, 2);
  pairs_->setHorizontalHeaderLabels({"faces between", "faces"});
  layout->addWidget(pairs_, 1);

  connect(choice_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { refresh(); });
  connect(create_, &QPushButton::clicked, this, &HullPanel::create);
  connect(preview_, &JobRunner::failed, this,
          [this](const QString&, const QString& why) { caption_->setText("Cannot extract: " + why); });
  connect(ops_, &Operations::hull_extracted, this,
          [this](ItemId source, ItemId, const HullReport& r, const HullPairs& pairs) {
            // The new hull item is selected by now, which moved the panel to it: it goes back to the mesh
            // the hull was made from and shows what was made.
            if (!doc_->find(source)) return;
            preview_->cancel();
            show_item(source);
            show_report(r, pairs, "Created:");
          });
  connect(doc_, &Document::item_removed, this, [this](ItemId id) {
    if (id == item_) set_item(0);
  });
  set_item(0);
}

HullPanel::~HullPanel() {
  preview_->cancel();
  preview_->wait();
}

HullSelection HullPanel::selection() const { return static_cast<HullSelection>(choice_->currentData().toInt()); }

void HullPanel::set_selection(HullSelection s) { choice_->setCurrentIndex(choice_->findData(static_cast<int>(s))); }

void HullPanel::set_item(ItemId id) {
  if (show_item(id)) refresh();
}

bool HullPanel::show_item(ItemId id) {
  const Item* item = doc_->find(id);
  const ItemId new_id = item && item->mesh && item->mesh->cell_dimension >= 1 ? id : 0;
  if (new_id == item_ && new_id) return false;
  item_ = new_id;
  setEnabled(item_ != 0);
  report_->setRowCount(0);
  pairs_->setRowCount(0);
  report_data_.reset();
  caption_->clear();
  if (!item_) {
    title_->setText(item && item->mesh ? "A mesh of points has no hull." : "Select a mesh in the document.");
    return false;
  }
  title_->setText(QStringLiteral("<b>%1</b>: %2").arg(item->name.toHtmlEscaped(), Document::counts_text(*item)));
  return true;
}

void HullPanel::refresh() {
  const Item* item = doc_->find(item_);
  if (!item || !item->mesh) return;
  // Measured when the panel is in front: a hull of a million cells costs a second of both cores,
  // which opening a mesh (its first picture) should not share.
  if (!isVisible()) {
    stale_ = true;
    return;
  }
  stale_ = false;
  preview_->request_latest("hull preview", [this] { return preview_work(); });
}

JobRunner::Work HullPanel::preview_work() {
  const Item* item = doc_->find(item_);
  if (!item || !item->mesh) return {};
  auto mesh = item->mesh;
  const HullOptions options = hull_options(selection());
  const ItemId id = item_;
  const HullSelection chosen = selection();
  caption_->setText("Measuring...");
  return [this, mesh, options, id, chosen](Progress& progress) -> JobRunner::Apply {
    const Mesh h = hull(*mesh, options);
    progress.check();
    auto report = hull_report(*mesh, h, options);
    auto pairs = hull_pairs(h);
    return [this, report, pairs, id, chosen] {
      if (id == item_ && chosen == selection()) show_report(report, pairs, "If created now:");
    };
  };
}

void HullPanel::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  if (stale_) refresh();
}

void HullPanel::create() {
  if (item_) ops_->extract_hull(item_, selection());
}

void HullPanel::show_report(const HullReport& r, const HullPairs& pairs, const QString& caption) {
  report_data_ = r;
  caption_->setText(r.faces == 0 ? QStringLiteral("Nothing to extract: %1")
                                       .arg(selection() == HullSelection::Interfaces
                                                ? "no faces lie between two regions."
                                                : "the mesh is closed, it has no boundary faces.")
                                 : caption);
  create_->setEnabled(r.faces > 0);
  const Item* item = doc_->find(item_);
  const bool volume = item && item->mesh && item->mesh->cell_dimension == 3;
  const QString kNoFaces = QStringLiteral("- (no faces)");
  std::vector<std::pair<QString, QString>> rows = {
      {"Faces",
       count(r.faces) +
           (r.interface_faces ? QStringLiteral(" (%1 on interfaces)").arg(count(r.interface_faces)) : QString())},
      {"Vertices", count(r.vertices)},
      {"Components", count(r.components)},
      // (No faces: nothing is closed, open, manifold or not.)
      {"Closed", r.faces == 0 ? kNoFaces
                 : r.closed   ? "yes"
                              : "no (it has a boundary)"},
      {"Manifold", r.faces == 0 ? kNoFaces
                   : r.manifold ? "yes"
                                : "no (faces meet more than two at a time)"},
      {"Euler characteristic", r.faces == 0 ? kNoFaces : QString::number(r.euler_characteristic)},
      {"Genus", r.faces == 0 ? kNoFaces
                : r.genus    ? QString::number(*r.genus)
                             : QStringLiteral("(closed manifold surfaces only)")},
      {volume ? "Area" : "Length", number(r.area)},
  };
  if (r.volume_check) {
    rows.push_back({volume ? "Volume of the cells" : "Area of the cells", number(r.mesh_measure)});
    rows.push_back({"Enclosed by the hull", number(r.enclosed_measure)});
  }
  report_->setRowCount(static_cast<int>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    report_->setItem(static_cast<int>(i), 0, new QTableWidgetItem(rows[i].first));
    report_->setItem(static_cast<int>(i), 1, new QTableWidgetItem(rows[i].second));
  }
  report_->resizeColumnToContents(0);
  pairs_->setRowCount(static_cast<int>(pairs.pairs.size()));
  for (std::size_t k = 0; k < pairs.pairs.size(); ++k) {
    const auto [a, b] = pairs.pairs[k];
    const QString text =
        b < 0 ? QStringLiteral("region %1 and the outside").arg(a) : QStringLiteral("regions %1 and %2").arg(a).arg(b);
    auto* cell = new QTableWidgetItem(swatch(k), QStringLiteral("%1: %2").arg(k).arg(text));
    pairs_->setItem(static_cast<int>(k), 0, cell);
    pairs_->setItem(static_cast<int>(k), 1, new QTableWidgetItem(count(pairs.counts[k])));
  }
  pairs_->resizeColumnToContents(0);
}

}  // namespace amesh::app
