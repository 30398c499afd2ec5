// MainWindow's File > Export and File > Import Map as Static Layer.

#include <QAction>
#include <QDateTime>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QImageWriter>
#include <QMenu>
#include <QSaveFile>
#include <QStatusBar>

#include "costmap_panel.h"
#include "export_task.h"
#include "main_window.h"
#include "map_view.h"
#include "measure_panel.h"
#include "session/costmap_export.h"
#include "session/map_image.h"

namespace lidarmap::app {

namespace {

QString stamp() { return QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss")); }

QString withSuffix(QString path, const QString& suffix, const QStringList& accepted) {
  if (!accepted.contains(QFileInfo(path).suffix().toLower())) path += QLatin1Char('.') + suffix;
  return path;
}

}  // namespace

void MainWindow::createExportMenu(QMenu* file) {
  QMenu* exp = file->addMenu(tr("&Export"));
  exp->setObjectName(QStringLiteral("exportMenu"));
  const auto add = [this, exp](const QString& text, const QString& name, const QString& tip,
                               auto slot) {
    QAction* a = exp->addAction(text);
    a->setObjectName(name);
    a->setToolTip(tip);
    connect(a, &QAction::triggered, this, slot);
    return a;
  };
  add(tr("Map (trinary PGM)\u2026"), QStringLiteral("exportMapTrinary"),
      tr("free 254, occupied 0, unknown 205, as map_server saves"),
      [this] { exportMapDialog(io::MapMode::kTrinary); });
  add(tr("Map (scale PNG)\u2026"), QStringLiteral("exportMapScale"),
      tr("occupancy as grey levels, unknown transparent"),
      [this] { exportMapDialog(io::MapMode::kScale); });
  add(tr("Map (raw PGM)\u2026"), QStringLiteral("exportMapRaw"),
      tr("the occupancy percent as the pixel value, unknown 255"),
      [this] { exportMapDialog(io::MapMode::kRaw); });
  exp->addSeparator();
  add(tr("Costmap Layers\u2026"), QStringLiteral("exportCostmap"),
      tr("static, obstacle, inflation and master as raw PGM + YAML and colour PNG"),
      [this] { exportCostmapDialog(); });
  add(tr("Map View as PNG\u2026"), QStringLiteral("exportView"),
      tr("the map view as it is on screen"), [this] { exportViewDialog(); });
  add(tr("Measurements (CSV)\u2026"), QStringLiteral("exportMeasurements"),
      tr("the Measurements dock's list with values and uncertainties"), [this] {
        if (measure_panel_) measure_panel_->exportCsvDialog();
      });
  QAction* import = file->addAction(tr("&Import Map as Static Layer\u2026"));
  import->setObjectName(QStringLiteral("importStaticMap"));
  import->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_I));
  import->setToolTip(tr("Load a map_server map (YAML) and use it as the costmap's static layer"));
  connect(import, &QAction::triggered, this, &MainWindow::importStaticMapDialog);
  createEditFileActions(file, exp);
}

QString MainWindow::exportDirectory() const {
  return last_map_dir_.isEmpty() ? QDir::homePath() : last_map_dir_;
}

void MainWindow::finishExport(const QString& what, const QString& path, const QString& error) {
  const bool ok = error.isEmpty();
  const bool cancelled = error == QLatin1String(kCancelledError);
  const QString where = QDir::toNativeSeparators(path);
  QString message = ok ? tr("Exported %1 to %2").arg(what, where) : error;
  if (ok) {
    statusBar()->showMessage(message, 10000);
  } else if (cancelled) {
    message = tr("Export of the %1 to %2 cancelled: nothing was written.").arg(what, where);
    statusBar()->showMessage(message, 10000);
    postMessage(MessageSeverity::kInfo, tr("Export"), message,
                tr("The files that were there before are unchanged."));
  } else {
    statusBar()->showMessage(tr("Export failed: %1").arg(error), 10000);
    postMessage(MessageSeverity::kError, tr("Export"),
                tr("The %1 could not be exported to %2: %3").arg(what, where, error),
                hintFor(QStringLiteral("Export"), error));
  }
  emit exportFinished(what, path, ok, message);
}

void MainWindow::exportMapTo(const QString& yaml_path, io::MapMode mode) {
  const QString what = tr("map");
  const std::shared_ptr<const session::MapImage> map = map_view_->map();
  if (!map) {
    finishExport(what, yaml_path, tr("there is no map yet: connect a source or open a recording"));
    return;
  }
  io::MapSaveOptions options;
  options.mode = mode;
  options.image_format = mode == io::MapMode::kScale ? "png" : "pgm";
  const std::string path = yaml_path.toStdString();
  ExportTask::run(
      this, what,
      [map, options, path](const ProgressCallback& progress) {
        const io::OccupancyMap grid = session::cropToKnown(*map, session::kSavedMapMargin);
        return io::saveMap(grid, path, options, progress);
      },
      [this, what, yaml_path](const QString& error, bool) {
        finishExport(what, yaml_path, error);
      });
}

void MainWindow::exportCostmapTo(const QString& directory) {
  const QString what = tr("costmap layers");
  const std::shared_ptr<const session::CostmapImages> costmap =
      snapshot_ ? snapshot_->costmap : nullptr;
  if (!costmap) {
    finishExport(what, directory, tr("there is no costmap yet"));
    return;
  }
  const std::string dir = directory.toStdString();
  ExportTask::run(
      this, what,
      [costmap, dir](const ProgressCallback& progress) {
        return session::exportCostmapImages(*costmap, dir, progress);
      },
      [this, what, directory](const QString& error, bool) {
        finishExport(what, directory, error);
      });
}

void MainWindow::exportViewTo(const QString& png_path) {
  const QString what = tr("map view");
  const QImage image = map_view_->grab().toImage();
  // QSaveFile: a temporary file next to the target, renamed into place on commit.
  QSaveFile file(png_path);
  QString error;
  if (!file.open(QIODevice::WriteOnly)) {
    error = file.errorString();
  } else {
    QImageWriter writer(&file, "png");
    if (!writer.write(image)) {
      error = writer.errorString();
      file.cancelWriting();
    } else if (!file.commit()) {
      error = file.errorString();
    }
  }
  finishExport(what, png_path, error);
}

void MainWindow::exportMapDialog(io::MapMode mode) {
  const QString mode_name = QString::fromLatin1(io::formatMapMode(mode));
  const QString suggested =
      QDir(exportDirectory()).filePath(QStringLiteral("map-%1-%2.yaml").arg(mode_name, stamp()));
  QString path = QFileDialog::getSaveFileName(this, tr("Export Map (%1)").arg(mode_name), suggested,
                                              tr("map_server maps (*.yaml *.yml)"));
  if (path.isEmpty()) return;
  path = withSuffix(path, QStringLiteral("yaml"), {QStringLiteral("yaml"), QStringLiteral("yml")});
  last_map_dir_ = QFileInfo(path).absolutePath();
  exportMapTo(path, mode);
}

void MainWindow::exportCostmapDialog() {
  const QString dir =
      QFileDialog::getExistingDirectory(this, tr("Export Costmap Layers into"), exportDirectory());
  if (dir.isEmpty()) return;
  last_map_dir_ = dir;
  exportCostmapTo(dir);
}

void MainWindow::exportViewDialog() {
  QString path = QFileDialog::getSaveFileName(
      this, tr("Export Map View"),
      QDir(exportDirectory()).filePath(QStringLiteral("map-view-%1.png").arg(stamp())),
      tr("PNG images (*.png)"));
  if (path.isEmpty()) return;
  path = withSuffix(path, QStringLiteral("png"), {QStringLiteral("png")});
  last_map_dir_ = QFileInfo(path).absolutePath();
  exportViewTo(path);
}

void MainWindow::importStaticMap(const QString& yaml_path) {
  statusBar()->showMessage(
      tr("Loading %1 as the static layer\u2026").arg(QDir::toNativeSeparators(yaml_path)));
  MappingWorker* worker = worker_;
  QMetaObject::invokeMethod(
      worker_, [worker, yaml_path] { worker->importStaticMap(yaml_path); }, Qt::QueuedConnection);
}

void MainWindow::importStaticMapDialog() {
  const QString path =
      QFileDialog::getOpenFileName(this, tr("Import Map as Static Layer"), exportDirectory(),
                                   tr("map_server maps (*.yaml *.yml)"));
  if (path.isEmpty()) return;
  last_map_dir_ = QFileInfo(path).absolutePath();
  importStaticMap(path);
}

void MainWindow::onStaticMapImported(const QString& yaml_path, bool ok, const QString& message) {
  if (ok) {
    statusBar()->showMessage(message, 10000);
    map_view_->setCostLayerVisible(session::CostLayer::kStatic, true);
    costmap_panel_->setLayerChecked(session::CostLayer::kStatic, true);
  } else {
    statusBar()->showMessage(tr("The map was not imported: %1").arg(message), 10000);
    postMessage(MessageSeverity::kError, tr("Import"),
                tr("%1 could not be used as the static layer: %2")
                    .arg(QDir::toNativeSeparators(yaml_path), message),
                hintFor(QStringLiteral("Import"), message));
  }
  emit staticMapImported(yaml_path, ok, message);
}

}  // namespace lidarmap::app
