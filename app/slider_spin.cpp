#include "app/slider_spin.h"

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QSlider>
#include <QSpinBox>

#include <algorithm>
#include <cmath>

namespace amesh::app {

SliderSpin::SliderSpin(Values values, Scale scale, QWidget* parent)
    : QWidget(parent), scale_(scale), slider_(new QSlider(Qt::Horizontal, this)) {
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(0, 0, 0, 0);
  row->addWidget(slider_, 1);
  if (values == Values::Integer) {
    int_spin_ = new QSpinBox(this);
    connect(int_spin_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int v) { on_spin_changed(v); });
    row->addWidget(int_spin_);
  } else {
    double_spin_ = new QDoubleSpinBox(this);
    connect(double_spin_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &SliderSpin::on_spin_changed);
    row->addWidget(double_spin_);
  }
  connect(slider_, &QSlider::valueChanged, this, &SliderSpin::on_slider_moved);
  connect(slider_, &QSlider::sliderPressed, this, &SliderSpin::slider_pressed);
  connect(slider_, &QSlider::sliderReleased, this, &SliderSpin::slider_released);
  if (scale_ == Scale::Log) {
    set_log_range(log_low_, log_high_, log_positions_);
  } else {
    apply_range(minimum(), maximum());
  }
}

double SliderSpin::value() const { return int_spin_ ? int_spin_->value() : double_spin_->value(); }

void SliderSpin::set_value(double v) {
  write_spin(v);
  place_slider();  // (also when the value stayed: the slider may have been between two values)
}

void SliderSpin::set_range(double min, double max) { apply_range(min, max); }

void SliderSpin::set_minimum(double min) { apply_range(min, std::max(min, maximum())); }

double SliderSpin::minimum() const { return int_spin_ ? int_spin_->minimum() : double_spin_->minimum(); }

double SliderSpin::maximum() const { return int_spin_ ? int_spin_->maximum() : double_spin_->maximum(); }

void SliderSpin::set_single_step(double step) {
  if (int_spin_) {
    int_spin_->setSingleStep(static_cast<int>(std::lround(step)));
    step_ = int_spin_->singleStep();
  } else {
    double_spin_->setSingleStep(step);
    step_ = step;
  }
  if (scale_ == Scale::Linear) apply_range(minimum(), maximum());
}

void SliderSpin::set_decimals(int decimals) {
  if (double_spin_) double_spin_->setDecimals(decimals);
}

void SliderSpin::set_suffix(const QString& suffix) {
  if (int_spin_) {
    int_spin_->setSuffix(suffix);
  } else {
    double_spin_->setSuffix(suffix);
  }
}

void SliderSpin::set_group_separator_shown(bool shown) {
  if (int_spin_) {
    int_spin_->setGroupSeparatorShown(shown);
  } else {
    double_spin_->setGroupSeparatorShown(shown);
  }
}

void SliderSpin::set_slider_tooltip(const QString& tip) { slider_->setToolTip(tip); }

void SliderSpin::set_log_range(double low, double high, int positions) {
  log_low_ = low;
  log_high_ = high;
  log_positions_ = positions;
  if (scale_ != Scale::Log) return;
  const bool was = syncing_;
  syncing_ = true;
  slider_->setRange(0, positions);
  syncing_ = was;
  place_slider();
}

double SliderSpin::value_at(int position) const {
  if (scale_ == Scale::Linear) return position * step_;
  const double v = log_low_ * std::pow(log_high_ / log_low_,
                                       std::clamp(position, 0, log_positions_) / static_cast<double>(log_positions_));
  return int_spin_ ? static_cast<double>(std::llround(v)) : v;
}

int SliderSpin::position_of(double v) const {
  if (scale_ == Scale::Linear) return static_cast<int>(std::lround(v / step_));
  const double x = std::clamp(v, log_low_, log_high_);
  return static_cast<int>(std::lround(log_positions_ * std::log(x / log_low_) / std::log(log_high_ / log_low_)));
}

void SliderSpin::on_slider_moved(int position) {
  if (syncing_) return;
  set_spin_silently(value_at(position));
  emit value_changed(value());
}

void SliderSpin::on_spin_changed(double v) {
  if (syncing_) return;
  place_slider();
  emit value_changed(v);
}

void SliderSpin::write_spin(double v) {
  if (int_spin_) {
    int_spin_->setValue(static_cast<int>(std::lround(std::clamp(v, minimum(), maximum()))));
  } else {
    double_spin_->setValue(v);
  }
}

void SliderSpin::set_spin_silently(double v) {
  const bool was = syncing_;
  syncing_ = true;
  write_spin(v);
  syncing_ = was;
}

void SliderSpin::place_slider() {
  const bool was = syncing_;
  syncing_ = true;
  slider_->setValue(position_of(value()));
  syncing_ = was;
}

void SliderSpin::apply_range(double min, double max) {
  const double before = value();
  const bool was = syncing_;
  syncing_ = true;
  if (int_spin_) {
    int_spin_->setRange(static_cast<int>(std::lround(min)), static_cast<int>(std::lround(max)));
  } else {
    double_spin_->setRange(min, max);
  }
  if (scale_ == Scale::Linear)
    slider_->setRange(static_cast<int>(std::lround(min / step_)), static_cast<int>(std::lround(max / step_)));
  syncing_ = was;
  place_slider();
  if (value() != before) emit value_changed(value());
}

}  // namespace amesh::app
