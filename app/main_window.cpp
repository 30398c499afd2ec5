#include "main_window.h"

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QFileDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QStatusBar>
#include <QToolBar>
#include <algorithm>

#include "app_info.h"
#include "scan_view.h"
#include "sim/world.h"
#include "theme.h"

namespace lidarmap::app {

namespace {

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

}  // namespace

MainWindow::MainWindow(MainWindowOptions options, QWidget* parent)
    : QMainWindow(parent), options_(std::move(options)) {
  setObjectName(QStringLiteral("MainWindow"));
  setWindowTitle(QString::fromLatin1(kAppName));
  setWindowIcon(appIcon());

  scan_view_ = new widgets::ScanView(this);
  scan_view_->setObjectName(QStringLiteral("scanView"));
  setCentralWidget(scan_view_);

  createActions();
  createMenus();
  createConnectionBar();
  createStatusBar();

  worker_thread_.setObjectName(QStringLiteral("mapping worker"));
  worker_ = new MappingWorker(options_.source_factory);
  worker_->moveToThread(&worker_thread_);
  connect(&worker_thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(worker_, &MappingWorker::snapshotReady, this, &MainWindow::onSnapshot);
  connect(worker_, &MappingWorker::sourceStarted, this, &MainWindow::onSourceStarted);
  connect(worker_, &MappingWorker::sourceFailed, this, &MainWindow::onSourceFailed);
  connect(worker_, &MappingWorker::sourceStopped, this, &MainWindow::onSourceStopped);
  worker_thread_.start();

  resize(1280, 860);
  updateConnectionUi();
  if (options_.connect_at_start) connectToSource(options_.source, options_.world);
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

  screenshot_action_ = new QAction(tr("Save &Screenshot\u2026"), this);
  screenshot_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
  connect(screenshot_action_, &QAction::triggered, this, &MainWindow::saveScreenshot);

  quit_action_ = new QAction(tr("&Quit"), this);
  quit_action_->setShortcut(QKeySequence::Quit);
  quit_action_->setMenuRole(QAction::QuitRole);
  connect(quit_action_, &QAction::triggered, this, &QWidget::close);

  fit_action_ = new QAction(fitIcon(), tr("&Fit"), this);
  fit_action_->setShortcuts({QKeySequence(Qt::CTRL | Qt::Key_0), QKeySequence(Qt::Key_F)});
  fit_action_->setToolTip(tr("Fit the scan into the view and follow it (also: double click)"));
  connect(fit_action_, &QAction::triggered, scan_view_, &widgets::ScanView::fit);

  zoom_in_action_ = new QAction(tr("Zoom &In"), this);
  zoom_in_action_->setShortcuts({QKeySequence::ZoomIn, QKeySequence(Qt::CTRL | Qt::Key_Equal)});
  connect(zoom_in_action_, &QAction::triggered, scan_view_, &widgets::ScanView::zoomIn);

  zoom_out_action_ = new QAction(tr("Zoom &Out"), this);
  zoom_out_action_->setShortcut(QKeySequence::ZoomOut);
  connect(zoom_out_action_, &QAction::triggered, scan_view_, &widgets::ScanView::zoomOut);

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
  file->addAction(screenshot_action_);
  file->addSeparator();
  file->addAction(quit_action_);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->setObjectName(QStringLiteral("viewMenu"));
  view->addAction(fit_action_);
  view->addAction(zoom_in_action_);
  view->addAction(zoom_out_action_);
  view->addSeparator();
  view->addAction(rings_action_);
  view->addAction(band_action_);
  view->addAction(fov_action_);
  view->addAction(contour_action_);
  view->addSeparator();  // the toolbar's toggle is added by createConnectionBar()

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

  bar->addSeparator();
  bar->addAction(connect_action_);
  bar->addAction(disconnect_action_);
  bar->addSeparator();
  bar->addAction(fit_action_);

  if (QMenu* view = menuBar()->findChild<QMenu*>(QStringLiteral("viewMenu"))) {
    view->addAction(bar->toggleViewAction());
  }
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
  state_label_ = label("stateLabel", 150);
  source_label_ = label("sourceLabel", 0);
  rate_label_ = label("rateLabel", 110);
  dropped_label_ = label("droppedLabel", 100);
  total_label_ = label("totalLabel", 110);
  bar->addWidget(state_label_);
  bar->addWidget(source_label_, 1);
  bar->addPermanentWidget(rate_label_);
  bar->addPermanentWidget(dropped_label_);
  bar->addPermanentWidget(total_label_);
  session::Snapshot empty;
  empty.source_status.state = "disconnected";
  updateStatus(empty);
}

QString MainWindow::stateText() const { return state_text_; }

QString MainWindow::statisticsText() const {
  return rate_label_->text() + QStringLiteral(" \u00b7 ") + dropped_label_->text() +
         QStringLiteral(" \u00b7 ") + total_label_->text();
}

bool MainWindow::connectToSource(const QString& source, const QString& world) {
  const Result<session::SourceSpec> parsed = session::parseSourceSpec(source.toStdString());
  if (!parsed) {
    const QString message = QString::fromStdString(parsed.error());
    source_label_->setText(tr("Cannot connect: %1").arg(message));
    setStyleIfChanged(source_label_, QStringLiteral("color: #e05d5d;"));
    return false;
  }
  session::SourceSpec spec = parsed.value();
  if (spec.kind == session::SourceSpec::Kind::kEmulator) spec.world = world.toStdString();
  if (source_box_->currentText() != source) source_box_->setEditText(source);
  if (!world.isEmpty() && world_box_->currentText() != world) {
    if (world_box_->findText(world) < 0) world_box_->addItem(world);
    world_box_->setCurrentText(world);
  }
  connecting_ = true;
  state_text_ = tr("connecting");
  state_label_->setText(QStringLiteral("<span style=\"color:%1\">\u25cf</span> %2")
                            .arg(stateColour("connecting", false), state_text_));
  scan_view_->setPlaceholderText(
      tr("Connecting to %1\u2026")
          .arg(QString::fromStdString(spec.kind == session::SourceSpec::Kind::kEmulator
                                          ? "the built-in emulator"
                                          : spec.text())));
  updateConnectionUi();
  MappingWorker* worker = worker_;
  QMetaObject::invokeMethod(
      worker_, [worker, spec] { worker->connectToSource(spec); }, Qt::QueuedConnection);
  return true;
}

void MainWindow::connectFromBar() {
  connectToSource(source_box_->currentText(), world_box_->currentText());
}

void MainWindow::disconnectSource() {
  MappingWorker* worker = worker_;
  QMetaObject::invokeMethod(
      worker_, [worker] { worker->disconnectSource(); }, Qt::QueuedConnection);
}

void MainWindow::onSnapshot(std::shared_ptr<const session::Snapshot> snapshot) {
  if (!snapshot) return;
  snapshot_ = std::move(snapshot);
  const session::Snapshot& s = *snapshot_;
  // The view repaints only for a new scan; the labels only change when their text does.
  if (s.scan && s.scan != shown_scan_) {
    shown_scan_ = s.scan;
    scan_view_->setScan(*s.scan);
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
    scan_view_->setPlaceholderText(QStringLiteral("%1 \u2014 %2")
                                       .arg(QString::fromStdString(s.source_status.state),
                                            QString::fromStdString(s.source_status.message)));
  }
  updateStatus(s);
}

void MainWindow::updateStatus(const session::Snapshot& s) {
  const session::SourceStatus& st = s.source_status;
  state_text_ = QString::fromStdString(st.state.empty() ? std::string("disconnected") : st.state);
  state_label_->setText(QStringLiteral("<span style=\"color:%1\">\u25cf</span> %2")
                            .arg(stateColour(st.state, st.connected), state_text_));
  state_label_->setToolTip(QString::fromStdString(st.message));
  setStyleIfChanged(source_label_, QStringLiteral("color: #9aa5b4;"));
  source_label_->setText(
      QString::fromStdString(st.message.empty() ? s.source : s.source + " \u2014 " + st.message));
  rate_label_->setText(tr("%1 scans/s").arg(s.scans_per_second, 0, 'f', 1));
  dropped_label_->setText(tr("dropped %1").arg(s.dropped));
  setStyleIfChanged(dropped_label_, s.dropped > 0 ? QStringLiteral("color: #e0a83c;") : QString());
  dropped_label_->setToolTip(
      tr("Scans lost before they reached LidarMap (telegram counter gaps, full queue); "
         "%1 telegrams could not be decoded")
          .arg(st.rejected));
  total_label_->setText(tr("total %1").arg(s.total_scans));
}

void MainWindow::onSourceStarted(const QString& description) {
  connecting_ = false;
  source_open_ = true;
  setWindowTitle(QStringLiteral("%1 \u2014 %2").arg(QString::fromLatin1(kAppName), description));
  scan_view_->setPlaceholderText(tr("Waiting for the first scan from %1\u2026").arg(description));
  updateConnectionUi();
}

void MainWindow::onSourceFailed(const QString& message) {
  connecting_ = false;
  source_open_ = false;
  state_text_ = tr("error");
  state_label_->setText(QStringLiteral("<span style=\"color:%1\">\u25cf</span> %2")
                            .arg(stateColour("error", false), state_text_));
  state_label_->setToolTip(message);
  source_label_->setText(message);
  setStyleIfChanged(source_label_, QStringLiteral("color: #e05d5d;"));
  scan_view_->setPlaceholderText(tr("Could not connect: %1").arg(message));
  updateConnectionUi();
}

void MainWindow::onSourceStopped() {
  source_open_ = false;
  setWindowTitle(QString::fromLatin1(kAppName));
  scan_view_->setPlaceholderText(tr("Disconnected \u2014 connect a source"));
  if (scan_view_->hasScan())
    scan_view_->setStale(true, tr("Disconnected \u2014 showing the last scan"));
  updateConnectionUi();
}

void MainWindow::onSourceTextChanged(const QString& text) {
  world_box_->setEnabled(isEmulatorText(text));
}

void MainWindow::updateConnectionUi() {
  connect_action_->setEnabled(!connecting_);
  connect_action_->setText(source_open_ ? tr("Re&connect") : tr("&Connect"));
  disconnect_action_->setEnabled(source_open_ || connecting_);
  world_box_->setEnabled(isEmulatorText(source_box_->currentText()));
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
    QMessageBox::warning(this, tr("Save Screenshot"),
                         tr("Could not write %1.").arg(QDir::toNativeSeparators(path)));
  }
}

void MainWindow::showAbout() {
  QMessageBox::about(
      this, tr("About %1").arg(QString::fromLatin1(kAppName)),
      tr("<h3>%1 %2</h3>"
         "<p>Maps indoor spaces with a SICK LMS100 laser scanner.</p>"
         "<p>Connect to a device by its address (HOST:PORT, CoLa-A on port 2111), or use the "
         "built-in emulator, which serves a simulated LMS100 on this computer.</p>"
         "<p>For headless use (record, replay, map, export) see <code>lidarmap-cli</code>.</p>")
          .arg(QString::fromLatin1(kAppName), QString::fromLatin1(kAppVersion)));
}

}  // namespace lidarmap::app
