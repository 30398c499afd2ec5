#include "point_cloud_panel.h"

#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QLocale>
#include <QPointer>
#include <QPushButton>
#include <QVBoxLayout>

#include "export_task.h"
#include "io/pcd_file.h"
#include "point_cloud_view.h"

namespace lidarmap::app {

using widgets::CloudColor;

PointCloudPanel::PointCloudPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel(tr("Colour by"), this));
  color_box_ = new QComboBox(this);
  color_box_->setObjectName(QStringLiteral("cloudColorBox"));
  color_box_->addItem(tr("Height"), static_cast<int>(CloudColor::kHeight));
  color_box_->addItem(tr("Time"), static_cast<int>(CloudColor::kTime));
  color_box_->addItem(tr("Intensity (RSSI)"), static_cast<int>(CloudColor::kIntensity));
  color_box_->setToolTip(
      tr("Height is the cloud's z: the scans stacked by time (0.05 m per second) above the "
         "scan plane"));
  bar->addWidget(color_box_);
  auto* reset = new QPushButton(tr("Reset Camera"), this);
  reset->setObjectName(QStringLiteral("cloudResetCamera"));
  bar->addWidget(reset);
  bar->addStretch(1);
  export_button_ = new QPushButton(tr("Export PCD\u2026"), this);
  export_button_->setObjectName(QStringLiteral("cloudExportPcd"));
  bar->addWidget(export_button_);
  layout->addLayout(bar);
  view_ = new widgets::PointCloudView(this);
  view_->setObjectName(QStringLiteral("pointCloudView"));
  layout->addWidget(view_, 1);
  status_label_ = new QLabel(tr("No cloud yet"), this);
  status_label_->setObjectName(QStringLiteral("cloudStatus"));
  layout->addWidget(status_label_);

  connect(color_box_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this](int i) {
    view_->setColorMode(static_cast<CloudColor>(color_box_->itemData(i).toInt()));
  });
  connect(reset, &QPushButton::clicked, view_, &widgets::PointCloudView::resetCamera);
  connect(export_button_, &QPushButton::clicked, this, &PointCloudPanel::exportPcdDialog);
}

void PointCloudPanel::showSnapshot(const session::Snapshot& s) {
  if (s.cloud == cloud_) return;
  cloud_ = s.cloud;
  view_->setCloud(cloud_);
  if (!cloud_) {
    status_label_->setText(tr("No cloud yet"));
    return;
  }
  const QLocale l;
  QString text = tr("%1 points from %2 scans \u00b7 %3 merged (voxels)")
                     .arg(l.toString(static_cast<qulonglong>(cloud_->size())),
                          l.toString(static_cast<qulonglong>(cloud_->scans)),
                          l.toString(static_cast<qulonglong>(cloud_->merged)));
  if (cloud_->dropped > 0)
    text += tr(" \u00b7 %1 dropped (cap reached)")
                .arg(l.toString(static_cast<qulonglong>(cloud_->dropped)));
  if (!cloud_->has_intensity) text += tr(" \u00b7 no RSSI");
  status_label_->setText(text);
}

QString PointCloudPanel::statusText() const { return status_label_->text(); }

void PointCloudPanel::exportPcdDialog() {
  const QString dir = last_dir_.isEmpty() ? QDir::homePath() : last_dir_;
  QString path = QFileDialog::getSaveFileName(this, tr("Export Point Cloud"),
                                              QDir(dir).filePath(QStringLiteral("cloud.pcd")),
                                              tr("PCD point clouds (*.pcd)"));
  if (path.isEmpty()) return;
  if (QFileInfo(path).suffix().toLower() != QLatin1String("pcd")) path += QStringLiteral(".pcd");
  last_dir_ = QFileInfo(path).absolutePath();
  exportPcdTo(path);
}

void PointCloudPanel::exportPcdTo(const QString& path) {
  const std::shared_ptr<const PointCloud> cloud = cloud_;
  if (!cloud) {
    emit pcdExported(path, tr("there is no point cloud yet: map a recording or a live source"));
    return;
  }
  export_button_->setEnabled(false);
  const std::string file = path.toStdString();
  QPointer<PointCloudPanel> self(this);
  ExportTask::run(
      window(), tr("point cloud"),
      [cloud, file](const ProgressCallback& progress) {
        return io::writePcd(file, *cloud, progress);
      },
      [self, path](const QString& error, bool) {
        if (!self) return;
        self->export_button_->setEnabled(true);
        emit self->pcdExported(path, error);
      });
}

}  // namespace lidarmap::app
