#pragma once

#include <QString>
#include <QWidget>
#include <memory>

#include "geometry/point_cloud.h"
#include "session/snapshot.h"

class QComboBox;
class QLabel;
class QPushButton;

namespace lidarmap::widgets {
class PointCloudView;
}

namespace lidarmap::app {

// The 3D View dock: the registered scans as a point cloud (widgets::PointCloudView), a colour
// mode (height, time, intensity), Reset Camera, Export PCD and a read-out of the cloud's size and
// of the returns the voxel filter merged and the cap dropped. It takes the snapshot's cloud (a
// shared immutable copy) and writes PCD files off the GUI thread.
class PointCloudPanel : public QWidget {
  Q_OBJECT

 public:
  explicit PointCloudPanel(QWidget* parent = nullptr);

  void showSnapshot(const session::Snapshot& snapshot);
  widgets::PointCloudView* view() const { return view_; }
  QComboBox* colorBox() const { return color_box_; }
  // The newest cloud received (null before the first).
  const std::shared_ptr<const PointCloud>& cloud() const { return cloud_; }
  QString statusText() const;

  // Writes the newest cloud as a binary PCD on the thread pool, with a progress dialog whose
  // Cancel leaves no file (ExportTask); answers with pcdExported (error "cancelled" then).
  void exportPcdTo(const QString& path);
  // Asks for a file name, then exportPcdTo.
  void exportPcdDialog();

 signals:
  // `error` is empty on success.
  void pcdExported(const QString& path, const QString& error);

 private:
  widgets::PointCloudView* view_ = nullptr;
  QComboBox* color_box_ = nullptr;
  QPushButton* export_button_ = nullptr;
  QLabel* status_label_ = nullptr;
  std::shared_ptr<const PointCloud> cloud_;
  QString last_dir_;
};

}  // namespace lidarmap::app
