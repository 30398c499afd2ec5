#pragma once

#include <QLabel>
#include <QString>

namespace lidarmap::app {

// A one-line label that shows as much of its text as fits, with an ellipsis, instead of clipping
// it; the whole text is its tooltip when it does not fit. For the status bar, whose permanent
// widgets leave the first label whatever width is left.
class ElidedLabel : public QLabel {
  Q_OBJECT

 public:
  explicit ElidedLabel(QWidget* parent = nullptr);

  void setFullText(const QString& text);
  QString fullText() const { return full_text_; }

  QSize minimumSizeHint() const override;
  QSize sizeHint() const override;

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  void elide();

  QString full_text_;
};

}  // namespace lidarmap::app
