#include "elided_label.h"

#include <QFontMetrics>
#include <QResizeEvent>

namespace lidarmap::app {

ElidedLabel::ElidedLabel(QWidget* parent) : QLabel(parent) {
  setTextFormat(Qt::PlainText);
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
}

void ElidedLabel::setFullText(const QString& text) {
  if (text == full_text_) return;
  full_text_ = text;
  elide();
}

QSize ElidedLabel::minimumSizeHint() const {
  return {fontMetrics().horizontalAdvance(QStringLiteral("\u2026")) + 16,
          QLabel::minimumSizeHint().height()};
}

QSize ElidedLabel::sizeHint() const {
  return {fontMetrics().horizontalAdvance(full_text_) + 16, QLabel::sizeHint().height()};
}

void ElidedLabel::resizeEvent(QResizeEvent* event) {
  QLabel::resizeEvent(event);
  elide();
}

void ElidedLabel::elide() {
  const int room = contentsRect().width();
  const QString shown = fontMetrics().elidedText(full_text_, Qt::ElideMiddle, room);
  if (shown != text()) setText(shown);
  setToolTip(shown == full_text_ ? QString() : full_text_);
}

}  // namespace lidarmap::app
