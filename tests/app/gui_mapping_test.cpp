// Mapping in the real main window: a simulated recording replayed through the mapper (the map
// grows, the pose moves), Save Map through the same slot the File menu uses, Reset Map, the
// replay speed control, and failures shown without blocking.

#include <QApplication>
#include <QComboBox>
#include <QFileInfo>
#include <QMessageBox>
#include <QDockWidget>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "io/map_file.h"
#include "io/recording_io.h"
#include "main_window.h"
#include "message_panel.h"
#include "map_view.h"
#include "session/map_image.h"
#include "sim/simulated_scanner.h"
#include "test_support.h"
#include "testing/mapper_testing.h"
#include "testing/sim_recording.h"
#include "theme.h"

using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;

namespace {

bool writeLabBag(const QString& path, double seconds) {
  return lidarmap::testing::writeSimulatedBag(path.toStdString(), "lab", seconds);
}

// Writes `seconds` of the simulated lab tour (50 Hz, ground truth, odometry) as a ROS bag.

double moved(const lidarmap::session::Snapshot& s) { return std::hypot(s.pose.x, s.pose.y); }

}  // namespace

class GuiMappingTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    lidarmap::app::applyDarkTheme(*qApp);
    QVERIFY(dir_.isValid());
    bag_ = dir_.filePath(QStringLiteral("lab60.bag"));
    QVERIFY(writeLabBag(bag_, 60.0));
  }

  // The Mapper box switches a running replay to the particle filter: mapping restarts (with a
  // note), the view then shows the best particle's map and every particle's pose.
  void switchesToTheParticleFilterAndShowsItsParticles() {
    MainWindowOptions o;
    o.connect_at_start = false;
    o.session.publish_interval = std::chrono::milliseconds(50);
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* box = w.findChild<QComboBox*>(QStringLiteral("mapperBox"));
    QVERIFY(box);
    QCOMPARE(box->currentText(), QStringLiteral("Hector"));
    w.setReplaySpeed(2.0);
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->map, 20000);
    QVERIFY(!w.lastSnapshot()->particles);  // Hector has none
    const uint64_t scans_before = w.lastSnapshot()->total_scans;
    const int index = box->findText(QStringLiteral("Particle filter"));
    QVERIFY(index >= 0);
    box->setCurrentIndex(index);
    emit box->activated(index);
    QVERIFY2(w.statusBar()->currentMessage().contains(QStringLiteral("restarts")),
             qPrintable(w.statusBar()->currentMessage()));
    const auto ready = [&w] {
      const auto s = w.lastSnapshot();
      return s && s->particles && s->particles->size() == 30u && s->map &&
             lidarmap::testing::counterOf(*s, "updates") >= 8 &&
             w.mapView()->particles() == s->particles;
    };
    QTRY_VERIFY_WITH_TIMEOUT(ready(), 30000);
    const auto s = w.lastSnapshot();
    QVERIFY(s->total_scans > scans_before);  // the same replay went on
    // Mapping restarted: the filter has seen fewer scans than the session.
    QVERIFY(s->trajectory->size() < s->total_scans);
    QVERIFY(s->best_particle >= 0 && s->best_particle < 30);
    for (const auto& p : *s->particles)
      QVERIFY2(std::hypot(p.x - s->pose.x, p.y - s->pose.y) < 0.5,
               qPrintable(QStringLiteral("particle at %1, %2; pose %3, %4")
                              .arg(p.x).arg(p.y).arg(s->pose.x).arg(s->pose.y)));
    QTRY_VERIFY_WITH_TIMEOUT(w.mapView()->map() == w.lastSnapshot()->map, 2000);
    const QString path = lidarmap::testing::screenshotPath(QStringLiteral("main_window_rbpf.png"));
    QVERIFY2(w.grab().save(path, "PNG"), qPrintable(path));
    qInfo("screenshot: %s", qPrintable(path));
    w.disconnectSource();
    QTRY_VERIFY_WITH_TIMEOUT(!w.sourceOpen(), 5000);
  }

  // (a) + (b): replay at max speed, watch the map grow, then save it and read it back.
  void replaysARecordingAndSavesTheMap() {
    MainWindowOptions o;
    o.connect_at_start = false;
    // At max speed the mapper gets through the minute in well under a second; map images every
    // 50 ms (instead of 200) let the test watch several of them arrive.
    o.session.publish_interval = std::chrono::milliseconds(50);
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setReplaySpeed(0.0);
    QCOMPARE(w.findChild<QComboBox*>(QStringLiteral("speedBox"))->currentText(),
             QStringLiteral("max"));
    QVERIFY(w.openRecording(bag_));

    // The map grows while the replay runs: several map revisions, each a bigger known area.
    uint64_t revisions_seen = 0;
    std::size_t last_known = 0;
    bool grew = false;
    const auto watch = [&] {
      const auto s = w.lastSnapshot();
      if (s && s->map && s->map->revision > revisions_seen) {
        revisions_seen = s->map->revision;
        grew = grew || (last_known > 0 && s->map->known_cells > last_known);
        last_known = s->map->known_cells;
      }
      return s && s->map && s->map->revision > 5 && s->map->known_cells > 15000 && moved(*s) > 2.0;
    };
    QTRY_VERIFY2_WITH_TIMEOUT(
        watch(),
        qPrintable(QStringLiteral("revision %1, %2 known cells, moved %3 m, %4 scans")
                       .arg(revisions_seen)
                       .arg(last_known)
                       .arg(w.lastSnapshot() ? moved(*w.lastSnapshot()) : 0.0)
                       .arg(w.lastSnapshot() ? w.lastSnapshot()->total_scans : 0)),
        20000);
    QVERIFY(grew);
    QTRY_VERIFY_WITH_TIMEOUT(!w.sourceOpen() && w.lastSnapshot()->source_status.finished, 20000);
    const auto s = w.lastSnapshot();
    QCOMPARE(s->total_scans, uint64_t{3001});
    QCOMPARE(s->trajectory->size(), std::size_t{3001});
    QVERIFY(s->replay.active);
    QCOMPARE(s->replay.speed, 0.0);
    QVERIFY(QString::fromStdString(s->source).contains(QStringLiteral("lab60.bag")));
    QCOMPARE(w.mapView()->map(), s->map);
    QVERIFY(w.mapView()->banner().contains(QStringLiteral("Replay finished")));
    const QString status = w.mappingText();
    QVERIFY2(status.contains(QStringLiteral("updates")) && status.contains(QStringLiteral("map ")),
             qPrintable(status));
    const QString shot = lidarmap::testing::screenshotPath(QStringLiteral("map_replay.png"));
    QVERIFY2(w.grab().save(shot, "PNG"), qPrintable(shot));
    qInfo("screenshot: %s (%llu map revisions, %zu known cells)", qPrintable(shot),
          static_cast<unsigned long long>(s->map->revision), s->map->known_cells);

    // Save Map, as the menu does after its dialog; the worker answers with a signal.
    const QString yaml = dir_.filePath(QStringLiteral("saved/lab.yaml"));
    QVERIFY(QDir().mkpath(QFileInfo(yaml).absolutePath()));
    QSignalSpy saved(&w, &MainWindow::mapSaved);
    w.saveMapTo(yaml);
    QTRY_COMPARE_WITH_TIMEOUT(saved.count(), 1, 10000);
    QVERIFY2(saved.first().at(1).toBool(), qPrintable(saved.first().at(2).toString()));
    QVERIFY(w.lastSaveMessage().contains(QStringLiteral("lab.yaml")));
    QVERIFY(QFileInfo::exists(dir_.filePath(QStringLiteral("saved/lab.pgm"))));

    const auto loaded = lidarmap::io::loadMap(yaml.toStdString());
    QVERIFY2(loaded.ok(), loaded.error().c_str());
    const lidarmap::io::OccupancyMap expected = lidarmap::session::cropToKnown(*s->map, 5);
    QCOMPARE(loaded->map.width, expected.width);
    QCOMPARE(loaded->map.height, expected.height);
    QCOMPARE(loaded->map.resolution, s->map->resolution);
    QVERIFY(std::abs(loaded->map.origin_x - expected.origin_x) < 1e-6);
    QVERIFY(std::abs(loaded->map.origin_y - expected.origin_y) < 1e-6);
    // Trinary: the walls come back occupied, the free space free.
    std::size_t occupied = 0, free = 0;
    for (int8_t v : loaded->map.data) {
      occupied += v == 100 ? 1 : 0;
      free += v == 0 ? 1 : 0;
    }
    QVERIFY2(occupied > 500 && free > 15000,
             qPrintable(QStringLiteral("%1 occupied, %2 free").arg(occupied).arg(free)));
  }

  // Save and reset while a replay runs (1x), and the speed control reaching the player.
  void saveResetAndSpeedWhileReplaying() {
    MainWindowOptions o;
    o.connect_at_start = false;
    o.open_recording = bag_;  // as --open does
    o.replay_speed = 2.0;     // as --speed 2 does
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTRY_VERIFY_WITH_TIMEOUT(
        w.lastSnapshot() && w.lastSnapshot()->has_pose && moved(*w.lastSnapshot()) > 0.5, 15000);
    QCOMPARE(w.lastSnapshot()->replay.speed, 2.0);
    w.setReplaySpeed(4.0);
    QTRY_COMPARE_WITH_TIMEOUT(w.lastSnapshot()->replay.speed, 4.0, 3000);
    QCOMPARE(w.findChild<QComboBox*>(QStringLiteral("speedBox"))->currentText(),
             QStringLiteral("4\u00d7"));
    QVERIFY(w.sourceOpen());

    QSignalSpy saved(&w, &MainWindow::mapSaved);
    w.saveMapTo(dir_.filePath(QStringLiteral("live.yaml")));
    QTRY_COMPARE_WITH_TIMEOUT(saved.count(), 1, 5000);
    QVERIFY2(saved.first().at(1).toBool(), qPrintable(saved.first().at(2).toString()));
    QVERIFY(lidarmap::io::loadMap(dir_.filePath(QStringLiteral("live.yaml")).toStdString()).ok());

    const uint64_t revision = w.lastSnapshot()->map->revision;
    const std::size_t poses = w.lastSnapshot()->trajectory->size();
    w.resetMap();
    // Mapping starts afresh: a short path from a new origin, newer map revisions.
    QTRY_VERIFY_WITH_TIMEOUT(
        w.lastSnapshot()->trajectory->size() < poses / 2 || !w.lastSnapshot()->has_pose, 3000);
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->map && w.lastSnapshot()->map->revision > revision,
                             3000);
    QVERIFY(w.sourceOpen());  // the replay went on
  }

  void savingWithoutAMapSaysSoWithoutBlocking() {
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QSignalSpy saved(&w, &MainWindow::mapSaved);
    w.saveMapTo(dir_.filePath(QStringLiteral("nothing.yaml")));
    QTRY_COMPARE_WITH_TIMEOUT(saved.count(), 1, 5000);
    QVERIFY(!saved.first().at(1).toBool());
    QVERIFY2(w.lastSaveMessage().contains(QStringLiteral("no map")),
             qPrintable(w.lastSaveMessage()));
    QVERIFY(!QFileInfo::exists(dir_.filePath(QStringLiteral("nothing.yaml"))));
    // The reason is in the Messages dock with what to do, not in a pop-up.
    lidarmap::app::MessagePanel* panel = w.messagePanel();
    QTRY_COMPARE(panel->count(), 1);
    QCOMPARE(int(panel->entry(0).severity), int(lidarmap::app::MessageSeverity::kError));
    QCOMPARE(panel->entry(0).source, QStringLiteral("Map"));
    QVERIFY2(panel->entry(0).hint.contains(QStringLiteral("connect a source")),
             qPrintable(panel->entry(0).hint));
    QTRY_VERIFY(w.messagesDock()->isVisible());
    QVERIFY(w.findChildren<QMessageBox*>().isEmpty());
  }

  void aMissingRecordingFailsWithItsName() {
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(w.openRecording(dir_.filePath(QStringLiteral("missing.bag"))));
    QTRY_COMPARE_WITH_TIMEOUT(w.stateText(), QStringLiteral("error"), 5000);
    QVERIFY(!w.sourceOpen());
    QVERIFY2(w.sourceText().contains(QStringLiteral("missing.bag")), qPrintable(w.sourceText()));
  }

 private:
  QTemporaryDir dir_;
  QString bag_;
};

QTEST_MAIN(GuiMappingTest)
#include "gui_mapping_test.moc"
