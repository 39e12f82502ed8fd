#include "app/display_bar.h"

#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QStandardItemModel>

#include <cmath>

#include "views/palette.h"

namespace amesh::app {
namespace {

constexpr views::Colouring kColourings[] = {views::Colouring::Solid, views::Colouring::Quality, views::Colouring::Class,
                                            views::Colouring::ImageColour, views::Colouring::Region};

}  // namespace

DisplayBar::DisplayBar(Document* document, Scene* scene, std::function<std::vector<ItemId>()> targets,
                       std::vector<QAction*> colour_actions, QAction* edges, QAction* wireframe, QWidget* parent)
    : QToolBar("Display", parent),
      doc_(document),
      scene_(scene),
      targets_(std::move(targets)),
      colour_actions_(std::move(colour_actions)),
      edges_(edges),
      wireframe_(wireframe) {
  setObjectName("DisplayBar");
  name_ = new QLabel(this);
  name_->setMinimumWidth(120);
  name_->setMaximumWidth(260);
  addWidget(name_);
  addWidget(new QLabel(" Colour by ", this));
  colour_ = new QComboBox(this);
  colour_->setObjectName("display_colour");
  for (const views::Colouring c : kColourings) {
    QString label = views::colouring_label(c);
    label[0] = label[0].toUpper();
    colour_->addItem(label);
  }
  colour_->setToolTip("How the selected items are coloured (View > Colour By)");
  addWidget(colour_);
  addSeparator();
  addAction(edges_);
  addAction(wireframe_);
  addSeparator();
  addWidget(new QLabel(" Opacity ", this));
  opacity_ = new QSpinBox(this);
  opacity_->setObjectName("display_opacity");
  opacity_->setRange(0, 100);
  opacity_->setSingleStep(10);
  opacity_->setSuffix(" %");
  opacity_->setKeyboardTracking(false);
  opacity_->setToolTip("Opacity of the selected items");
  addWidget(opacity_);
  addWidget(new QLabel(" Point size ", this));
  point_size_ = new QDoubleSpinBox(this);
  point_size_->setObjectName("display_point_size");
  point_size_->setRange(1.0, 50.0);
  point_size_->setDecimals(0);
  point_size_->setSuffix(" px");
  point_size_->setKeyboardTracking(false);
  point_size_->setToolTip("Size of the vertices of point meshes");
  addWidget(point_size_);

  connect(colour_, qOverload<int>(&QComboBox::activated), this, [this](int k) {
    if (k >= 0 && k < static_cast<int>(colour_actions_.size())) colour_actions_[static_cast<std::size_t>(k)]->trigger();
  });
  connect(opacity_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int percent) {
    if (!refreshing_) edit([percent](Display& d) { d.opacity = percent / 100.0; });
  });
  connect(point_size_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double px) {
    if (!refreshing_) edit([px](Display& d) { d.point_size = px; });
  });
  refresh();
}

void DisplayBar::edit(const std::function<void(Display&)>& change) {
  std::vector<ItemId> targets = targets_();
  if (targets.empty()) {
    scene_->edit_all_displays(change);  // every item and the default for those to come
  } else {
    for (ItemId id : targets) {
      Display d = scene_->display(id);
      change(d);
      scene_->set_display(id, d);
    }
  }
  refresh();
}

void DisplayBar::refresh() {
  refreshing_ = true;
  const std::vector<ItemId> targets = targets_();
  const Item* item = targets.empty() ? nullptr : doc_->find(targets.front());
  const Display d = item ? scene_->display(item->id) : scene_->default_display();
  const views::MeshLayer* layer = item ? scene_->mesh_layer(item->id) : nullptr;
  name_->setText(item ? " " + fontMetrics().elidedText(item->name, Qt::ElideMiddle, 240) + ":"
                      : QStringLiteral(" All items:"));
  const bool mesh = !item || layer;
  auto* model = qobject_cast<QStandardItemModel*>(colour_->model());
  for (int k = 0; k < colour_->count(); ++k) {
    const views::Colouring c = kColourings[k];
    // An item without the data of a colouring cannot take it (it would be drawn solid).
    const bool possible = !item || (layer && layer->can_colour(c));
    if (model) model->item(k)->setEnabled(possible);
    if (k < static_cast<int>(colour_actions_.size())) {
      const QSignalBlocker block(colour_actions_[static_cast<std::size_t>(k)]);
      colour_actions_[static_cast<std::size_t>(k)]->setEnabled(possible && mesh);
      colour_actions_[static_cast<std::size_t>(k)]->setChecked(c == d.colouring);
    }
    if (c == d.colouring) colour_->setCurrentIndex(k);
  }
  colour_->setEnabled(mesh);
  for (auto [action, on] : {std::pair{edges_, d.edges}, std::pair{wireframe_, d.wireframe}}) {
    const QSignalBlocker block(action);
    action->setChecked(on);
    action->setEnabled(mesh);
  }
  {
    const QSignalBlocker b1(opacity_), b2(point_size_);
    opacity_->setValue(static_cast<int>(std::lround(d.opacity * 100.0)));
    point_size_->setValue(d.point_size);
    point_size_->setEnabled(mesh);
  }
  refreshing_ = false;
}

}  // namespace amesh::app
