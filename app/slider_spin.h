// A slider and a spin box beside it that always show the same value: the slider for quick
// drags, the spin box for exact values. The slider maps its positions linearly (one position per
// single step of the spin box) or logarithmically (between two values over a fixed number of
// positions). The spin box holds integers (a QSpinBox) or decimals (a QDoubleSpinBox); it keeps
// Qt's keyboard tracking (every valid keystroke is a change).
#pragma once

#include <QWidget>

class QDoubleSpinBox;
class QSlider;
class QSpinBox;

namespace amesh::app {

class SliderSpin : public QWidget {
  Q_OBJECT
 public:
  enum class Values { Integer, Decimal };
  enum class Scale { Linear, Log };

  SliderSpin(Values values, Scale scale, QWidget* parent = nullptr);

  // The spin box's value. set_value clamps and rounds it as the spin box does and moves the
  // slider to it; value_changed follows when the spin box's value changed.
  double value() const;
  void set_value(double v);

  // The spin box's range (on a linear scale the slider's too); value_changed follows when the
  // range moved the value.
  void set_range(double min, double max);
  void set_minimum(double min);
  double minimum() const;
  double maximum() const;
  // The spin box's step (integers are rounded); on a linear scale also one slider position.
  void set_single_step(double step);
  // Decimals of a decimal spin box (ignored for integers).
  void set_decimals(int decimals);
  void set_suffix(const QString& suffix);
  void set_group_separator_shown(bool shown);
  // The tooltip of the slider (the spin box keeps none).
  void set_slider_tooltip(const QString& tip);

  // The log scale: `positions` slider positions from `low` (position 0) to `high` (low > 0,
  // high > low). The slider moves to the current value on the new scale, silently.
  void set_log_range(double low, double high, int positions = 1000);
  // The slider's mapping: the value at a position (integers are rounded) and the position of a value.
  double value_at(int position) const;
  int position_of(double v) const;

  // The inner widgets (for tests and for a form's accessors): spin_box() is null for decimals,
  // double_spin_box() for integers.
  QSlider* slider() const { return slider_; }
  QSpinBox* spin_box() const { return int_spin_; }
  QDoubleSpinBox* double_spin_box() const { return double_spin_; }

 signals:
  // The user moved the slider (also when the value stays the same) or the spin box's value changed.
  void value_changed(double value);
  // The slider's handle was pressed and released: a drag (for one undo step per drag).
  void slider_pressed();
  void slider_released();

 private:
  void on_slider_moved(int position);
  void on_spin_changed(double v);
  // The spin box's value (an integer one's clamped and rounded first), and the same without
  // feedback to the slider.
  void write_spin(double v);
  void set_spin_silently(double v);
  // Moves the slider to the spin box's value without feedback to the spin box.
  void place_slider();
  // The slider's range of a linear scale from the spin box's; then the slider follows the value.
  void apply_range(double min, double max);

  Scale scale_;
  QSlider* slider_;
  QSpinBox* int_spin_ = nullptr;
  QDoubleSpinBox* double_spin_ = nullptr;
  double step_ = 1;
  double log_low_ = 1, log_high_ = 10;
  int log_positions_ = 1000;
  bool syncing_ = false;  // one of the pair is being set from the other
};

}  // namespace amesh::app
