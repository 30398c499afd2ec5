#include "view_transform.h"

#include <algorithm>
#include <cmath>

namespace lidarmap::widgets {

ViewTransform::ViewTransform(double min_scale, double max_scale, double scale)
    : min_scale_(min_scale),
      max_scale_(max_scale),
      scale_(std::clamp(scale, min_scale, max_scale)) {}

double ViewTransform::clampScale(double scale) const {
  return std::clamp(scale, min_scale_, max_scale_);
}

QPointF ViewTransform::toWidget(const QPointF& plane, const QSizeF& viewport) const {
  return {viewport.width() / 2.0 + (plane.x() - centre_.x()) * scale_,
          viewport.height() / 2.0 - (plane.y() - centre_.y()) * scale_};
}

QPointF ViewTransform::toPlane(const QPointF& w, const QSizeF& viewport) const {
  return {centre_.x() + (w.x() - viewport.width() / 2.0) / scale_,
          centre_.y() - (w.y() - viewport.height() / 2.0) / scale_};
}

bool ViewTransform::zoomAbout(const QPointF& pos, double factor, const QSizeF& viewport) {
  const double next = clampScale(scale_ * factor);
  if (next == scale_) return false;
  const QPointF plane = toPlane(pos, viewport);
  scale_ = next;
  centre_ = QPointF(plane.x() - (pos.x() - viewport.width() / 2.0) / scale_,
                    plane.y() + (pos.y() - viewport.height() / 2.0) / scale_);
  auto_fit_ = false;
  return true;
}

double ViewTransform::wheelFactor(int angle_delta) {
  return angle_delta == 0 ? 1.0 : std::pow(kWheelStep, angle_delta / 120.0);
}

void ViewTransform::panBy(const QPointF& delta) {
  centre_ += QPointF(-delta.x() / scale_, delta.y() / scale_);
  auto_fit_ = false;
}

void ViewTransform::setView(double scale, const QPointF& centre) {
  scale_ = clampScale(scale);
  centre_ = centre;
}

double ViewTransform::fitScale(const QSizeF& extent, const QSizeF& room) const {
  return clampScale(std::min(room.width() / extent.width(), room.height() / extent.height()));
}

void ViewTransform::beginDrag(const QPointF& pos) {
  dragging_ = true;
  drag_last_ = pos;
}

bool ViewTransform::dragTo(const QPointF& pos) {
  if (!dragging_) return false;
  const QPointF delta = pos - drag_last_;
  drag_last_ = pos;
  if (delta.isNull()) return false;
  panBy(delta);
  return true;
}

bool ViewTransform::endDrag() {
  const bool was = dragging_;
  dragging_ = false;
  return was;
}

double ViewTransform::niceStep(double min_value) {
  const double p = std::pow(10.0, std::floor(std::log10(std::max(min_value, 1e-6))));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= min_value) return m * p;
  }
  return 10.0 * p;
}

}  // namespace lidarmap::widgets
