// The Volume Meshing panel: for a selected 3D image its size and spacing; one slice drawn in
// place (axis and slider); its labels with their voxels and colours, ticked to mesh or not (the
// slice draws the others grey), or an isovalue for a grey image; Mesh_3's criteria and the minimum
// dihedral angle of the refinement; Create mesh (a job with progress and Cancel, the mesh under
// the image, coloured by region); the method (cgal, or the thesis' with its threshold and thinning,
// the important voxels drawn live on the slice); the report (per label the volume error and Dice, the interfaces'
// distance, the stage times). The mesh is the one `amesh volume` makes for the same parameters.
#pragma once

#include <QWidget>

#include <map>
#include <memory>
#include <optional>

#include "app/document.h"
#include "app/operations.h"
#include "app/scene.h"
#include "core/volume/volume_mesher.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QSpinBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSlider;
class QTableWidget;

namespace amesh::app {

class VolumePanel : public QWidget {
  Q_OBJECT
 public:
  VolumePanel(Document* document, Operations* operations, Scene* scene, QWidget* parent = nullptr);

  void set_item(ItemId id);
  ItemId item() const { return item_; }
  // What Create mesh runs.
  volume::VolumeMeshParams params() const;
  void create_mesh();

  QComboBox* axis_combo() const { return axis_; }
  QSlider* slice_slider() const { return slice_; }
  QListWidget* label_list() const { return labels_; }
  QDoubleSpinBox* isovalue_spin() const { return isovalue_; }
  QDoubleSpinBox* facet_size_spin() const { return facet_size_; }
  QDoubleSpinBox* facet_distance_spin() const { return facet_distance_; }
  QDoubleSpinBox* cell_size_spin() const { return cell_size_; }
  QDoubleSpinBox* min_dihedral_spin() const { return min_dihedral_; }
  QComboBox* method_combo() const { return method_; }
  QDoubleSpinBox* threshold_spin() const { return threshold_; }
  QSpinBox* thinning_spin() const { return thinning_; }
  QCheckBox* show_important_check() const { return show_important_; }
  QLabel* marks_label() const { return marks_label_; }
  QPushButton* create_button() const { return create_; }
  QTableWidget* report_table() const { return report_; }
  QLabel* summary_label() const { return summary_; }

 signals:
  void message(const QString& text);

 private:
  void show_slice();
  void labels_changed();
  void method_changed();  // show_method, then the slice (its marks follow the method)
  void show_method();     // the method's options shown, the others hidden
  // The region codes the thesis method's important voxels are computed on (the labels ticked, or
  // the voxels above the isovalue), made when first needed after a change; null: none (an error
  // in the choices, shown in marks_label_).
  const volume::Volume* codes();
  void show_report(const volume::VolumeMeshReport& report, ItemId mesh);
  Document* doc_;
  Operations* ops_;
  Scene* scene_;
  ItemId item_ = 0;
  QLabel *title_, *slice_label_, *summary_;
  QComboBox* axis_;
  QSlider* slice_;
  QListWidget* labels_;
  QDoubleSpinBox *isovalue_, *facet_size_, *facet_distance_, *cell_size_, *min_dihedral_;
  QPushButton* create_;
  QComboBox* method_;
  QDoubleSpinBox* threshold_;
  QSpinBox* thinning_;
  QCheckBox* show_important_;
  QLabel* marks_label_;
  QGroupBox *criteria_box_, *thesis_box_;
  std::optional<volume::Volume> codes_;
  double value_min_ = 0, value_max_ = 0;  // the selected image's value range (for the threshold's scale)
  bool codes_stale_ = true;
  QString codes_error_;  // why the codes could not be made (shown while the choice stands)
  QTableWidget* report_;
  QWidget *labels_box_, *isovalue_row_;
  // The last report of each volume item (shown again when it is selected again).
  std::map<ItemId, std::shared_ptr<const volume::VolumeMeshReport>> reports_;
  // Each volume item's choices (labels left out, criteria, isovalue), kept while another item is
  // selected: the slice keeps drawing the labels left out grey, so the list must say so too.
  struct Choices {
    std::vector<std::int64_t> off;
    double facet_size = 0, facet_distance = 0, cell_size = 0, min_dihedral = 20, isovalue = 0, threshold = 4;
    int method = 0, thinning = 0;
  };
  std::map<ItemId, Choices> choices_;
  void remember();
};

}  // namespace amesh::app
