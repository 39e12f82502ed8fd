// The Refinement panel's form: the mesh's row, the target (a measure below a threshold with up to
// two further bounds, or classes at a degree and above), the boundary policy, the strategy and its
// limits. It gives the refine::RefineParams its widgets show and shows given ones; the panel
// (app/refine_panel.h) keeps the session, the actions and the charts.
#pragma once

#include <QWidget>

#include "core/measures.h"
#include "core/refine/refine.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QListWidget;
class QSpinBox;

namespace amesh::app {

class RefineForm : public QWidget {
  Q_OBJECT
 public:
  explicit RefineForm(QWidget* parent = nullptr);

  refine::RefineParams params() const;
  // Shows `params` in the widgets; restoring() is true meanwhile (their change signals then say
  // nothing was chosen by hand).
  void set_params(const refine::RefineParams& params);
  bool restoring() const { return restoring_; }
  // Whether the target is cells of chosen classes (else a measure below a threshold).
  bool class_target() const;
  // The mesh's row.
  void set_mesh_text(const QString& text);
  // Refills the classes list with those of `cell_dimension` (not round), without itemChanged: the
  // classes checked before stay checked; the first time, sliver (3) or dagger (2).
  void fill_classes(int cell_dimension);
  // The rows of the target's kind shown, the others hidden.
  void update_target_widgets();
  // Every setting enabled or not (the mesh's row stays as it is).
  void set_editable(bool editable);

  QDoubleSpinBox* threshold_spin() const { return threshold_; }
  // The further bounds' rows (k = 0, 1): on, measure, threshold.
  QCheckBox* also_check(int k) const { return also_[k].on; }
  QComboBox* also_measure(int k) const { return also_[k].measure; }
  QDoubleSpinBox* also_threshold(int k) const { return also_[k].threshold; }

 signals:
  // The target or the boundary policy may have changed (the target's kind, measure, threshold,
  // minimum degree, boundary, a further bound); also while restoring().
  void target_changed();
  // A class was checked or unchecked (fill_classes says nothing).
  void classes_changed();
  // A measure chosen by hand (not while restoring()): the before/after view may follow it.
  void measure_chosen(QualityMeasure measure);

 private:
  void build_target_rows();
  void build_also_row(int k);
  void build_limit_rows();
  void connect_widgets();

  // Set while set_params fills the widgets.
  bool restoring_ = false;
  QFormLayout* form_;
  QLabel* item_label_;
  QComboBox *target_kind_, *measure_, *boundary_, *strategy_;
  QDoubleSpinBox *threshold_, *min_degree_, *time_limit_, *growth_;
  QSpinBox* iterations_;
  QListWidget* classes_;
  QCheckBox* insertion_;
  // Further bounds every cell must meet as well (refine::Target::also), two at most.
  struct AlsoRow {
    QWidget* row;
    QCheckBox* on;
    QComboBox* measure;
    QDoubleSpinBox* threshold;
  };
  AlsoRow also_[2];
};

}  // namespace amesh::app
