#pragma once

#include <QWidget>
#include <cstddef>

#include "session/snapshot.h"

class QLabel;
class QSlider;
class QToolButton;

namespace lidarmap::app {

// The controls of a recording being replayed: play/pause, step (one scan), a seek slider over
// the recording's scans, and the time and progress ("12.3 s / 60.0 s · scan 615 of 3001"). It
// shows the snapshot's ReplayStatus and asks through its signals; the window forwards them to
// the worker. While the user drags the slider, snapshots do not move it.
class ReplayControls : public QWidget {
  Q_OBJECT

 public:
  explicit ReplayControls(QWidget* parent = nullptr);

  void showReplay(const session::ReplayStatus& replay);
  bool paused() const { return paused_; }
  // Where the slider is (a scan index) and the time text.
  int sliderValue() const;
  QString timeText() const;
  QToolButton* playButton() const { return play_button_; }
  QToolButton* stepButton() const { return step_button_; }
  QSlider* slider() const { return slider_; }

 signals:
  void pauseRequested(bool paused);
  void stepRequested();
  void seekRequested(quint64 index);

 private:
  void setPausedLook(bool paused);

  QToolButton* play_button_ = nullptr;
  QToolButton* step_button_ = nullptr;
  QSlider* slider_ = nullptr;
  QLabel* time_label_ = nullptr;
  bool paused_ = false;
  double duration_ = 0.0;
  std::size_t size_ = 0;
};

}  // namespace lidarmap::app
