// Drives the real main window against the built-in emulator (an LMS100 emulator on 127.0.0.1
// and the CoLa-A client), the same path the application takes at start-up.

#include <QApplication>
#include <QComboBox>
#include <QFileInfo>
#include <QImage>
#include <QLabel>
#include <QtTest>

#include "main_window.h"
#include "scan_view.h"
#include "test_support.h"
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
    auto* source_label = w.findChild<QLabel*>(QStringLiteral("sourceLabel"));
    QVERIFY(source_label);
    QVERIFY2(source_label->text().contains("host is missing"), qPrintable(source_label->text()));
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
    auto* source_label = w.findChild<QLabel*>(QStringLiteral("sourceLabel"));
    QVERIFY2(source_label->text().contains("unknown world \"no-such-world\""),
             qPrintable(source_label->text()));
  }
};

QTEST_MAIN(GuiMainWindowTest)
#include "gui_main_window_test.moc"
