// The Source controls in the real main window: play/pause, step and seek of a replayed
// recording change the scan shown; recording the built-in emulator's stream from the GUI gives a
// bag that opens again; closing while recording asks and still closes the bag cleanly; the
// settings file keeps the window's layout, the recent files, the last connection and the Live
// Scan dock's Raw | Filtered and point colour; a recording dropped onto the window opens.

#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QDropEvent>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QSlider>
#include <QTemporaryDir>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <QUrl>
#include <QtTest>
#include <cmath>

#include "io/recording_io.h"
#include "main_window.h"
#include "replay_controls.h"
#include "scan_view.h"
#include "sim/simulated_scanner.h"
#include "test_support.h"
#include "theme.h"

using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;
using lidarmap::widgets::ScanView;

namespace {

constexpr double kFirstStamp = 1.7e9;

// `seconds` of the simulated lab tour at 50 Hz as a ROS bag; scan k is stamped
// kFirstStamp + k * 0.02 s.
bool writeLabBag(const QString& path, double seconds) {
  lidarmap::sim::SimulatedScanner scanner(lidarmap::sim::World::builtin("lab"),
                                          lidarmap::sim::RobotPath::builtinFor("lab"));
  const lidarmap::sim::BeamGeometry g;
  lidarmap::io::Recording rec;
  const auto n = static_cast<uint64_t>(seconds / g.scan_period) + 1;
  for (uint64_t k = 0; k < n; ++k) {
    lidarmap::io::RecordedScan r;
    r.scan = scanner.scan(k, g).scan;
    r.scan.stamp = kFirstStamp + static_cast<double>(k) * g.scan_period;
    rec.scans.push_back(std::move(r));
  }
  return lidarmap::io::writeRosBag(rec, path.toStdString()).ok();
}

// Which scan of the lab bag the window shows (by its stamp), or -1.
long shownScanIndex(const MainWindow& w) {
  const auto s = w.lastSnapshot();
  if (!s || !s->scan) return -1;
  return std::lround((s->scan->stamp - kFirstStamp) / 0.02);
}

// View > Live Scan > Point Colour's action for `mode` (null if there is none).
QAction* colourAction(const MainWindow& w, ScanView::ColourMode mode) {
  auto* menu = w.findChild<QMenu*>(QStringLiteral("scanColourMenu"));
  if (!menu) return nullptr;
  for (QAction* a : menu->actions()) {
    if (a->data().toInt() == static_cast<int>(mode)) return a;
  }
  return nullptr;
}

void screenshot(QWidget& w, const char* name) {
  const QString path = lidarmap::testing::screenshotPath(QString::fromLatin1(name));
  QVERIFY2(w.grab().save(path, "PNG"), qPrintable(path));
  qInfo("screenshot: %s", qPrintable(path));
}

// Clicks `button` of the message box that is (or soon will be) open.
void answerMessageBox(QMessageBox::StandardButton button) {
  QTimer::singleShot(200, [button] {
    for (QWidget* top : QApplication::topLevelWidgets()) {
      auto* box = qobject_cast<QMessageBox*>(top);
      if (box && box->isVisible()) {
        box->button(button)->click();
        return;
      }
    }
  });
}

// A synthetic drag of `path` onto `w`, then a drop if entered; returns whether it was accepted.
bool dropFile(QWidget& w, const QString& path) {
  QMimeData mime;
  mime.setUrls({QUrl::fromLocalFile(path)});
  const QPoint at = w.rect().center();
  QDragEnterEvent enter(at, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&w, &enter);
  if (!enter.isAccepted()) return false;
  QDropEvent drop(at, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&w, &drop);
  return drop.isAccepted();
}

}  // namespace

class GuiSourceTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    lidarmap::app::applyDarkTheme(*qApp);
    QVERIFY(dir_.isValid());
    bag_ = dir_.filePath(QStringLiteral("lab20.bag"));
    QVERIFY(writeLabBag(bag_, 20.0));  // 1001 scans
  }

  void pauseStepAndSeekChangeTheScanShown() {
    MainWindowOptions o;
    o.connect_at_start = false;
    o.replay_speed = 0.25;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(!w.replayBar()->isVisible());
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(w.replayBar()->isVisible(), 10000);
    QTRY_VERIFY_WITH_TIMEOUT(shownScanIndex(w) >= 3, 10000);
    lidarmap::app::ReplayControls* rc = w.replayControls();

    // Pause: the scan shown stays.
    QTest::mouseClick(rc->playButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->replay.paused, 3000);
    QTest::qWait(300);
    const long paused_at = shownScanIndex(w);
    QTest::qWait(300);
    QCOMPARE(shownScanIndex(w), paused_at);

    // Step: exactly the next scan.
    QTest::mouseClick(rc->stepButton(), Qt::LeftButton);
    QTRY_COMPARE_WITH_TIMEOUT(shownScanIndex(w), paused_at + 1, 3000);
    QTest::mouseClick(rc->stepButton(), Qt::LeftButton);
    QTRY_COMPARE_WITH_TIMEOUT(shownScanIndex(w), paused_at + 2, 3000);
    QTest::qWait(200);
    QCOMPARE(shownScanIndex(w), paused_at + 2);  // still paused after the steps

    // Seek with the slider (as a click on its groove does): the scan there shows, the map
    // starts afresh from it.
    rc->slider()->setValue(700);
    QTRY_COMPARE_WITH_TIMEOUT(shownScanIndex(w), 700L, 3000);
    QTRY_COMPARE_WITH_TIMEOUT(rc->sliderValue(), 701, 3000);
    QVERIFY2(rc->timeText().contains(QStringLiteral("14.0 s / 20.0 s")), qPrintable(rc->timeText()));
    QVERIFY2(rc->timeText().contains(QStringLiteral("of 1001")), qPrintable(rc->timeText()));
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->trajectory->size() <= 2, 3000);
    // And back.
    w.seekReplay(100);
    QTRY_COMPARE_WITH_TIMEOUT(shownScanIndex(w), 100L, 3000);
    screenshot(w, "replay_paused_seek.png");

    // Speed 16x and play on: the replay moves on from 101.
    w.setReplaySpeed(16.0);
    QCOMPARE(w.replaySpeed(), 16.0);
    QTest::mouseClick(rc->playButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(!w.lastSnapshot()->replay.paused, 3000);
    QTRY_COMPARE_WITH_TIMEOUT(w.lastSnapshot()->replay.speed, 16.0, 3000);
    QTRY_VERIFY_WITH_TIMEOUT(shownScanIndex(w) > 150, 10000);
  }

  void recordDialogNamesMcapByDefaultAndRos1OnRequest() {
    QCOMPARE(MainWindow::withRecordingSuffix(QStringLiteral("/d/run"), false), QStringLiteral("/d/run.mcap"));
    QCOMPARE(MainWindow::withRecordingSuffix(QStringLiteral("/d/run.mcap"), false), QStringLiteral("/d/run.mcap"));
    QCOMPARE(MainWindow::withRecordingSuffix(QStringLiteral("/d/run"), true), QStringLiteral("/d/run.bag"));
    QVERIFY(MainWindow::looksLikeRecording(QStringLiteral("/d/run.mcap")));
    QVERIFY(MainWindow::looksLikeRecording(QStringLiteral("/d/run.db3")));
    QVERIFY(MainWindow::looksLikeRecording(QStringLiteral("/d/run.mcap.active")));
  }

  // File > Record writes MCAP by default and ROS 1 bags on request: both open byte-exact.
  void recordingTheEmulatorGivesABagThatOpens_data() {
    QTest::addColumn<QString>("name");
    QTest::newRow("mcap") << QStringLiteral("recorded.mcap");
    QTest::newRow("ros1") << QStringLiteral("recorded.bag");
  }
  void recordingTheEmulatorGivesABagThatOpens() {
    QFETCH(QString, name);
    const QString path = dir_.filePath(name);
    MainWindowOptions o;
    MainWindow w(o);  // the built-in emulator
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->source_status.connected,
                             15000);
    QSignalSpy finished(&w, &MainWindow::recordingFinished);
    w.startRecording(path);
    QTRY_VERIFY_WITH_TIMEOUT(w.recording(), 3000);
    // Written as PATH.active until it is stopped.
    QVERIFY(QFileInfo::exists(path + QStringLiteral(".active")));
    QVERIFY(!QFileInfo::exists(path));
    QTRY_VERIFY_WITH_TIMEOUT(w.recordingText().contains(QStringLiteral("REC")), 2000);
    QTest::qWait(1500);  // ~75 scans at 50 Hz
    QVERIFY2(!w.recordingText().contains(QStringLiteral(" 0 scans")), qPrintable(w.recordingText()));
    screenshot(w, "recording_indicator.png");
    w.stopRecording();
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 5000);
    QVERIFY(finished.at(0).at(1).toBool());
    QVERIFY(!w.recording());
    QVERIFY(QFileInfo::exists(path));
    QVERIFY(!QFileInfo::exists(path + QStringLiteral(".active")));

    auto rec = lidarmap::io::openRecording(path.toStdString());
    QVERIFY2(rec.ok(), rec.ok() ? "" : rec.error().c_str());
    QCOMPARE(QString::fromStdString(rec->format),
             name.endsWith(QStringLiteral(".mcap")) ? QStringLiteral("mcap") : QStringLiteral("rosbag"));
    QVERIFY2(rec->scans.size() >= 50, qPrintable(QString::number(rec->scans.size())));
    QCOMPARE(rec->scans.front().scan.ranges.size(), std::size_t{541});
    // Byte-exact: each scan with its CoLa-A telegram and host receive time, and the device's
    // configuration, as lidarmap-cli record writes them.
    QVERIFY(QString::fromStdString(rec->scans.front().raw_telegram)
                .startsWith(QStringLiteral("sSN LMDscandata")));
    QVERIFY(rec->scans.back().host_stamp > 1.7e9);
    QVERIFY2(QString::fromStdString(rec->device_config).contains(QStringLiteral("LMS10x_FieldEval")),
             rec->device_config.c_str());
    QVERIFY(w.lastRecordingMessage().contains(QString::number(rec->scans.size())));

    // The window replays it.
    QVERIFY(w.openRecording(path));
    QTRY_VERIFY_WITH_TIMEOUT(w.sourceOpen() && w.lastSnapshot()->replay.active, 10000);
    QCOMPARE(w.lastSnapshot()->replay.size, rec->scans.size());
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->total_scans > 0, 5000);
  }

  void closingWhileRecordingAsksAndClosesTheBag() {
    const QString path = dir_.filePath(QStringLiteral("closing.bag"));
    {
      MainWindow w;
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->source_status.connected,
                               15000);
      w.startRecording(path);
      QTRY_VERIFY_WITH_TIMEOUT(w.recording(), 3000);
      QTest::qWait(500);
      answerMessageBox(QMessageBox::Cancel);
      QVERIFY(!w.close());  // asked, and Cancel keeps the window and the recording
      QVERIFY(w.isVisible());
      QVERIFY(w.recording());
      answerMessageBox(QMessageBox::Yes);
      QVERIFY(w.close());
    }  // the worker closes the bag as its thread ends
    QVERIFY(QFileInfo::exists(path));
    QVERIFY(!QFileInfo::exists(path + QStringLiteral(".active")));
    auto rec = lidarmap::io::openRecording(path.toStdString());
    QVERIFY2(rec.ok(), rec.ok() ? "" : rec.error().c_str());
    QVERIFY(rec->scans.size() >= 10);

    // Without confirmation (tests, scripted use): closing stops and keeps the recording.
    const QString quiet = dir_.filePath(QStringLiteral("quiet.bag"));
    {
      MainWindowOptions o;
      o.confirm_close = false;
      MainWindow w(o);
      w.show();
      QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->source_status.connected,
                               15000);
      w.startRecording(quiet);
      QTRY_VERIFY_WITH_TIMEOUT(w.recording(), 3000);
      QTest::qWait(300);
      QVERIFY(w.close());
    }
    QVERIFY(QFileInfo::exists(quiet));
    QVERIFY(lidarmap::io::openRecording(quiet.toStdString()).ok());
  }

  void settingsRecentFilesAndDragAndDrop() {
    const QString ini = dir_.filePath(QStringLiteral("settings.ini"));
    const QString other = dir_.filePath(QStringLiteral("lab5.bag"));
    QVERIFY(writeLabBag(other, 5.0));
    QSize saved_size;
    {
      MainWindowOptions o;
      o.connect_at_start = false;
      o.settings_file = ini;
      MainWindow w(o);
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      QVERIFY(w.recentFiles().isEmpty());
      w.resize(1200, 760);
      w.costmapDock()->hide();
      auto* source = w.findChild<QComboBox*>(QStringLiteral("sourceBox"));
      auto* world = w.findChild<QComboBox*>(QStringLiteral("worldBox"));
      QVERIFY(source && world);
      world->setCurrentText(QStringLiteral("corridor"));
      QVERIFY(w.openRecording(bag_));
      QTRY_VERIFY_WITH_TIMEOUT(w.sourceOpen(), 10000);
      // A non-recording is refused by the drop; a recording opens.
      QVERIFY(!dropFile(w, ini));
      QVERIFY(dropFile(w, other));
      QTRY_VERIFY_WITH_TIMEOUT(w.sourceOpen() && w.lastSnapshot() &&
                                   QString::fromStdString(w.lastSnapshot()->source)
                                       .contains(QStringLiteral("lab5.bag")),
                               10000);
      QCOMPARE(w.recentFiles(), QStringList({other, bag_}));
      source->setEditText(QStringLiteral("10.0.0.7:2111"));  // the last live connection
      // The Live Scan dock: Filtered, coloured by RSSI (the defaults are Raw and plain).
      QCOMPARE(w.scanView()->scanKind(), ScanView::ScanKind::Raw);
      QCOMPARE(w.scanView()->colourMode(), ScanView::ColourMode::Plain);
      auto* filtered = w.findChild<QToolButton*>(QStringLiteral("scanFilteredButton"));
      QVERIFY(filtered);
      QTest::mouseClick(filtered, Qt::LeftButton);
      QCOMPARE(w.scanView()->scanKind(), ScanView::ScanKind::Filtered);
      QAction* by_rssi = colourAction(w, ScanView::ColourMode::Rssi);
      QVERIFY(by_rssi);
      by_rssi->trigger();
      QCOMPARE(w.scanView()->colourMode(), ScanView::ColourMode::Rssi);
      screenshot(w, "dropped_recording.png");
      saved_size = w.size();  // 1200 wide; as high as the docks let it be
      QCOMPARE(saved_size.width(), 1200);
      QVERIFY(w.close());
    }
    QVERIFY(QFileInfo::exists(ini));
    {
      MainWindowOptions o;
      o.connect_at_start = false;
      o.settings_file = ini;
      o.restore_last_connection = true;
      MainWindow w(o);
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      QCOMPARE(w.size(), saved_size);
      QVERIFY(w.size() != QSize(1440, 880));  // not the default size
      QVERIFY(!w.costmapDock()->isVisible());
      QCOMPARE(w.recentFiles(), QStringList({other, bag_}));
      auto* source = w.findChild<QComboBox*>(QStringLiteral("sourceBox"));
      auto* world = w.findChild<QComboBox*>(QStringLiteral("worldBox"));
      QCOMPARE(source->currentText(), QStringLiteral("10.0.0.7:2111"));
      QCOMPARE(world->currentText(), QStringLiteral("corridor"));
      // The Live Scan dock's choices, with the button and the menu showing them.
      QCOMPARE(w.scanView()->scanKind(), ScanView::ScanKind::Filtered);
      QVERIFY(w.findChild<QToolButton*>(QStringLiteral("scanFilteredButton"))->isChecked());
      QVERIFY(!w.findChild<QToolButton*>(QStringLiteral("scanRawButton"))->isChecked());
      QCOMPARE(w.scanView()->colourMode(), ScanView::ColourMode::Rssi);
      QVERIFY(colourAction(w, ScanView::ColourMode::Rssi)->isChecked());
      QVERIFY(!colourAction(w, ScanView::ColourMode::Plain)->isChecked());
      // File > Open Recent opens the newest first.
      auto* recent = w.findChild<QMenu*>(QStringLiteral("recentMenu"));
      QVERIFY(recent);
      QAction* first = recent->actions().value(0);
      QVERIFY(first);
      QCOMPARE(first->data().toString(), other);
      first->trigger();
      QTRY_VERIFY_WITH_TIMEOUT(w.sourceOpen() && w.lastSnapshot() &&
                                   w.lastSnapshot()->replay.active,
                               10000);
      screenshot(w, "restored_settings.png");
    }
    // Without a settings file nothing is read: the defaults.
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    QVERIFY(w.recentFiles().isEmpty());
    QVERIFY(w.costmapDock()->isVisibleTo(&w));
    QCOMPARE(w.scanView()->scanKind(), ScanView::ScanKind::Raw);
    QCOMPARE(w.scanView()->colourMode(), ScanView::ColourMode::Plain);
  }

  // A settings file with names this version does not know keeps the defaults.
  void unknownScanSettingsKeepTheDefaults() {
    const QString ini = dir_.filePath(QStringLiteral("odd.ini"));
    {
      QSettings s(ini, QSettings::IniFormat);
      s.setValue(QStringLiteral("scan/kind"), QStringLiteral("smoothed"));
      s.setValue(QStringLiteral("scan/colour"), 3);
    }
    MainWindowOptions o;
    o.connect_at_start = false;
    o.settings_file = ini;
    MainWindow w(o);
    QCOMPARE(w.scanView()->scanKind(), ScanView::ScanKind::Raw);
    QCOMPARE(w.scanView()->colourMode(), ScanView::ColourMode::Plain);
    QVERIFY(colourAction(w, ScanView::ColourMode::Plain)->isChecked());
  }

 private:
  QTemporaryDir dir_;
  QString bag_;
};

QTEST_MAIN(GuiSourceTest)
#include "gui_source_test.moc"
