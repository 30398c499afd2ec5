// Drives the real main window against the built-in emulator (an LMS100 emulator on 127.0.0.1
// and the CoLa-A client), the same path the application takes at start-up.

#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QFileInfo>
#include <QImage>
#include <QLabel>
#include <QMenu>
#include <QtTest>
#include <cmath>

#include "main_window.h"
#include "map_view.h"
#include "scan_view.h"
#include "test_support.h"
#include "testing/mapper_testing.h"
#include "theme.h"

using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;

class GuiMainWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { lidarmap::app::applyDarkTheme(*qApp); }

  void streamsFromBuiltinEmulatorAtStartUp() {
    MainWindow w;  // default options: connect to the built-in emulator, world "lab"
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));

    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->source_status.connected &&
                                 w.lastSnapshot()->total_scans >= 20,
                             15000);
    QCOMPARE(w.stateText(), QStringLiteral("streaming"));
    QVERIFY(w.sourceOpen());
    QVERIFY2(QString::fromStdString(w.lastSnapshot()->source).contains("built-in emulator"),
             w.lastSnapshot()->source.c_str());

    // The view got a full LMS100 scan with points in it.
    lidarmap::widgets::ScanView* view = w.scanView();
    QVERIFY(view->hasScan());
    QVERIFY(view->scansReceived() > 0);
    QCOMPARE(view->scan().size(), std::size_t{541});
    QVERIFY2(view->scan().validCount() > 100,
             qPrintable(QString::number(view->scan().validCount())));
    QVERIFY(!view->isStale());

    // View > Live Scan > Point Colour picks the scan view's colour mode.
    auto* colour_menu = w.findChild<QMenu*>(QStringLiteral("scanColourMenu"));
    QVERIFY(colour_menu);
    QCOMPARE(colour_menu->actions().size(), 3);
    QVERIFY(colour_menu->actions()[0]->isChecked());
    colour_menu->actions()[1]->trigger();
    QCOMPARE(view->colourMode(), lidarmap::widgets::ScanView::ColourMode::Range);
    colour_menu->actions()[2]->trigger();
    QCOMPARE(view->colourMode(), lidarmap::widgets::ScanView::ColourMode::Rssi);
    QCOMPARE(view->rssiFallback(), view->scan().intensities.size() != view->scan().size());
    colour_menu->actions()[1]->trigger();

    // The status bar shows the rate once a second's worth has arrived (the emulator runs at
    // 50 Hz; the window must not show more updates than the worker's limit).
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->scans_per_second > 20.0, 5000);
    const QString stats = w.statisticsText();
    QVERIFY2(stats.contains("scans/s") && stats.contains("dropped") && stats.contains("total"),
             qPrintable(stats));
    QVERIFY2(!stats.startsWith("0.0 scans/s"), qPrintable(stats));

    const QString path = lidarmap::testing::screenshotPath(QStringLiteral("main_window.png"));
    QVERIFY2(w.grab().save(path, "PNG"), qPrintable(path));
    QVERIFY(QFileInfo(path).size() > 0);
    qInfo("screenshot: %s", qPrintable(path));

    // The view is given at most the scans the session processed (the worker's rate limit itself
    // is checked in mapping_worker_test).
    const uint64_t processed = w.lastSnapshot()->total_scans;
    QVERIFY2(
        view->scansReceived() <= processed,
        qPrintable(QStringLiteral("%1 shown of %2").arg(view->scansReceived()).arg(processed)));
  }

  // The live stream is mapped as it comes: the map grows and the pose follows the emulator's
  // robot, which drives the lab tour at 0.4 m/s (after a quarter turn on the spot).
  void mapsTheLiveEmulatorStream() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.scanDock() && w.scanDock()->isVisible());
    const auto moved = [&w] {
      const auto s = w.lastSnapshot();
      return s && s->has_pose && std::hypot(s->pose.x, s->pose.y) > 0.5;
    };
    QTRY_VERIFY_WITH_TIMEOUT(moved(), 15000);
    const auto s = w.lastSnapshot();
    QVERIFY(s->mapping);
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->map && w.lastSnapshot()->map->revision >= 2, 3000);
    QVERIFY2(w.lastSnapshot()->map->known_cells > 5000,
             qPrintable(QString::number(w.lastSnapshot()->map->known_cells)));
    QVERIFY(w.lastSnapshot()->trajectory->size() > 10);
    QVERIFY(lidarmap::testing::counterOf(*w.lastSnapshot(), "map_updates") >= 2);
    // The window shows what the snapshot has.
    QTRY_VERIFY_WITH_TIMEOUT(w.mapView()->map() == w.lastSnapshot()->map, 2000);
    QVERIFY(w.mapView()->hasPose());
    QVERIFY(w.mapView()->trajectory() && !w.mapView()->trajectory()->empty());
    const QString mapping = w.mappingText();
    QVERIFY2(mapping.contains("map ") && mapping.contains("updates") && mapping.contains("\u03b8"),
             qPrintable(mapping));
    const QString path = lidarmap::testing::screenshotPath(QStringLiteral("main_window_map.png"));
    QVERIFY2(w.grab().save(path, "PNG"), qPrintable(path));
    qInfo("screenshot: %s", qPrintable(path));
  }

  void disconnectKeepsLastScanDimmed() {
    MainWindow w;
    w.show();
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->source_status.connected, 15000);
    QTRY_VERIFY_WITH_TIMEOUT(w.scanView()->hasScan(), 5000);
    w.disconnectSource();
    QTRY_VERIFY_WITH_TIMEOUT(!w.sourceOpen(), 5000);
    QTRY_COMPARE_WITH_TIMEOUT(w.stateText(), QStringLiteral("disconnected"), 5000);
    QVERIFY(w.scanView()->hasScan());
    QVERIFY(w.scanView()->isStale());
    // The map stays too, marked as the last one.
    QVERIFY(w.mapView()->map());
    QVERIFY2(w.mapView()->banner().contains("last map"), qPrintable(w.mapView()->banner()));
    const uint64_t total = w.lastSnapshot()->total_scans;
    QTest::qWait(300);
    QCOMPARE(w.lastSnapshot()->total_scans, total);  // nothing arrives after the disconnect
    const QString path =
        lidarmap::testing::screenshotPath(QStringLiteral("main_window_disconnected.png"));
    QVERIFY2(w.grab().save(path, "PNG"), qPrintable(path));
  }

  void switchesWorld() {
    MainWindowOptions o;
    o.world = QStringLiteral("corridor");
    MainWindow w(o);
    w.show();
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->total_scans > 5, 15000);
    QVERIFY(QString::fromStdString(w.lastSnapshot()->source).contains("corridor"));
    QVERIFY(w.connectToSource(QStringLiteral("built-in emulator"), QStringLiteral("room")));
    QTRY_VERIFY_WITH_TIMEOUT(QString::fromStdString(w.lastSnapshot()->source).contains("room") &&
                                 w.lastSnapshot()->total_scans > 5 &&
                                 w.lastSnapshot()->source_status.connected,
                             15000);
    auto* world_box = w.findChild<QComboBox*>(QStringLiteral("worldBox"));
    QVERIFY(world_box);
    QCOMPARE(world_box->currentText(), QStringLiteral("room"));
    QVERIFY(world_box->findText(QStringLiteral("lab")) >= 0);
    QVERIFY(world_box->findText(QStringLiteral("wall")) >= 0);
  }

  void rejectsInvalidSourceText() {
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(!w.connectToSource(QStringLiteral("10.0.0.1:99999"), QString()));
    QVERIFY(!w.connectToSource(QStringLiteral(":2111"), QString()));
    // The status bar may show it shortened; the whole text is the label's.
    QVERIFY(w.findChild<QLabel*>(QStringLiteral("sourceLabel")));
    QVERIFY2(w.sourceText().contains("host is missing"), qPrintable(w.sourceText()));
    QTest::qWait(100);
    QVERIFY(!w.sourceOpen());
    QVERIFY(!w.lastSnapshot());
  }

  void unknownWorldFailsWithItsName() {
    MainWindowOptions o;
    o.world = QStringLiteral("no-such-world");
    MainWindow w(o);
    w.show();
    QTRY_COMPARE_WITH_TIMEOUT(w.stateText(), QStringLiteral("error"), 10000);
    QVERIFY(!w.sourceOpen());
    QVERIFY2(w.sourceText().contains("unknown world \"no-such-world\""),
             qPrintable(w.sourceText()));
  }
};

QTEST_MAIN(GuiMainWindowTest)
#include "gui_main_window_test.moc"
