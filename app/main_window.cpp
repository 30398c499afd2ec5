#include "main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QButtonGroup>
#include <QHBoxLayout>
#include <QToolButton>
#include <QVBoxLayout>
#include <QCloseEvent>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMimeData>
#include <QSettings>
#include <QUrl>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QPixmap>
#include <QProgressBar>
#include <QScreen>
#include <QScrollArea>
#include <QStatusBar>
#include <QToolBar>

#include "edit/edit_file.h"
#include "edit_overlay.h"
#include <QUndoStack>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "app_info.h"
#include "compare_window.h"
#include "controls_panel.h"
#include "costmap_panel.h"
#include "elided_label.h"
#include "map_view.h"
#include "measure_panel.h"
#include "message_panel.h"
#include "point_cloud_panel.h"
#include "point_cloud_view.h"
#include "scan_view.h"
#include "sensor_quality_panel.h"
#include "replay_controls.h"
#include "sensor_panel.h"
#include "sim/world.h"
#include "slam/mapper_registry.h"
#include "theme.h"

namespace lidarmap::app {

namespace {

// `content` in a scroll area that only scrolls vertically, as a dock's widget: a tall form or a
// stack of charts then scrolls in a short dock instead of making the window taller than the
// screen (the tabs below the live scan share one height, the tallest minimum of them all).
QScrollArea* verticalScroller(QWidget* content, QDockWidget* dock, const QString& name) {
  auto* scroll = new QScrollArea(dock);
  scroll->setObjectName(name);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  scroll->setWidget(content);
  dock->setWidget(scroll);
  return scroll;
}

// The LMS100's factory default address, offered next to the built-in emulator.
constexpr const char* kFactoryDefaultDevice = "192.168.0.1:2111";

bool isEmulatorText(const QString& text) {
  const auto spec = session::parseSourceSpec(text.toStdString());
  return spec.ok() && spec->kind == session::SourceSpec::Kind::kEmulator;
}

QString stateColour(const std::string& state, bool connected) {
  if (connected) return QStringLiteral("#38e0a0");
  if (state == "error") return QStringLiteral("#e05d5d");
  if (state == "disconnected" || state.empty()) return QStringLiteral("#8d97a5");
  return QStringLiteral("#e0a83c");  // connecting, configuring, reconnecting, starting
}

// Style sheets re-polish the widget: set them only when they change (snapshots come at 30 Hz).
void setStyleIfChanged(QLabel* label, const QString& css) {
  if (label->styleSheet() != css) label->setStyleSheet(css);
}

void setTextIfChanged(QLabel* label, const QString& text) {
  if (label->text() != text) label->setText(text);
}

// The replay speeds the toolbar offers; 0 = as fast as possible.
constexpr double kSpeeds[] = {0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 0.0};

QString speedText(double speed) {
  if (speed <= 0.0) return QObject::tr("max");
  return QStringLiteral("%1\u00d7").arg(speed, 0, 'g', 4);
}

// A number with a real minus sign (U+2212).
QString signedNumber(double v, int decimals) {
  QString s = QString::number(v, 'f', decimals);
  if (s.startsWith(QLatin1Char('-'))) {
    s.remove(0, 1);
    if (s != QString::number(0.0, 'f', decimals)) s.prepend(QChar(0x2212));
  }
  return s;
}

// A replay position as "12.3 s", or as "m:ss" when the recording is a minute or longer.
QString replayTime(double s, double duration) {
  if (duration < 60.0) return QStringLiteral("%1 s").arg(s, 0, 'f', 1);
  const int total = static_cast<int>(s);
  return QStringLiteral("%1:%2").arg(total / 60).arg(total % 60, 2, 10, QLatin1Char('0'));
}

// A red dot (record) or a red square (stop recording), drawn so that it needs no image file.
QIcon recordingIcon(bool stop) {
  QPixmap pm(32, 32);
  pm.fill(Qt::transparent);
  QPainter p(&pm);
  p.setRenderHint(QPainter::Antialiasing);
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(0xe0, 0x3c, 0x3c));
  if (stop) {
    p.drawRoundedRect(QRectF(8, 8, 16, 16), 2, 2);
  } else {
    p.drawEllipse(QRectF(7, 7, 18, 18));
  }
  return QIcon(pm);
}

}  // namespace

MainWindow::MainWindow(MainWindowOptions options, QWidget* parent)
    : QMainWindow(parent), options_(std::move(options)) {
  setObjectName(QStringLiteral("MainWindow"));
  setWindowTitle(QString::fromLatin1(kAppName));
  setWindowIcon(appIcon());

  map_view_ = new widgets::MapView(this);
  map_view_->setObjectName(QStringLiteral("mapView"));
  map_view_->setPlaceholderText(
      tr("No map yet \u2014 connect a source or open a recording (Ctrl+O)"));
  setCentralWidget(map_view_);
  scan_view_ = new widgets::ScanView(this);
  scan_view_->setObjectName(QStringLiteral("scanView"));

  createActions();
  createMenus();
  createConnectionBar();
  createReplayBar();
  createScanDock();
  createCostmapDock();
  createSensorQualityDock();
  createMeasureDock();
  createEditToolbar();
  createSensorDock();
  createControlsDock();
  createPointCloudDock();
  createStatusBar();

  worker_thread_.setObjectName(QStringLiteral("mapping worker"));
  worker_ = new MappingWorker(options_.source_factory);
  worker_->setSessionOptions(options_.session);
  worker_->moveToThread(&worker_thread_);
  connect(&worker_thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(worker_, &MappingWorker::snapshotReady, this, &MainWindow::onSnapshot);
  connect(worker_, &MappingWorker::sourceStarted, this, &MainWindow::onSourceStarted);
  connect(worker_, &MappingWorker::sourceFailed, this, &MainWindow::onSourceFailed);
  connect(worker_, &MappingWorker::sourceStopped, this, &MainWindow::onSourceStopped);
  connect(worker_, &MappingWorker::openProgress, this, &MainWindow::onOpenProgress);
  connect(worker_, &MappingWorker::mapSaved, this, &MainWindow::onMapSaved);
  connect(worker_, &MappingWorker::staticMapImported, this, &MainWindow::onStaticMapImported);
  connect(worker_, &MappingWorker::sensorStatusReady, this, &MainWindow::onSensorStatus);
  connect(worker_, &MappingWorker::recordingStarted, this, &MainWindow::onRecordingStarted);
  connect(worker_, &MappingWorker::recordingProgress, this, &MainWindow::onRecordingProgress);
  connect(worker_, &MappingWorker::recordingStopped, this, &MainWindow::onRecordingStopped);
  connect(worker_, &MappingWorker::sensorApplied, sensor_panel_, &SensorPanel::showApplyResult);
  createMessagesDock();  // also routes the worker's errors into it
  worker_thread_.start();

  // Wide enough for the status bar's figures, but never wider than the screen.
  const QRect screen = QGuiApplication::primaryScreen()
                           ? QGuiApplication::primaryScreen()->availableGeometry()
                           : QRect(0, 0, 1600, 1000);
  resize(std::min(1440, screen.width() - 40), std::min(880, screen.height() - 60));
  // The right column: wide enough for the six tab titles under the live scan in full.
  resizeDocks({scan_dock_}, {470}, Qt::Horizontal);
  // The live scan gets the larger share of the column; the tabs below it scroll when short.
  resizeDocks({scan_dock_, costmap_dock_}, {470, 330}, Qt::Vertical);
  setAcceptDrops(true);
  restoreSettings();
  rebuildRecentMenu();
  updateConnectionUi();
  updateMapBanner();
  if (!options_.open_recording.isEmpty()) {
    openRecording(options_.open_recording);
  } else if (options_.connect_at_start) {
    connectToSource(options_.source, options_.world);
  }
}

MainWindow::~MainWindow() {
  // The worker's destructor (run on its thread when the loop ends) stops the source.
  worker_thread_.quit();
  worker_thread_.wait();
}

void MainWindow::createActions() {
  connect_action_ = new QAction(connectIcon(), tr("&Connect"), this);
  connect_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_K));
  connect_action_->setToolTip(tr("Open the source named in the connection bar"));
  connect(connect_action_, &QAction::triggered, this, &MainWindow::connectFromBar);

  disconnect_action_ = new QAction(disconnectIcon(), tr("&Disconnect"), this);
  disconnect_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_K));
  disconnect_action_->setToolTip(tr("Close the scan source"));
  connect(disconnect_action_, &QAction::triggered, this, &MainWindow::disconnectSource);

  open_action_ = new QAction(openIcon(), tr("&Open Recording\u2026"), this);
  open_action_->setIconText(tr("Open"));
  open_action_->setShortcut(QKeySequence::Open);
  open_action_->setToolTip(tr("Replay a recording (ROS 2 or ROS 1 bag, or CARMEN log) through the mapper"));
  connect(open_action_, &QAction::triggered, this, &MainWindow::openRecordingDialog);

  save_map_action_ = new QAction(saveIcon(), tr("&Save Map\u2026"), this);
  save_map_action_->setIconText(tr("Save Map"));
  save_map_action_->setShortcut(QKeySequence::Save);
  save_map_action_->setToolTip(tr("Save the map as a map_server map (YAML + PGM)"));
  connect(save_map_action_, &QAction::triggered, this, &MainWindow::saveMapDialog);

  reset_map_action_ = new QAction(resetIcon(), tr("&Reset Map"), this);
  reset_map_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
  reset_map_action_->setToolTip(tr("Forget the map and the path and start mapping afresh"));
  connect(reset_map_action_, &QAction::triggered, this, &MainWindow::confirmResetMap);

  record_action_ = new QAction(recordingIcon(false), tr("Re&cord\u2026"), this);
  record_action_->setIconText(tr("Record"));
  record_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_R));
  record_action_->setToolTip(tr("Record the scans of the live source to a ROS 2 bag (MCAP) or a ROS 1 bag"));
  connect(record_action_, &QAction::triggered, this, &MainWindow::recordDialog);
  stop_record_action_ = new QAction(recordingIcon(true), tr("S&top Recording"), this);
  stop_record_action_->setIconText(tr("Stop"));
  // Not Ctrl+Alt+T: that opens a terminal on many Linux desktops.
  stop_record_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::ALT | Qt::Key_S));
  connect(stop_record_action_, &QAction::triggered, this, &MainWindow::stopRecording);

  screenshot_action_ = new QAction(tr("Save Scree&nshot\u2026"), this);
  screenshot_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
  connect(screenshot_action_, &QAction::triggered, this, &MainWindow::saveScreenshot);

  quit_action_ = new QAction(tr("&Quit"), this);
  quit_action_->setShortcut(QKeySequence::Quit);
  quit_action_->setMenuRole(QAction::QuitRole);
  connect(quit_action_, &QAction::triggered, this, &QWidget::close);

  fit_action_ = new QAction(fitIcon(), tr("&Fit Map"), this);
  fit_action_->setIconText(tr("Fit"));
  fit_action_->setShortcuts({QKeySequence(Qt::CTRL | Qt::Key_0), QKeySequence(Qt::Key_F)});
  fit_action_->setToolTip(
      tr("Fit the map into the view and follow it as it grows (also: double "
         "click)"));
  connect(fit_action_, &QAction::triggered, map_view_, &widgets::MapView::fit);

  zoom_in_action_ = new QAction(tr("Zoom &In"), this);
  zoom_in_action_->setShortcuts({QKeySequence::ZoomIn, QKeySequence(Qt::CTRL | Qt::Key_Equal)});
  connect(zoom_in_action_, &QAction::triggered, map_view_, &widgets::MapView::zoomIn);

  zoom_out_action_ = new QAction(tr("Zoom &Out"), this);
  zoom_out_action_->setShortcut(QKeySequence::ZoomOut);
  connect(zoom_out_action_, &QAction::triggered, map_view_, &widgets::MapView::zoomOut);

  grid_action_ = new QAction(tr("Metric &Grid"), this);
  grid_action_->setCheckable(true);
  grid_action_->setChecked(map_view_->showGrid());
  grid_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_G));
  connect(grid_action_, &QAction::toggled, map_view_, &widgets::MapView::setShowGrid);

  path_action_ = new QAction(tr("Robot &Path"), this);
  path_action_->setCheckable(true);
  path_action_->setChecked(map_view_->showPath());
  path_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_T));
  connect(path_action_, &QAction::toggled, map_view_, &widgets::MapView::setShowPath);

  scan_fit_action_ = new QAction(tr("Fit &Scan"), this);
  scan_fit_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_0));
  connect(scan_fit_action_, &QAction::triggered, scan_view_, &widgets::ScanView::fit);

  const auto toggle = [this](const QString& text, const QKeySequence& key, bool on,
                             void (widgets::ScanView::*set)(bool)) {
    auto* a = new QAction(text, this);
    a->setCheckable(true);
    a->setChecked(on);
    a->setShortcut(key);
    connect(a, &QAction::toggled, scan_view_, set);
    return a;
  };
  rings_action_ = toggle(tr("Range &Rings"), QKeySequence(Qt::CTRL | Qt::Key_1),
                         scan_view_->showRangeRings(), &widgets::ScanView::setShowRangeRings);
  band_action_ = toggle(tr("Valid &Band"), QKeySequence(Qt::CTRL | Qt::Key_2),
                        scan_view_->showValidBand(), &widgets::ScanView::setShowValidBand);
  fov_action_ = toggle(tr("Field of &View"), QKeySequence(Qt::CTRL | Qt::Key_3),
                       scan_view_->showFieldOfView(), &widgets::ScanView::setShowFieldOfView);
  contour_action_ = toggle(tr("Surface &Contour"), QKeySequence(Qt::CTRL | Qt::Key_4),
                           scan_view_->showContour(), &widgets::ScanView::setShowContour);

  about_action_ = new QAction(tr("&About %1").arg(QString::fromLatin1(kAppName)), this);
  about_action_->setShortcut(QKeySequence(Qt::Key_F1));
  about_action_->setMenuRole(QAction::AboutRole);
  connect(about_action_, &QAction::triggered, this, &MainWindow::showAbout);

  about_qt_action_ = new QAction(tr("About &Qt"), this);
  about_qt_action_->setMenuRole(QAction::AboutQtRole);
  connect(about_qt_action_, &QAction::triggered, qApp, &QApplication::aboutQt);
}

void MainWindow::createMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(connect_action_);
  file->addAction(disconnect_action_);
  file->addSeparator();
  file->addAction(open_action_);
  recent_menu_ = file->addMenu(tr("Open &Recent"));
  recent_menu_->setObjectName(QStringLiteral("recentMenu"));
  file->addAction(save_map_action_);
  file->addAction(reset_map_action_);
  createExportMenu(file);
  file->addSeparator();
  file->addAction(record_action_);
  file->addAction(stop_record_action_);
  file->addSeparator();
  file->addAction(screenshot_action_);
  file->addSeparator();
  file->addAction(quit_action_);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->setObjectName(QStringLiteral("viewMenu"));
  view->addAction(fit_action_);
  view->addAction(zoom_in_action_);
  view->addAction(zoom_out_action_);
  view->addSeparator();
  view->addAction(grid_action_);
  view->addAction(path_action_);
  view->addSeparator();
  QMenu* scan = view->addMenu(tr("Live &Scan"));
  scan->addAction(scan_fit_action_);
  scan->addSeparator();
  scan->addAction(rings_action_);
  scan->addAction(band_action_);
  scan->addAction(fov_action_);
  scan->addAction(contour_action_);
  {  // Point colour: plain / by range / by RSSI.
    QMenu* colour = scan->addMenu(tr("Point C&olour"));
    colour->setObjectName(QStringLiteral("scanColourMenu"));
    auto* group = new QActionGroup(colour);
    using Mode = widgets::ScanView::ColourMode;
    for (const auto& [text, mode] : {std::pair{tr("&Plain"), Mode::Plain},
                                     std::pair{tr("By &Range"), Mode::Range},
                                     std::pair{tr("By R&SSI"), Mode::Rssi}}) {
      QAction* a = colour->addAction(text);
      a->setCheckable(true);
      a->setChecked(scan_view_->colourMode() == mode);
      a->setData(static_cast<int>(mode));  // found by it when the settings are restored
      group->addAction(a);
      const Mode m = mode;
      connect(a, &QAction::triggered, scan_view_, [this, m] { scan_view_->setColourMode(m); });
    }
  }
  view->addSeparator();  // the dock's and the toolbar's toggles are added when they exist

  // Tools > Compare Mappers: a window of its own, on the recording open (when one is).
  QMenu* tools = menuBar()->findChild<QMenu*>(QStringLiteral("toolsMenu"));
  if (!tools) {
    tools = menuBar()->addMenu(tr("&Tools"));
    tools->setObjectName(QStringLiteral("toolsMenu"));
  }
  QAction* compare = tools->addAction(tr("&Compare Mappers\u2026"));
  compare->setObjectName(QStringLiteral("compareMappersAction"));
  connect(compare, &QAction::triggered, this, [this] {
    auto* w = findChild<CompareWindow*>();
    if (!w) w = new CompareWindow(this);
    const auto spec = session::parseSourceSpec(source_box_->currentText().toStdString());
    if (spec && spec->kind == session::SourceSpec::Kind::kRecording && w->recordingPath().isEmpty()) {
      w->setRecordingPath(QString::fromStdString(spec->path));
    }
    w->show();
    w->raise();
    w->activateWindow();
  });

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(about_action_);
  help->addAction(about_qt_action_);
}

void MainWindow::createConnectionBar() {
  QToolBar* bar = addToolBar(tr("Connection"));
  bar->setObjectName(QStringLiteral("connectionBar"));
  bar->setMovable(false);
  bar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  bar->setIconSize(QSize(18, 18));

  bar->addWidget(new QLabel(tr("Source"), bar));
  source_box_ = new QComboBox(bar);
  source_box_->setObjectName(QStringLiteral("sourceBox"));
  source_box_->setEditable(true);
  source_box_->setInsertPolicy(QComboBox::NoInsert);
  source_box_->setMinimumContentsLength(22);
  source_box_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  source_box_->addItem(QString::fromLatin1(session::kBuiltinEmulatorName));
  source_box_->addItem(QString::fromLatin1(kFactoryDefaultDevice));
  source_box_->setEditText(options_.source);
  source_box_->setToolTip(
      tr("\"built-in emulator\" for the simulated LMS100, or HOST:PORT of a real device "
         "(port 2111; factory address 192.168.0.1)"));
  source_box_->lineEdit()->setPlaceholderText(tr("HOST:PORT or built-in emulator"));
  connect(source_box_, &QComboBox::editTextChanged, this, &MainWindow::onSourceTextChanged);
  connect(source_box_->lineEdit(), &QLineEdit::returnPressed, this, &MainWindow::connectFromBar);
  bar->addWidget(source_box_);

  bar->addWidget(new QLabel(tr("World"), bar));
  world_box_ = new QComboBox(bar);
  world_box_->setObjectName(QStringLiteral("worldBox"));
  for (const std::string& name : sim::World::builtinNames()) {
    world_box_->addItem(QString::fromStdString(name));
  }
  if (world_box_->findText(options_.world) < 0) world_box_->addItem(options_.world);
  world_box_->setCurrentText(options_.world);
  world_box_->setToolTip(tr("The simulated world the built-in emulator scans"));
  bar->addWidget(world_box_);
  bar->addWidget(new QLabel(tr("Mapper"), bar));
  mapper_box_ = new QComboBox(bar);
  mapper_box_->setObjectName(QStringLiteral("mapperBox"));
  for (const slam::MapperType* t : slam::MapperRegistry::global().types()) {
    mapper_box_->addItem(QString::fromStdString(t->title), QString::fromStdString(t->name));
    mapper_box_->setItemData(mapper_box_->count() - 1, QString::fromStdString(t->description),
                             Qt::ToolTipRole);
  }
  mapper_box_->setCurrentIndex(
      mapper_box_->findData(QString::fromStdString(options_.session.mappers.mapper)));
  mapper_box_->setToolTip(tr("The mapper that runs; changing it restarts mapping"));
  bar->addWidget(mapper_box_);
  connect(mapper_box_, QOverload<int>::of(&QComboBox::activated), this,
          &MainWindow::onMapperChosen);

  bar->addSeparator();
  bar->addAction(connect_action_);
  bar->addAction(disconnect_action_);
  bar->addSeparator();
  bar->addAction(open_action_);
  auto* speed_label = new QLabel(tr("Speed"), bar);
  bar->addWidget(speed_label);
  speed_box_ = new QComboBox(bar);
  speed_box_->setObjectName(QStringLiteral("speedBox"));
  for (double v : kSpeeds) speed_box_->addItem(speedText(v), v);
  speed_box_->setToolTip(tr("Replay speed of recordings (max: as fast as the mapper goes)"));
  bar->addWidget(speed_box_);
  progress_bar_ = new QProgressBar(bar);
  progress_bar_->setObjectName(QStringLiteral("replayProgress"));
  progress_bar_->setRange(0, 1000);
  progress_bar_->setTextVisible(true);
  progress_bar_->setFixedWidth(170);
  progress_bar_->setToolTip(tr("Where the replay is in the recording"));
  progress_action_ = bar->addWidget(progress_bar_);
  progress_action_->setVisible(false);
  cancel_open_action_ = bar->addAction(tr("Cancel"));
  cancel_open_action_->setObjectName(QStringLiteral("cancelOpenAction"));
  cancel_open_action_->setToolTip(tr("Stop reading the recording; the source open before goes on"));
  cancel_open_action_->setVisible(false);
  connect(cancel_open_action_, &QAction::triggered, this, &MainWindow::cancelOpen);
  setReplaySpeed(options_.replay_speed);
  connect(speed_box_, QOverload<int>::of(&QComboBox::activated), this, &MainWindow::onSpeedChosen);
  bar->addSeparator();
  bar->addAction(record_action_);
  bar->addAction(stop_record_action_);
  bar->addAction(save_map_action_);
  bar->addAction(fit_action_);

  if (QMenu* view = menuBar()->findChild<QMenu*>(QStringLiteral("viewMenu"))) {
    view->addAction(bar->toggleViewAction());
  }
}

void MainWindow::createReplayBar() {
  addToolBarBreak();
  replay_bar_ = addToolBar(tr("Replay"));
  replay_bar_->setObjectName(QStringLiteral("replayBar"));
  replay_bar_->setMovable(false);
  replay_controls_ = new ReplayControls(replay_bar_);
  replay_controls_->setObjectName(QStringLiteral("replayControls"));
  replay_bar_->addWidget(replay_controls_);
  replay_bar_->setVisible(false);  // while a recording is replayed
  connect(replay_controls_, &ReplayControls::pauseRequested, this, &MainWindow::setReplayPaused);
  connect(replay_controls_, &ReplayControls::stepRequested, this, &MainWindow::stepReplay);
  connect(replay_controls_, &ReplayControls::seekRequested, this, &MainWindow::seekReplay);
}

void MainWindow::setReplayPaused(bool paused) {
  MappingWorker* worker = worker_;
  QMetaObject::invokeMethod(
      worker, [worker, paused] { worker->setReplayPaused(paused); }, Qt::QueuedConnection);
}

void MainWindow::stepReplay() {
  MappingWorker* worker = worker_;
  QMetaObject::invokeMethod(
      worker, [worker] { worker->stepReplay(); }, Qt::QueuedConnection);
}

void MainWindow::seekReplay(quint64 index) {
  MappingWorker* worker = worker_;
  QMetaObject::invokeMethod(
      worker, [worker, index] { worker->seekReplay(index); }, Qt::QueuedConnection);
  statusBar()->showMessage(tr("Seek: the map starts afresh at scan %1").arg(index + 1), 4000);
}

namespace {
// Keys of the settings file.
constexpr const char* kGeometryKey = "window/geometry";
constexpr const char* kStateKey = "window/state";
constexpr const char* kRecentKey = "files/recent";
constexpr const char* kSourceKey = "connection/source";
constexpr const char* kWorldKey = "connection/world";
constexpr const char* kScanKindKey = "scan/kind";      // "raw" or "filtered"
constexpr const char* kScanColourKey = "scan/colour";  // "plain", "range" or "rssi"
constexpr int kStateVersion = 2;  // bump when the docks or toolbars change incompatibly (2: Messages dock, wider right column)

// The Live Scan dock's choices as the settings file spells them.
using ScanKind = widgets::ScanView::ScanKind;
using ColourMode = widgets::ScanView::ColourMode;
constexpr std::pair<ScanKind, const char*> kScanKindNames[] = {{ScanKind::Raw, "raw"},
                                                               {ScanKind::Filtered, "filtered"}};
constexpr std::pair<ColourMode, const char*> kColourNames[] = {
    {ColourMode::Plain, "plain"}, {ColourMode::Range, "range"}, {ColourMode::Rssi, "rssi"}};
}  // namespace

void MainWindow::restoreSettings() {
  if (options_.settings_file.isEmpty()) return;
  QSettings settings(options_.settings_file, QSettings::IniFormat);
  restoreGeometry(settings.value(QLatin1String(kGeometryKey)).toByteArray());
  restoreState(settings.value(QLatin1String(kStateKey)).toByteArray(), kStateVersion);
  // Only what still exists is offered again.
  for (const QString& f : settings.value(QLatin1String(kRecentKey)).toStringList()) {
    if (QFileInfo(f).isFile() && recent_files_.size() < kMaxRecentFiles) recent_files_ << f;
  }
  // The Live Scan dock's Raw | Filtered and its point colour, through their buttons and menu
  // actions so that they show the choice; a name not known (an older or newer file) is ignored.
  const QString kind = settings.value(QLatin1String(kScanKindKey)).toString();
  for (const auto& [k, name] : kScanKindNames) {
    if (kind != QLatin1String(name)) continue;
    const char* button = k == ScanKind::Raw ? "scanRawButton" : "scanFilteredButton";
    if (auto* b = scan_dock_->findChild<QToolButton*>(QLatin1String(button))) b->setChecked(true);
  }
  const QString colour = settings.value(QLatin1String(kScanColourKey)).toString();
  for (const auto& [mode, name] : kColourNames) {
    if (colour != QLatin1String(name)) continue;
    if (auto* menu = menuBar()->findChild<QMenu*>(QStringLiteral("scanColourMenu"))) {
      for (QAction* a : menu->actions()) {
        if (a->data().toInt() == static_cast<int>(mode) && !a->isChecked()) a->trigger();
      }
    }
  }
  if (options_.restore_last_connection) {
    const QString source = settings.value(QLatin1String(kSourceKey)).toString();
    if (!source.isEmpty() && session::parseSourceSpec(source.toStdString()).ok()) {
      options_.source = source;
      source_box_->setEditText(source);
    }
    const QString world = settings.value(QLatin1String(kWorldKey)).toString();
    if (!world.isEmpty()) {
      options_.world = world;
      if (world_box_->findText(world) < 0) world_box_->addItem(world);
      world_box_->setCurrentText(world);
    }
  }
}

void MainWindow::saveSettings() const {
  if (options_.settings_file.isEmpty()) return;
  QSettings settings(options_.settings_file, QSettings::IniFormat);
  settings.setValue(QLatin1String(kGeometryKey), saveGeometry());
  settings.setValue(QLatin1String(kStateKey), saveState(kStateVersion));
  settings.setValue(QLatin1String(kRecentKey), recent_files_);
  for (const auto& [k, name] : kScanKindNames) {
    if (k == scan_view_->scanKind()) {
      settings.setValue(QLatin1String(kScanKindKey), QLatin1String(name));
    }
  }
  for (const auto& [mode, name] : kColourNames) {
    if (mode == scan_view_->colourMode()) {
      settings.setValue(QLatin1String(kScanColourKey), QLatin1String(name));
    }
  }
  // The last live connection (a recording is remembered under Recent instead).
  const QString source = source_box_->currentText();
  const auto spec = session::parseSourceSpec(source.toStdString());
  if (spec.ok() && spec->kind != session::SourceSpec::Kind::kRecording) {
    settings.setValue(QLatin1String(kSourceKey), source);
    settings.setValue(QLatin1String(kWorldKey), world_box_->currentText());
  }
  settings.sync();
}

void MainWindow::addRecentFile(const QString& path) {
  const QString abs = QFileInfo(path).absoluteFilePath();
  recent_files_.removeAll(abs);
  recent_files_.prepend(abs);
  while (recent_files_.size() > kMaxRecentFiles) recent_files_.removeLast();
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recent_menu_->clear();
  for (int i = 0; i < recent_files_.size(); ++i) {
    const QString path = recent_files_[i];
    QAction* a = recent_menu_->addAction(
        QStringLiteral("&%1 %2").arg(i + 1).arg(QFileInfo(path).fileName()));
    a->setToolTip(QDir::toNativeSeparators(path));
    a->setData(path);
    connect(a, &QAction::triggered, this, [this, path] { openRecording(path); });
  }
  if (recent_files_.isEmpty()) {
    recent_menu_->addAction(tr("(none)"))->setEnabled(false);
  } else {
    recent_menu_->addSeparator();
    connect(recent_menu_->addAction(tr("&Clear List")), &QAction::triggered, this, [this] {
      recent_files_.clear();
      rebuildRecentMenu();
    });
  }
}

bool MainWindow::looksLikeRecording(const QString& path) {
  const QString name = QFileInfo(path).fileName().toLower();
  for (const char* suffix : {".bag", ".bag.active", ".mcap", ".mcap.active", ".db3", ".db3.active",
                             "metadata.yaml", ".log", ".clf", ".txt", ".gfs"}) {
    if (name.endsWith(QLatin1String(suffix))) return true;
  }
  return false;
}

namespace {
// The one local recording file a drag carries, or "".
QString droppedRecording(const QMimeData* mime) {
  if (!mime || !mime->hasUrls() || mime->urls().size() != 1) return {};
  const QUrl url = mime->urls().front();
  if (!url.isLocalFile()) return {};
  const QString path = url.toLocalFile();
  return MainWindow::looksLikeRecording(path) && QFileInfo(path).isFile() ? path : QString();
}
}  // namespace

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (!droppedRecording(event->mimeData()).isEmpty()) {
    event->acceptProposedAction();
  } else {
    event->ignore();
  }
}

void MainWindow::dropEvent(QDropEvent* event) {
  const QString path = droppedRecording(event->mimeData());
  if (path.isEmpty()) {
    event->ignore();
    return;
  }
  event->acceptProposedAction();
  options_.open_recording = path;
  openRecording(path);
}

void MainWindow::recordDialog() {
  // MCAP (a ROS 2 bag in one file) is the default for new recordings; a ROS 1 bag stays a choice.
  const QString mcap = tr("ROS 2 bag, MCAP (*.mcap)");
  const QString ros1 = tr("ROS 1 bag (*.bag)");
  const QString stamp = QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss"));
  const QString suggested = QDir::home().filePath(QStringLiteral("lidarmap-%1.mcap").arg(stamp));
  QString filter = mcap;
  QString path = QFileDialog::getSaveFileName(this, tr("Record"), suggested,
                                              mcap + QStringLiteral(";;") + ros1, &filter);
  if (path.isEmpty()) return;
  startRecording(withRecordingSuffix(path, filter == ros1));
}

QString MainWindow::withRecordingSuffix(const QString& path, bool ros1) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (ros1) return suffix == QLatin1String("bag") ? path : path + QStringLiteral(".bag");
  return suffix == QLatin1String("mcap") ? path : path + QStringLiteral(".mcap");
}

void MainWindow::startRecording(const QString& path) {
  MappingWorker* worker = worker_;
  QMetaObject::invokeMethod(
      worker, [worker, path] { worker->startRecording(path); }, Qt::QueuedConnection);
}

void MainWindow::stopRecording() {
  MappingWorker* worker = worker_;
  QMetaObject::invokeMethod(
      worker, [worker] { worker->stopRecording(); }, Qt::QueuedConnection);
}

QString MainWindow::recordingText() const { return recording_label_->text(); }

void MainWindow::onRecordingStarted(const QString& path) {
  recording_ = true;
  recording_path_ = path;
  recorded_scans_ = 0;
  recording_clock_.start();
  onRecordingProgress(0, 0);
  recording_label_->setToolTip(
      tr("Recording to %1 (written as .active until it is stopped)")
          .arg(QDir::toNativeSeparators(path)));
  recording_label_->setVisible(true);
  updateConnectionUi();
}

void MainWindow::onRecordingProgress(quint64 scans, quint64 dropped) {
  if (!recording_) return;
  recorded_scans_ = scans;
  const qint64 s = recording_clock_.elapsed() / 1000;
  QString text = tr("\u25cf REC %1:%2 \u00b7 %3 scans")
                     .arg(s / 60)
                     .arg(s % 60, 2, 10, QLatin1Char('0'))
                     .arg(scans);
  if (dropped > 0) text += tr(" \u00b7 %1 dropped").arg(dropped);
  setTextIfChanged(recording_label_, text);
}

void MainWindow::onRecordingStopped(const QString& path, bool ok, const QString& message) {
  recording_ = false;
  recording_path_.clear();
  recording_label_->setVisible(false);
  last_recording_message_ = message;
  statusBar()->showMessage(ok ? message : tr("Recording failed: %1").arg(message), 10000);
  if (!ok) postMessage(MessageSeverity::kError, tr("Recording"), tr("Recording failed: %1").arg(message));
  updateConnectionUi();
  emit recordingFinished(path, ok, message);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (recording_ && options_.confirm_close) {
    const auto answer = QMessageBox::question(
        this, tr("Quit while recording"),
        tr("A recording to %1 is in progress. Stop it and quit? What was recorded is kept.")
            .arg(QDir::toNativeSeparators(recording_path_)),
        QMessageBox::Yes | QMessageBox::Cancel, QMessageBox::Cancel);
    if (answer != QMessageBox::Yes) {
      event->ignore();
      return;
    }
  }
  // The worker closes the bag (renaming PATH.active to PATH) before the thread ends.
  if (recording_) stopRecording();
  saveSettings();
  QMainWindow::closeEvent(event);
}

void MainWindow::createScanDock() {
  scan_dock_ = new QDockWidget(tr("Live scan"), this);
  scan_dock_->setObjectName(QStringLiteral("liveScanDock"));
  scan_dock_->setAllowedAreas(Qt::AllDockWidgetAreas);
  scan_dock_->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                          QDockWidget::DockWidgetClosable);
  scan_view_->setMinimumSize(260, 212);  // 240 with the bar above it
  // Above the view: which scan it shows, raw or as the mapper got it.
  auto* holder = new QWidget(scan_dock_);
  auto* column = new QVBoxLayout(holder);
  column->setContentsMargins(0, 0, 0, 0);
  column->setSpacing(0);
  auto* bar = new QWidget(holder);
  bar->setObjectName(QStringLiteral("scanKindBar"));
  auto* row = new QHBoxLayout(bar);
  row->setContentsMargins(6, 3, 6, 3);
  row->addWidget(new QLabel(tr("Show"), bar));
  auto* group = new QButtonGroup(bar);
  using Kind = widgets::ScanView::ScanKind;
  for (const auto& [name, text, tip, kind] :
       {std::tuple{"scanRawButton", tr("Raw"), tr("The scan as the source delivered it"),
                   Kind::Raw},
        std::tuple{"scanFilteredButton", tr("Filtered"),
                   tr("The scan as the mapper got it: after the range gate and the mean filter of "
                      "the Controls dock; rings mark the returns they removed"),
                   Kind::Filtered}}) {
    auto* b = new QToolButton(bar);
    b->setObjectName(QString::fromLatin1(name));
    b->setText(text);
    b->setToolTip(tip);
    b->setCheckable(true);
    b->setChecked(scan_view_->scanKind() == kind);
    b->setAutoRaise(true);
    group->addButton(b);
    row->addWidget(b);
    const Kind k = kind;
    connect(b, &QToolButton::toggled, scan_view_, [this, k](bool on) {
      if (on) scan_view_->setScanKind(k);
    });
  }
  row->addStretch(1);
  column->addWidget(bar);
  column->addWidget(scan_view_, 1);
  scan_dock_->setWidget(holder);
  addDockWidget(Qt::RightDockWidgetArea, scan_dock_);
  QAction* show = scan_dock_->toggleViewAction();
  show->setText(tr("&Live Scan Panel"));
  show->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_L));
  if (QMenu* view = menuBar()->findChild<QMenu*>(QStringLiteral("viewMenu"))) {
    view->addAction(show);
  }
}

void MainWindow::createCostmapDock() {
  costmap_dock_ = new QDockWidget(tr("Costmap"), this);
  costmap_dock_->setObjectName(QStringLiteral("costmapDock"));
  costmap_dock_->setAllowedAreas(Qt::AllDockWidgetAreas);
  costmap_dock_->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                             QDockWidget::DockWidgetClosable);
  costmap_panel_ = new CostmapPanel(costmap_dock_);
  costmap_panel_->setObjectName(QStringLiteral("costmapPanel"));
  verticalScroller(costmap_panel_, costmap_dock_, QStringLiteral("costmapScroll"));
  addDockWidget(Qt::RightDockWidgetArea, costmap_dock_);

  // What the map shows at start: the inflation band and the live obstacles over the map.
  const costmap::InflationOptions& inflation = options_.session.costmap_params.inflation_layer;
  costmap_panel_->setInflation(inflation.inflation_radius, inflation.cost_scaling_factor);
  for (session::CostLayer l : {session::CostLayer::kObstacle, session::CostLayer::kInflation}) {
    map_view_->setCostLayerVisible(l, true);
    costmap_panel_->setLayerChecked(l, true);
  }
  connect(costmap_panel_, &CostmapPanel::layerToggled, map_view_,
          &widgets::MapView::setCostLayerVisible);
  connect(costmap_panel_, &CostmapPanel::footprintToggled, map_view_,
          &widgets::MapView::setShowFootprint);
  connect(costmap_panel_, &CostmapPanel::objectsToggled, map_view_,
          &widgets::MapView::setShowObjects);
  connect(costmap_panel_, &CostmapPanel::inflationChanged, this, &MainWindow::setInflation);

  QAction* show = costmap_dock_->toggleViewAction();
  show->setText(tr("&Costmap Panel"));
  show->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_M));
  if (QMenu* view = menuBar()->findChild<QMenu*>(QStringLiteral("viewMenu"))) {
    view->addAction(show);
  }
}

void MainWindow::createSensorQualityDock() {
  sensor_quality_dock_ = new QDockWidget(tr("Quality"), this);
  sensor_quality_dock_->setObjectName(QStringLiteral("sensorQualityDock"));
  sensor_quality_dock_->setAllowedAreas(Qt::AllDockWidgetAreas);
  sensor_quality_dock_->setFeatures(QDockWidget::DockWidgetMovable |
                                    QDockWidget::DockWidgetFloatable |
                                    QDockWidget::DockWidgetClosable);
  sensor_quality_panel_ = new SensorQualityPanel(sensor_quality_dock_);
  sensor_quality_panel_->setObjectName(QStringLiteral("sensorQualityPanel"));
  verticalScroller(sensor_quality_panel_, sensor_quality_dock_,
                   QStringLiteral("sensorQualityScroll"));
  // A tab behind the Costmap dock: it is for the sensor check, not for everyday mapping.
  addDockWidget(Qt::RightDockWidgetArea, sensor_quality_dock_);
  tabifyDockWidget(costmap_dock_, sensor_quality_dock_);
  costmap_dock_->raise();
  QAction* show = sensor_quality_dock_->toggleViewAction();
  show->setText(tr("Sensor &Quality Panel"));
  show->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_R));
  if (QMenu* view = menuBar()->findChild<QMenu*>(QStringLiteral("viewMenu"))) {
    view->addAction(show);
  }
}

void MainWindow::createSensorDock() {
  sensor_dock_ = new QDockWidget(tr("Sensor"), this);
  sensor_dock_->setObjectName(QStringLiteral("sensorDock"));
  sensor_dock_->setAllowedAreas(Qt::AllDockWidgetAreas);
  sensor_dock_->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                            QDockWidget::DockWidgetClosable);
  sensor_panel_ = new SensorPanel(sensor_dock_);
  sensor_panel_->setObjectName(QStringLiteral("sensorPanel"));
  verticalScroller(sensor_panel_, sensor_dock_, QStringLiteral("sensorScroll"));
  addDockWidget(Qt::RightDockWidgetArea, sensor_dock_);
  tabifyDockWidget(costmap_dock_, sensor_dock_);
  costmap_dock_->raise();
  // Queued to the worker, which answers with sensorApplied: the GUI never waits for the device.
  connect(sensor_panel_, &SensorPanel::applyRequested, this,
          [this](const sensor::DeviceSettings& settings) {
            MappingWorker* worker = worker_;
            QMetaObject::invokeMethod(
                worker, [worker, settings] { worker->applySensorSettings(settings); },
                Qt::QueuedConnection);
          });
  QAction* show = sensor_dock_->toggleViewAction();
  show->setText(tr("S&ensor Panel"));
  show->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
  if (QMenu* view = menuBar()->findChild<QMenu*>(QStringLiteral("viewMenu"))) {
    view->addAction(show);
  }
}

void MainWindow::createPointCloudDock() {
  point_cloud_dock_ = new QDockWidget(tr("3D"), this);
  point_cloud_dock_->setObjectName(QStringLiteral("pointCloudDock"));
  point_cloud_dock_->setAllowedAreas(Qt::AllDockWidgetAreas);
  point_cloud_dock_->setFeatures(QDockWidget::DockWidgetMovable |
                                 QDockWidget::DockWidgetFloatable |
                                 QDockWidget::DockWidgetClosable);
  point_cloud_panel_ = new PointCloudPanel(point_cloud_dock_);
  point_cloud_panel_->setObjectName(QStringLiteral("pointCloudPanel"));
  point_cloud_dock_->setWidget(point_cloud_panel_);
  // A tab behind the Costmap dock: its OpenGL view is only made when the tab is first shown.
  addDockWidget(Qt::RightDockWidgetArea, point_cloud_dock_);
  tabifyDockWidget(costmap_dock_, point_cloud_dock_);
  costmap_dock_->raise();
  QAction* show = point_cloud_dock_->toggleViewAction();
  show->setText(tr("&3D View"));
  show->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_D));
  if (QMenu* view = menuBar()->findChild<QMenu*>(QStringLiteral("viewMenu"))) view->addAction(show);
  connect(point_cloud_dock_, &QDockWidget::visibilityChanged, point_cloud_panel_->view(),
          [view = point_cloud_panel_->view()](bool on) {
            if (on)
              QMetaObject::invokeMethod(view, &widgets::PointCloudView::activateIfSeen,
                                        Qt::QueuedConnection);
          });
  connect(point_cloud_panel_, &PointCloudPanel::pcdExported, this,
          [this](const QString& path, const QString& error) {
            finishExport(tr("point cloud"), path, error);
          });
  if (QMenu* exp = menuBar()->findChild<QMenu*>(QStringLiteral("exportMenu"))) {
    QAction* a = exp->addAction(tr("Point Cloud (PCD)\u2026"));
    a->setObjectName(QStringLiteral("exportPointCloud"));
    a->setToolTip(tr("the 3D View's cloud: x y z intensity time, binary PCD"));
    connect(a, &QAction::triggered, point_cloud_panel_, &PointCloudPanel::exportPcdDialog);
  }
}

void MainWindow::createMeasureDock() {
  measure_dock_ = new QDockWidget(tr("Measure"), this);
  measure_dock_->setObjectName(QStringLiteral("measureDock"));
  measure_dock_->setAllowedAreas(Qt::AllDockWidgetAreas);
  measure_dock_->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable |
                             QDockWidget::DockWidgetClosable);
  measure_panel_ = new MeasurePanel(map_view_, measure_dock_);
  measure_panel_->setObjectName(QStringLiteral("measurePanel"));
  measure_dock_->setWidget(measure_panel_);
  addDockWidget(Qt::RightDockWidgetArea, measure_dock_);
  tabifyDockWidget(costmap_dock_, measure_dock_);
  costmap_dock_->raise();

  addToolBarBreak(Qt::TopToolBarArea);  // the connection bar fills its row
  QToolBar* bar = addToolBar(tr("Measure"));
  bar->setObjectName(QStringLiteral("measureBar"));
  bar->setToolButtonStyle(Qt::ToolButtonTextOnly);
  bar->addWidget(new QLabel(tr(" Measure "), bar));
  const QList<QAction*> tools = measure_panel_->toolActions();
  for (QAction* a : tools) {
    if (a == measure_panel_->snapAction()) bar->addSeparator();
    bar->addAction(a);
  }
  // Picking a tool shows the list the measurement will go to.
  for (QAction* a : tools) {
    if (a == measure_panel_->snapAction()) continue;
    connect(a, &QAction::triggered, measure_dock_, [this](bool on) {
      if (on) {
        measure_dock_->show();
        measure_dock_->raise();
      }
    });
  }

  QMenu* edit = new QMenu(tr("&Edit"), this);
  edit->setObjectName(QStringLiteral("editMenu"));
  QAction* undo = measure_panel_->undoStack()->createUndoAction(this, tr("&Undo"));
  undo->setObjectName(QStringLiteral("undoAction"));
  undo->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Z));
  QAction* redo = measure_panel_->undoStack()->createRedoAction(this, tr("&Redo"));
  redo->setObjectName(QStringLiteral("redoAction"));
  redo->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z));
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  QMenu* measure = edit->addMenu(tr("&Measure"));
  measure->addActions(tools);
  QMenu* view = menuBar()->findChild<QMenu*>(QStringLiteral("viewMenu"));
  if (view) {
    menuBar()->insertMenu(view->menuAction(), edit);
    QAction* show = measure_dock_->toggleViewAction();
    show->setText(tr("M&easurements Panel"));
    view->addAction(show);
    view->addAction(bar->toggleViewAction());
  } else {
    menuBar()->addMenu(edit);
  }
}

void MainWindow::onSensorStatus(std::shared_ptr<const sensor::ClientStatus> status) {
  if (status) {
    if (!sensor_panel_->available()) sensor_panel_->setAvailable(true);
    sensor_panel_->setSensorStatus(std::move(status));
    return;
  }
  const bool recording = snapshot_ && snapshot_->replay.active && (source_open_ || connecting_);
  sensor_panel_->setAvailable(
      false, recording ? tr("The source is a recording: its scan configuration is fixed. "
                            "Connect to an LMS100 or the built-in emulator to configure a sensor.")
                       : tr("Connect to an LMS100 or the built-in emulator to see and change its "
                            "configuration."));
}

void MainWindow::createControlsDock() {
  controls_dock_ = new QDockWidget(tr("Controls"), this);
  controls_dock_->setObjectName(QStringLiteral("controlsDock"));
  controls_panel_ = new ControlsPanel(controls_dock_);
  controls_panel_->setObjectName(QStringLiteral("controlsPanel"));
  controls_panel_->setOptions(options_.session);
  verticalScroller(controls_panel_, controls_dock_, QStringLiteral("controlsScroll"));
  addDockWidget(Qt::RightDockWidgetArea, controls_dock_);
  tabifyDockWidget(costmap_dock_, controls_dock_);
  costmap_dock_->raise();
  // Each change goes to the worker as a queued call (and into the options of later sessions).
  const auto queue = [this](auto call) {
    QMetaObject::invokeMethod(worker_, call, Qt::QueuedConnection);
  };
  connect(controls_panel_, &ControlsPanel::scanFilterChanged, this,
          [this, queue](const session::ScanFilterOptions& f) {
            options_.session.scan_filter = f;
            queue([w = worker_, f] { w->setScanFilter(f); });
          });
  connect(controls_panel_, &ControlsPanel::footprintChanged, this,
          [this, queue](const costmap::CostmapOptions& c) {
            options_.session.costmap_params.costmap.footprint = c.footprint;
            options_.session.costmap_params.costmap.robot_radius = c.robot_radius;
            options_.session.costmap_params.costmap.footprint_padding = c.footprint_padding;
            queue([w = worker_, c] { w->setFootprint(c); });
          });
  // The one way mapping restarts with new settings: the panel's Restart button, and the toolbar's
  // Mapper box through the panel (onMapperChosen). The toolbar box shows the mapper in force.
  connect(controls_panel_, &ControlsPanel::restartRequested, this,
          [this, queue](const session::MapperSettings& m) {
            options_.session.mappers = m;
            mapper_box_->setCurrentIndex(mapper_box_->findData(QString::fromStdString(m.mapper)));
            queue([w = worker_, m] { w->restartMapping(m); });
            map_view_->fit();
            statusBar()->showMessage(tr("Mapping restarts from the next scan: %1, %2 m cells")
                                         .arg(mapper_box_->currentText())
                                         .arg(m.resolution(), 0, 'g', 3),
                                     5000);
          });
  QAction* show = controls_dock_->toggleViewAction();
  show->setText(tr("C&ontrols Panel"));
  if (QMenu* view = menuBar()->findChild<QMenu*>(QStringLiteral("viewMenu"))) view->addAction(show);
}

void MainWindow::setInflation(double inflation_radius, double cost_scaling_factor) {
  costmap_panel_->setInflation(inflation_radius, cost_scaling_factor);
  // The values as the controls took them (clamped to their ranges).
  const double radius = costmap_panel_->inflationRadius();
  const double scaling = costmap_panel_->costScalingFactor();
  options_.session.costmap_params.inflation_layer.inflation_radius = radius;
  options_.session.costmap_params.inflation_layer.cost_scaling_factor = scaling;
  MappingWorker* worker = worker_;
  QMetaObject::invokeMethod(
      worker_, [worker, radius, scaling] { worker->setInflation(radius, scaling); },
      Qt::QueuedConnection);
}

void MainWindow::createStatusBar() {
  QStatusBar* bar = statusBar();
  bar->setSizeGripEnabled(true);
  const auto label = [bar](const char* name, int min_width) {
    auto* l = new QLabel(bar);
    l->setObjectName(QString::fromLatin1(name));
    l->setMinimumWidth(min_width);
    return l;
  };
  state_label_ = label("stateLabel", 130);
  source_label_ = new ElidedLabel(bar);
  source_label_->setObjectName(QStringLiteral("sourceLabel"));
  pose_label_ = label("poseLabel", 200);
  pose_label_->setToolTip(
      tr("The laser's pose in the map frame (the first scan's pose is the "
         "origin)"));
  map_label_ = label("mapLabel", 190);
  mapper_label_ = label("mapperLabel", 130);
  rate_label_ = label("rateLabel", 100);
  dropped_label_ = label("droppedLabel", 84);
  total_label_ = label("totalLabel", 96);
  recording_label_ = label("recordingLabel", 0);
  recording_label_->setStyleSheet(QStringLiteral("color: #ff4d4d; font-weight: bold;"));
  recording_label_->setVisible(false);
  bar->addWidget(state_label_);
  bar->addWidget(recording_label_);
  bar->addWidget(source_label_, 1);
  bar->addPermanentWidget(pose_label_);
  bar->addPermanentWidget(map_label_);
  bar->addPermanentWidget(mapper_label_);
  bar->addPermanentWidget(rate_label_);
  bar->addPermanentWidget(dropped_label_);
  bar->addPermanentWidget(total_label_);
  session::Snapshot empty;
  empty.source_status.state = "disconnected";
  empty.mapping = options_.session.mapping;
  updateStatus(empty);
  updateMapping(empty);
}

QString MainWindow::stateText() const { return state_text_; }

QString MainWindow::sourceText() const { return source_label_->fullText(); }

QString MainWindow::statisticsText() const {
  return rate_label_->text() + QStringLiteral(" \u00b7 ") + dropped_label_->text() +
         QStringLiteral(" \u00b7 ") + total_label_->text();
}

QString MainWindow::mappingText() const {
  return pose_label_->text() + QStringLiteral(" \u00b7 ") + map_label_->text() +
         QStringLiteral(" \u00b7 ") + mapper_label_->text();
}

double MainWindow::replaySpeed() const { return speed_box_->currentData().toDouble(); }

void MainWindow::setReplaySpeed(double speed) {
  speed = speed <= 0.0 ? 0.0 : std::clamp(speed, 0.1, 1000.0);
  int index = -1;
  for (int i = 0; i < speed_box_->count(); ++i) {
    if (std::abs(speed_box_->itemData(i).toDouble() - speed) < 1e-9) index = i;
  }
  if (index < 0) {  // a speed from the command line that the list does not have
    int at = 0;
    while (at < speed_box_->count() && speed_box_->itemData(at).toDouble() > 0.0 &&
           speed_box_->itemData(at).toDouble() < speed)
      ++at;
    speed_box_->insertItem(at, speedText(speed), speed);
    index = at;
  }
  speed_box_->setCurrentIndex(index);
  MappingWorker* worker = worker_;
  if (worker) {
    QMetaObject::invokeMethod(
        worker, [worker, speed] { worker->setReplaySpeed(speed); }, Qt::QueuedConnection);
  }
}

void MainWindow::onSpeedChosen(int index) {
  setReplaySpeed(speed_box_->itemData(index).toDouble());
}

bool MainWindow::connectToSource(const QString& source, const QString& world) {
  const Result<session::SourceSpec> parsed = session::parseSourceSpec(source.toStdString());
  if (!parsed) {
    const QString message = QString::fromStdString(parsed.error());
    source_label_->setFullText(tr("Cannot connect: %1").arg(message));
    setStyleIfChanged(source_label_, QStringLiteral("color: #e05d5d;"));
    postMessage(MessageSeverity::kError, tr("Sensor"), tr("Cannot connect: %1").arg(message),
                tr("Enter HOST:PORT of the scanner (e.g. 192.168.0.1:2111), choose the built-in "
                   "emulator, or open a recording (Ctrl+O)."));
    return false;
  }
  session::SourceSpec spec = parsed.value();
  if (spec.kind == session::SourceSpec::Kind::kEmulator) spec.world = world.toStdString();
  if (spec.kind == session::SourceSpec::Kind::kRecording) spec.speed = replaySpeed();
  source_text_before_ = source_box_->currentText();  // shown again when an opening fails
  if (source_box_->currentText() != source) source_box_->setEditText(source);
  if (!world.isEmpty() && world_box_->currentText() != world) {
    if (world_box_->findText(world) < 0) world_box_->addItem(world);
    world_box_->setCurrentText(world);
  }
  requestConnect(spec);
  return true;
}

void MainWindow::requestConnect(const session::SourceSpec& spec) {
  connecting_ = true;
  replay_finished_ = false;
  const bool recording = spec.kind == session::SourceSpec::Kind::kRecording;
  requested_recording_ = recording;
  requested_path_ = recording ? QString::fromStdString(spec.path) : QString();
  setStateLabel(recording ? "opening" : "connecting", false,
                recording ? tr("opening") : tr("connecting"));
  QString what;
  switch (spec.kind) {
    case session::SourceSpec::Kind::kEmulator:
      what = tr("Connecting to the built-in emulator\u2026");
      break;
    case session::SourceSpec::Kind::kLms100:
      what = tr("Connecting to %1\u2026").arg(QString::fromStdString(spec.text()));
      break;
    case session::SourceSpec::Kind::kRecording:
      what = tr("Reading %1\u2026").arg(QFileInfo(QString::fromStdString(spec.path)).fileName());
      break;
  }
  scan_view_->setPlaceholderText(what);
  map_view_->setBanner(QString());
  if (!map_view_->map()) map_view_->setPlaceholderText(what);
  updateConnectionUi();
  MappingWorker* worker = worker_;
  const uint64_t request = worker_->newRequest();
  QMetaObject::invokeMethod(
      worker_, [worker, spec, request] { worker->connectToSource(spec, request); },
      Qt::QueuedConnection);
}

bool MainWindow::openRecording(const QString& path) {
  if (path.isEmpty()) return false;
  if (QFileInfo(path).isFile()) addRecentFile(path);
  const QString text = QString::fromLatin1(session::kRecordingPrefix) + path;
  return connectToSource(text, world_box_->currentText());
}

void MainWindow::setStateLabel(const std::string& state, bool connected, const QString& text) {
  state_text_ = text;
  setTextIfChanged(state_label_, QStringLiteral("<span style=\"color:%1\">\u25cf</span> %2")
                                     .arg(stateColour(state, connected), state_text_));
}

void MainWindow::connectFromBar() {
  connectToSource(source_box_->currentText(), world_box_->currentText());
}

void MainWindow::disconnectSource() {
  connecting_ = false;
  cancel_open_action_->setVisible(false);
  MappingWorker* worker = worker_;
  worker_->newRequest();  // a recording still being read stops reading
  QMetaObject::invokeMethod(
      worker_, [worker] { worker->disconnectSource(); }, Qt::QueuedConnection);
}

void MainWindow::openRecordingDialog() {
  const QString start = options_.open_recording.isEmpty()
                            ? QDir::homePath()
                            : QFileInfo(options_.open_recording).absolutePath();
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Open Recording"), start,
      tr("Recordings (*.mcap *.mcap.active *.db3 metadata.yaml *.bag *.bag.active *.log *.clf *.txt *.gfs);;"
         "ROS 2 bags (*.mcap *.mcap.active *.db3 metadata.yaml);;ROS 1 bags (*.bag *.bag.active);;"
         "CARMEN logs (*.log *.clf *.txt *.gfs);;All files (*)"));
  if (path.isEmpty()) return;
  options_.open_recording = path;
  openRecording(path);
}

void MainWindow::saveMapTo(const QString& yaml_path) {
  statusBar()->showMessage(
      tr("Saving the map to %1\u2026").arg(QDir::toNativeSeparators(yaml_path)));
  MappingWorker* worker = worker_;
  QMetaObject::invokeMethod(
      worker_, [worker, yaml_path] { worker->saveMap(yaml_path); }, Qt::QueuedConnection);
}

void MainWindow::saveMapDialog() {
  const QString dir = last_map_dir_.isEmpty() ? QDir::homePath() : last_map_dir_;
  const QString suggested = QDir(dir).filePath(
      QStringLiteral("map-%1.yaml")
          .arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss"))));
  QString path = QFileDialog::getSaveFileName(this, tr("Save Map"), suggested,
                                              tr("map_server maps (*.yaml *.yml)"));
  if (path.isEmpty()) return;
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix != QLatin1String("yaml") && suffix != QLatin1String("yml"))
    path += QStringLiteral(".yaml");
  last_map_dir_ = QFileInfo(path).absolutePath();
  saveMapTo(path);
}

void MainWindow::onMapSaved(const QString& yaml_path, bool ok, const QString& message, QSize,
                            double) {
  last_save_message_ = message;
  if (ok && !edits_.empty()) {
    // The map saved is the edited one: its edits beside it, to open again over a new map.
    const std::string edits_path = edit::editsPathFor(yaml_path.toStdString());
    if (const Status s = edit::saveEdits(edits_, edits_path); !s) {
      postMessage(MessageSeverity::kError, tr("Map edits"), QString::fromStdString(s.error()),
                  hintFor(QStringLiteral("Export"), QString::fromStdString(s.error())));
    }
  }
  if (ok) {
    statusBar()->showMessage(message, 10000);
  } else {
    statusBar()->showMessage(tr("The map was not saved: %1").arg(message), 10000);
    postMessage(MessageSeverity::kError, tr("Map"),
                tr("The map could not be saved as %1: %2")
                    .arg(QDir::toNativeSeparators(yaml_path), message),
                hintFor(QStringLiteral("Export"), message));
  }
  emit mapSaved(yaml_path, ok, message);
}

void MainWindow::onMapperChosen(int index) {
  const std::string name = mapper_box_->itemData(index).toString().toStdString();
  if (name == options_.session.mappers.mapper) return;
  // As choosing it in the Controls dock and pressing Restart mapping there (which applies the
  // dock's other pending changes too).
  controls_panel_->setMapper(name);
  if (!controls_panel_->restartMapping()) {
    mapper_box_->setCurrentIndex(
        mapper_box_->findData(QString::fromStdString(options_.session.mappers.mapper)));
    statusBar()->showMessage(
        tr("Mapper not changed: %1").arg(controls_panel_->settingsError()),
        8000);
  }
}

void MainWindow::resetMap() {
  MappingWorker* worker = worker_;
  QMetaObject::invokeMethod(
      worker_, [worker] { worker->resetMap(); }, Qt::QueuedConnection);
  map_view_->fit();
  statusBar()->showMessage(tr("Map reset: mapping starts afresh from the next scan"), 5000);
}

void MainWindow::confirmResetMap() {
  const auto answer = QMessageBox::question(
      this, tr("Reset Map"),
      tr("Forget the map and the path and start mapping afresh? A map that was not saved is "
         "lost."),
      QMessageBox::Reset | QMessageBox::Cancel, QMessageBox::Cancel);
  if (answer == QMessageBox::Reset) resetMap();
}

void MainWindow::onOpenProgress(const QString& path, double fraction) {
  if (!connecting_) return;
  const QString name = QFileInfo(path).fileName();
  progress_action_->setVisible(true);
  cancel_open_action_->setVisible(true);
  progress_bar_->setValue(static_cast<int>(std::lround(fraction * 1000.0)));
  progress_bar_->setFormat(tr("reading %1 %").arg(std::lround(fraction * 100.0)));
  source_label_->setFullText(tr("Reading %1\u2026").arg(name));
}

void MainWindow::onSnapshot(std::shared_ptr<const session::Snapshot> snapshot) {
  if (!snapshot) return;
  snapshot_ = std::move(snapshot);
  const session::Snapshot& s = *snapshot_;
  // The view repaints only for a new scan; the labels only change when their text does.
  if (s.scan && (s.scan != shown_scan_ || s.mapped_scan != shown_mapped_scan_)) {
    shown_scan_ = s.scan;
    shown_mapped_scan_ = s.mapped_scan;
    scan_view_->setScans(*s.scan, s.mapped_scan.get());
  }
  // A scan is live only while its source streams; otherwise the last one stays, dimmed (also
  // while a newly opened source has not delivered yet).
  const bool live = s.scan && s.scan == shown_scan_ && s.source_status.connected;
  if (scan_view_->hasScan() && !live) {
    QString state = QString::fromStdString(s.source_status.state);
    if (!state.isEmpty()) state[0] = state[0].toUpper();
    scan_view_->setStale(true, source_open_ && s.running
                                   ? tr("%1 \u2014 showing the last scan").arg(state)
                                   : tr("Disconnected \u2014 showing the last scan"));
  } else {
    scan_view_->setStale(false);
  }
  if (!s.scan && source_open_ && !s.source_status.message.empty()) {
    // Nothing to show yet: say why (e.g. "reconnecting — connection refused").
    const QString why = QStringLiteral("%1 \u2014 %2")
                            .arg(QString::fromStdString(s.source_status.state),
                                 QString::fromStdString(s.source_status.message));
    scan_view_->setPlaceholderText(why);
    map_view_->setPlaceholderText(why);
  }
  // The map view: the image only for a new map, the path only for a new trajectory.
  if (s.map != shown_map_) {
    shown_map_ = s.map;
    map_view_->setMap(s.map);
  }
  map_view_->editOverlay()->setEdited(s.edits);
  if (s.trajectory != shown_trajectory_) {
    shown_trajectory_ = s.trajectory;
    map_view_->setTrajectory(s.trajectory);
  }
  if (s.costmap != shown_costmap_) {
    shown_costmap_ = s.costmap;
    map_view_->setCostmap(s.costmap);
  }
  map_view_->setFootprint(s.footprint);
  map_view_->setObjects(s.objects);
  map_view_->setParticles(s.particles, s.best_particle);
  costmap_panel_->showSnapshot(s);
  sensor_quality_panel_->showSnapshot(s);
  controls_panel_->showSnapshot(s);
  point_cloud_panel_->showSnapshot(s);
  if (s.has_pose) {
    const Pose2D& shown = map_view_->pose();
    if (!map_view_->hasPose() || shown.x != s.pose.x || shown.y != s.pose.y ||
        shown.theta != s.pose.theta)
      map_view_->setPose(s.pose);
  } else {
    map_view_->clearPose();
  }
  updateStatus(s);
  updateMapping(s);
  updateMapBanner();
  noteSourceStatus(s);
}

void MainWindow::updateMapping(const session::Snapshot& s) {
  if (s.has_pose) {
    setTextIfChanged(pose_label_,
                     tr("x %1  y %2 m  \u03b8 %3\u00b0")
                         .arg(signedNumber(s.pose.x, 2), signedNumber(s.pose.y, 2),
                              signedNumber(radToDeg(normalizeAngle(s.pose.theta)), 1)));
  } else {
    setTextIfChanged(pose_label_, s.mapping ? tr("no pose yet") : tr("mapping off"));
  }
  if (s.map) {
    setTextIfChanged(map_label_, tr("map %1\u00d7%2 \u00b7 %3\u00d7%4 m")
                                     .arg(s.map->width)
                                     .arg(s.map->height)
                                     .arg(s.map->widthMetres(), 0, 'f', 1)
                                     .arg(s.map->heightMetres(), 0, 'f', 1));
    map_label_->setToolTip(
        tr("Map grid: %1 \u00d7 %2 cells of %3 cm, %4 known (%5 m\u00b2)")
            .arg(s.map->width)
            .arg(s.map->height)
            .arg(s.map->resolution * 100.0, 0, 'g', 3)
            .arg(s.map->known_cells)
            .arg(s.map->known_cells * s.map->resolution * s.map->resolution, 0, 'f', 1));
  } else {
    setTextIfChanged(map_label_, tr("no map"));
  }
  // The mapper's counters that have a status-bar label, e.g. "787 updates · 12 poor · 8
  // recovered"; every counter in the tooltip; amber when one of them says something went wrong.
  QStringList shown, tips;
  bool warning = false;
  if (s.mapper_counters) {
    for (const slam::MapperCounter& c : *s.mapper_counters) {
      const QString value = QString::fromStdString(c.value);
      if (!c.label.empty()) shown << value + QStringLiteral(" ") + QString::fromStdString(c.label);
      tips << QStringLiteral("%1: %2 (%3)")
                  .arg(QString::fromStdString(c.name), value, QString::fromStdString(c.help));
      warning = warning || c.warning;
    }
  }
  setTextIfChanged(mapper_label_, shown.join(QStringLiteral(" \u00b7 ")));
  const QString tip = tips.isEmpty() ? tr("No mapper counters yet")
                                     : QString::fromStdString(s.mapper) + QStringLiteral("\n") +
                                           tips.join(QStringLiteral("\n"));
  if (mapper_label_->toolTip() != tip) mapper_label_->setToolTip(tip);
  setStyleIfChanged(mapper_label_, warning ? QStringLiteral("color: #e0a83c;") : QString());

  // The replay's progress.
  const session::ReplayStatus& r = s.replay;
  // The Replay bar shows a replay's progress when it is up; the toolbar's bar only while reading.
  if (r.active && !connecting_ && !source_open_) {
    progress_action_->setVisible(true);
    const double f = r.size > 0 ? static_cast<double>(r.index) / static_cast<double>(r.size) : 0.0;
    progress_bar_->setValue(static_cast<int>(std::lround(f * 1000.0)));
    progress_bar_->setFormat(QStringLiteral("%1 / %2").arg(replayTime(r.position, r.duration),
                                                           replayTime(r.duration, r.duration)));
  } else if (!connecting_) {
    progress_action_->setVisible(false);
  }
  const bool replaying = r.active && source_open_;
  if (replaying) replay_controls_->showReplay(r);
  if (replay_bar_->isVisible() != replaying) replay_bar_->setVisible(replaying);
}

void MainWindow::updateMapBanner() {
  // Saving and resetting need a map (the slots themselves answer either way).
  const bool have_map = map_view_->map() != nullptr;
  save_map_action_->setEnabled(have_map);
  reset_map_action_->setEnabled(have_map || map_view_->hasPose());
  if (!map_view_->map() || source_open_ || connecting_) {
    map_view_->setBanner(QString());
  } else if (replay_finished_) {
    map_view_->setBanner(tr("Replay finished \u2014 File \u25b8 Save Map\u2026 (Ctrl+S) keeps it"));
  } else {
    map_view_->setBanner(tr("Disconnected \u2014 showing the last map"));
  }
}

void MainWindow::updateStatus(const session::Snapshot& s) {
  const session::SourceStatus& st = s.source_status;
  setStateLabel(st.state, st.connected,
                QString::fromStdString(st.state.empty() ? std::string("disconnected") : st.state));
  state_label_->setToolTip(QString::fromStdString(st.message));
  setStyleIfChanged(source_label_, QStringLiteral("color: #9aa5b4;"));
  if (!connecting_) {
    source_label_->setFullText(
        QString::fromStdString(st.message.empty() ? s.source : s.source + " \u2014 " + st.message));
  }
  setTextIfChanged(rate_label_, tr("%1 scans/s").arg(s.scans_per_second, 0, 'f', 1));
  setTextIfChanged(dropped_label_, tr("dropped %1").arg(s.dropped));
  setStyleIfChanged(dropped_label_, s.dropped > 0 ? QStringLiteral("color: #e0a83c;") : QString());
  dropped_label_->setToolTip(
      tr("Scans lost before they reached LidarMap (telegram counter gaps, full queue); "
         "%1 telegrams could not be decoded")
          .arg(st.rejected));
  setTextIfChanged(total_label_, tr("total %1").arg(s.total_scans));
}

void MainWindow::onSourceStarted(const QString& description) {
  connecting_ = false;
  cancel_open_action_->setVisible(false);
  reported_state_.clear();
  reported_message_.clear();
  reported_rejected_ = 0;
  source_in_trouble_ = false;
  source_open_ = true;
  replay_finished_ = false;
  source_clock_.start();
  setWindowTitle(QStringLiteral("%1 \u2014 %2").arg(QString::fromLatin1(kAppName), description));
  scan_view_->setPlaceholderText(tr("Waiting for the first scan from %1\u2026").arg(description));
  // A new source makes a new map.
  map_view_->clear();
  shown_map_.reset();
  shown_trajectory_.reset();
  shown_costmap_.reset();
  map_view_->setPlaceholderText(tr("Mapping \u2014 waiting for the first scan\u2026"));
  source_label_->setFullText(description);
  updateConnectionUi();
  updateMapBanner();
  // The session's first snapshot came just before this; a source that is already in trouble
  // (connection refused) may not publish another one for a while.
  if (snapshot_) noteSourceStatus(*snapshot_);
}

void MainWindow::onSourceFailed(const QString& message) {
  connecting_ = false;
  cancel_open_action_->setVisible(false);
  postMessage(MessageSeverity::kError, requestedSourceName(),
              requested_recording_
                  ? tr("Could not open %1: %2").arg(QFileInfo(requested_path_).fileName(), message)
                  : tr("Could not connect: %1").arg(message),
              hintFor(requested_recording_ ? QStringLiteral("Recording") : QStringLiteral("Sensor"),
                      message));
  source_open_ = false;
  state_text_ = tr("error");
  state_label_->setText(QStringLiteral("<span style=\"color:%1\">\u25cf</span> %2")
                            .arg(stateColour("error", false), state_text_));
  state_label_->setToolTip(message);
  source_label_->setFullText(message);
  setStyleIfChanged(source_label_, QStringLiteral("color: #e05d5d;"));
  scan_view_->setPlaceholderText(tr("Could not connect: %1").arg(message));
  if (!map_view_->map())
    map_view_->setPlaceholderText(tr("Could not open the source: %1").arg(message));
  progress_action_->setVisible(false);
  updateConnectionUi();
  updateMapBanner();
}

void MainWindow::onSourceStopped() {
  if (connecting_) return;  // a newer request is under way; its answer decides
  replay_finished_ =
      source_open_ && snapshot_ && snapshot_->replay.active && snapshot_->source_status.finished;
  source_open_ = false;
  setWindowTitle(QString::fromLatin1(kAppName));
  scan_view_->setPlaceholderText(tr("Disconnected \u2014 connect a source"));
  map_view_->setPlaceholderText(
      tr("No map yet \u2014 connect a source or open a recording (Ctrl+O)"));
  if (scan_view_->hasScan()) {
    scan_view_->setStale(true, replay_finished_ ? tr("Replay finished \u2014 showing the last scan")
                                                : tr("Disconnected \u2014 showing the last scan"));
  }
  if (replay_finished_) {
    const double took = source_clock_.isValid() ? source_clock_.elapsed() / 1000.0 : 0.0;
    const uint64_t scans = snapshot_ ? snapshot_->total_scans : 0;
    statusBar()->showMessage(tr("Replay finished: %1 scans mapped in %2 s (%3 scans/s)")
                                 .arg(scans)
                                 .arg(took, 0, 'f', 1)
                                 .arg(took > 0 ? scans / took : 0.0, 0, 'f', 0),
                             15000);
  }
  updateConnectionUi();
  updateMapBanner();
}

void MainWindow::onSourceTextChanged(const QString& text) {
  world_box_->setEnabled(isEmulatorText(text));
}

void MainWindow::updateConnectionUi() {
  connect_action_->setEnabled(!connecting_);
  connect_action_->setText(source_open_ ? tr("Re&connect") : tr("&Connect"));
  disconnect_action_->setEnabled(source_open_ || connecting_);
  world_box_->setEnabled(isEmulatorText(source_box_->currentText()));
  if (!source_open_ && replay_bar_->isVisible()) replay_bar_->setVisible(false);
  const bool replaying = snapshot_ && snapshot_->replay.active;
  record_action_->setEnabled(source_open_ && !recording_ && !replaying);
  record_action_->setVisible(!recording_);
  stop_record_action_->setEnabled(recording_);
  stop_record_action_->setVisible(recording_);
}

void MainWindow::saveScreenshot() {
  const QString suggested = QDir::home().filePath(
      QStringLiteral("lidarmap-%1.png")
          .arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss"))));
  const QString path = QFileDialog::getSaveFileName(this, tr("Save Screenshot"), suggested,
                                                    tr("PNG images (*.png)"));
  if (path.isEmpty()) return;
  if (grab().save(path, "PNG")) {
    statusBar()->showMessage(tr("Saved %1").arg(QDir::toNativeSeparators(path)), 5000);
  } else {
    postMessage(MessageSeverity::kError, tr("Export"),
                tr("Could not write the screenshot %1.").arg(QDir::toNativeSeparators(path)),
                problemHint(ProblemKind::kPermissionDenied, QString()));
  }
}

void MainWindow::showAbout() {
  QMessageBox::about(
      this, tr("About %1").arg(QString::fromLatin1(kAppName)),
      tr("<h3>%1 %2</h3>"
         "<p>Maps indoor spaces with a SICK LMS100 laser scanner.</p>"
         "<p>Connect to a device by its address (HOST:PORT, CoLa-A on port 2111), or use the "
         "built-in emulator, which serves a simulated LMS100 on this computer. Recordings "
         "(ROS 2 and ROS 1 bags, CARMEN logs) replay through the same mapper (File \u25b8 Open "
         "Recording).</p>"
         "<p>The map is built with a Hector-style scan matcher and saved as a map_server map "
         "(File \u25b8 Save Map).</p>"
         "<p>For headless use (record, replay, map, export) see <code>lidarmap-cli</code>.</p>")
          .arg(QString::fromLatin1(kAppName), QString::fromLatin1(kAppVersion)));
}

}  // namespace lidarmap::app
