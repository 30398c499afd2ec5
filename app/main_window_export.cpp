// MainWindow's File > Export and File > Import Map as Static Layer.

#include <QAction>
#include <QDateTime>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QImageWriter>
#include <QMenu>
#include <QMessageBox>
#include <QProgressDialog>
#include <QSaveFile>
#include <QStatusBar>
#include <QtConcurrent>

#include "costmap_panel.h"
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
}

QString MainWindow::exportDirectory() const {
  return last_map_dir_.isEmpty() ? QDir::homePath() : last_map_dir_;
}

void MainWindow::showError(const QString& title, const QString& text, const QString& details) {
  // Not modal for the application and not waited for: the GUI goes on painting.
  auto* box = new QMessageBox(QMessageBox::Warning, title, text, QMessageBox::Ok, this);
  box->setObjectName(QStringLiteral("exportError"));
  box->setInformativeText(details);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

void MainWindow::finishExport(const QString& what, const QString& path, const QString& error) {
  const bool ok = error.isEmpty();
  const QString where = QDir::toNativeSeparators(path);
  const QString message = ok ? tr("Exported %1 to %2").arg(what, where) : error;
  if (ok) {
    statusBar()->showMessage(message, 10000);
  } else {
    statusBar()->showMessage(tr("Export failed: %1").arg(error), 10000);
    showError(tr("Export"), tr("The %1 could not be exported to %2.").arg(what, where), error);
  }
  emit exportFinished(what, path, ok, message);
}

// Runs `work` (returning an error text, empty on success) on the thread pool; a busy dialog
// shows when it takes longer than half a second. The work holds its own copies of the data.
template <typename Work>
static void runExport(MainWindow* window, const QString& what, const QString& path, Work work,
                      std::function<void(const QString&)> done) {
  auto* watcher = new QFutureWatcher<QString>(window);
  auto* progress = new QProgressDialog(MainWindow::tr("Exporting the %1\u2026").arg(what),
                                       QString(), 0, 0, window);
  progress->setWindowTitle(MainWindow::tr("Export"));
  progress->setCancelButton(nullptr);  // a file half written is removed, not kept: no cancel
  progress->setMinimumDuration(500);
  progress->setWindowModality(Qt::WindowModal);
  progress->setValue(0);
  QObject::connect(watcher, &QFutureWatcher<QString>::finished, window,
                   [watcher, progress, done, path] {
                     progress->reset();
                     progress->deleteLater();
                     done(watcher->result());
                     watcher->deleteLater();
                   });
  watcher->setFuture(QtConcurrent::run(std::move(work)));
  (void)path;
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
  runExport(
      this, what, yaml_path,
      [map, options, path]() -> QString {
        const io::OccupancyMap grid = session::cropToKnown(*map, session::kSavedMapMargin);
        const Status s = io::saveMap(grid, path, options);
        return s ? QString() : QString::fromStdString(s.error());
      },
      [this, what, yaml_path](const QString& error) { finishExport(what, yaml_path, error); });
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
  runExport(
      this, what, directory,
      [costmap, dir]() -> QString {
        const Status s = session::exportCostmapImages(*costmap, dir);
        return s ? QString() : QString::fromStdString(s.error());
      },
      [this, what, directory](const QString& error) { finishExport(what, directory, error); });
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
    showError(
        tr("Import Map as Static Layer"),
        tr("%1 could not be used as the static layer.").arg(QDir::toNativeSeparators(yaml_path)),
        message);
  }
  emit staticMapImported(yaml_path, ok, message);
}

}  // namespace lidarmap::app
