#pragma once

#include <QImage>
#include <QString>
#include <QWidget>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "geometry/point_cloud.h"

class QLabel;
class QTimer;
class QVBoxLayout;

namespace lidarmap::widgets {

// What colours the points of a PointCloudView.
enum class CloudColor { kHeight, kTime, kIntensity };

// The registered scans as a 3D point cloud (VTK), map frame: x right, y up in the map, z the
// cloud's z (see session::PointCloudOptions: time stacked as height, or flat). The points are
// coloured by height, time or intensity on a blue-to-red scale with a legend (scalar bar).
// Mouse: VTK's trackball camera (left drag rotates, right drag or wheel zooms, middle pans).
//
// setCloud() returns at once: the view keeps the newest cloud and takes it at most every
// kUpdateInterval (stretched to 4x the last update's time for huge clouds on slow OpenGL),
// appending only the points it has not shown yet (the cloud grows; a new epoch,
// i.e. a map reset, starts it afresh). The VTK widget (an OpenGL widget) is created only when the
// view is first shown, so a hidden 3D dock costs nothing and keeps the window off OpenGL
// composition. Include no VTK header here: point_cloud_view.cpp is the only VTK file.
class PointCloudView : public QWidget {
  Q_OBJECT

 public:
  static constexpr int kUpdateInterval = 250;  // ms between updates from new clouds (<= 4 Hz)

  explicit PointCloudView(QWidget* parent = nullptr);
  ~PointCloudView() override;

  // Shows `cloud` (null clears the view) at the next update.
  void setCloud(std::shared_ptr<const PointCloud> cloud);
  void setColorMode(CloudColor mode);
  CloudColor colorMode() const { return mode_; }
  // Views the whole cloud from the default oblique angle (south-west, above). Until the user
  // moves the camera (a click or the wheel in the view) the view keeps fitting the growing cloud
  // this way; resetCamera() returns to that.
  void resetCamera();
  bool followsCloud() const { return !user_camera_; }

  // What is shown, for tests and the panel's read-out.
  std::size_t shownPoints() const { return shown_; }
  uint64_t updates() const { return updates_; }  // clouds taken into the view so far
  // Wall time of the slowest update so far (appending points, rendering), ms.
  double maxUpdateMs() const { return max_update_ms_; }
  // The legend's range (the colour scale's low and high values) and its title.
  std::array<double, 2> colorRange() const;
  QString legendTitle() const;
  // x min, x max, y min, y max, z min, z max of the shown points (zeros when empty).
  std::array<double, 6> shownBounds() const;
  bool hasRenderer() const;  // the VTK widget exists (the view has been shown)
  // The rendered 3D view as an image (null before the view was shown).
  QImage renderImage();

 public slots:
  // Makes the VTK view when some of this widget is on screen (e.g. its dock's tab was raised:
  // connect QDockWidget::visibilityChanged here), and takes the newest cloud.
  void activateIfSeen();

 signals:
  void cloudShown(std::size_t points);

 protected:
  void showEvent(QShowEvent* event) override;
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  struct Vtk;
  void ensureVtk();
  void applyCloud();
  void applyColor();
  void render();
  void fitCamera();

  std::unique_ptr<Vtk> vtk_;
  QVBoxLayout* layout_ = nullptr;
  QLabel* placeholder_ = nullptr;
  QTimer* timer_ = nullptr;
  std::shared_ptr<const PointCloud> pending_;
  std::shared_ptr<const PointCloud> shown_cloud_;
  std::size_t shown_ = 0;
  uint64_t shown_epoch_ = 0;
  uint64_t updates_ = 0;
  double max_update_ms_ = 0.0;
  CloudColor mode_ = CloudColor::kHeight;
  bool user_camera_ = false;
  // Running ranges of the shown points: z, time, intensity.
  std::array<float, 2> range_[3] = {{0, 0}, {0, 0}, {0, 0}};
};

}  // namespace lidarmap::widgets
