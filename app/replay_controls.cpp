#include "replay_controls.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QStyle>
#include <QToolButton>
#include <algorithm>

namespace lidarmap::app {

namespace {

// "12.3 s" below a minute, else "m:ss".
QString clock(double s, double duration) {
  if (duration < 60.0) return QStringLiteral("%1 s").arg(s, 0, 'f', 1);
  const int total = static_cast<int>(s);
  return QStringLiteral("%1:%2").arg(total / 60).arg(total % 60, 2, 10, QLatin1Char('0'));
}

}  // namespace

ReplayControls::ReplayControls(QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(4, 0, 4, 0);
  play_button_ = new QToolButton(this);
  play_button_->setObjectName(QStringLiteral("replayPlayPause"));
  play_button_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Space));
  step_button_ = new QToolButton(this);
  step_button_->setObjectName(QStringLiteral("replayStep"));
  step_button_->setIcon(style()->standardIcon(QStyle::SP_MediaSkipForward));
  step_button_->setText(tr("Step"));
  step_button_->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  step_button_->setToolTip(tr("Pause and play one scan (Ctrl+.)"));
  step_button_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Period));
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setObjectName(QStringLiteral("replaySeek"));
  slider_->setMinimumWidth(240);
  slider_->setToolTip(
      tr("Seek in the recording; the map starts afresh at the new place (the mapper needs "
         "consecutive scans)"));
  time_label_ = new QLabel(this);
  time_label_->setObjectName(QStringLiteral("replayTime"));
  time_label_->setMinimumWidth(220);
  layout->addWidget(play_button_);
  layout->addWidget(step_button_);
  layout->addWidget(slider_, 1);
  layout->addWidget(time_label_);
  setPausedLook(false);

  connect(play_button_, &QToolButton::clicked, this, [this] {
    setPausedLook(!paused_);
    emit pauseRequested(paused_);
  });
  connect(step_button_, &QToolButton::clicked, this, [this] {
    setPausedLook(true);
    emit stepRequested();
  });
  // A seek when the drag ends, or at once for a click or a key (no drag).
  connect(slider_, &QSlider::sliderReleased, this,
          [this] { emit seekRequested(static_cast<quint64>(slider_->value())); });
  connect(slider_, &QSlider::valueChanged, this, [this](int v) {
    if (!slider_->isSliderDown()) emit seekRequested(static_cast<quint64>(v));
  });
}

void ReplayControls::setPausedLook(bool paused) {
  paused_ = paused;
  play_button_->setIcon(
      style()->standardIcon(paused ? QStyle::SP_MediaPlay : QStyle::SP_MediaPause));
  play_button_->setText(paused ? tr("Play") : tr("Pause"));
  play_button_->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  play_button_->setToolTip(paused ? tr("Play on (Ctrl+Space)") : tr("Pause the replay (Ctrl+Space)"));
}

void ReplayControls::showReplay(const session::ReplayStatus& r) {
  if (r.paused != paused_) setPausedLook(r.paused);
  duration_ = r.duration;
  size_ = r.size;
  if (!slider_->isSliderDown()) {
    const QSignalBlocker block(slider_);
    slider_->setRange(0, static_cast<int>(std::max<std::size_t>(1, r.size) - 1));
    slider_->setValue(static_cast<int>(std::min(r.index, r.size > 0 ? r.size - 1 : 0)));
  }
  time_label_->setText(tr("%1 / %2 \u00b7 scan %3 of %4")
                           .arg(clock(r.position, r.duration), clock(r.duration, r.duration))
                           .arg(std::min(r.index + 1, r.size))
                           .arg(r.size));
}

int ReplayControls::sliderValue() const { return slider_->value(); }

QString ReplayControls::timeText() const { return time_label_->text(); }

}  // namespace lidarmap::app
