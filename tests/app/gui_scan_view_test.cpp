// ScanView: the robot-frame geometry on screen, fitting, interaction and repaint coalescing.

#include <QImage>
#include <QWheelEvent>
#include <QtTest>

#include "scan_view.h"
#include "test_support.h"

using lidarmap::LaserScan;
using lidarmap::widgets::ScanView;

namespace {

// Counts paint events of a widget.
class PaintCounter : public QObject {
 public:
  int paints = 0;
  bool eventFilter(QObject*, QEvent* e) override {
    if (e->type() == QEvent::Paint) ++paints;
    return false;
  }
};

bool isScanGreen(QRgb c) { return qGreen(c) > 150 && qGreen(c) > qRed(c) + 60; }

}  // namespace

class GuiScanViewTest : public QObject {
  Q_OBJECT

 private slots:
  void robotFrameMapsForwardUpAndLeftLeft() {
    ScanView v;
    v.resize(600, 400);
    const QPointF c(300, 200);
    QCOMPARE(v.toWidget(0, 0), c);
    const double s = v.pixelsPerMetre();
    QCOMPARE(v.toWidget(1, 0), c + QPointF(0, -s));  // x forward = screen up
    QCOMPARE(v.toWidget(0, 1), c + QPointF(-s, 0));  // y left = screen left
    const QPointF back = v.toRobot(v.toWidget(2.5, -1.25));
    QVERIFY(std::abs(back.x() - 2.5) < 1e-9 && std::abs(back.y() + 1.25) < 1e-9);
  }

  void fitsTheScanAroundTheRobot() {
    ScanView v;
    v.resize(800, 600);
    v.setScan(lidarmap::testing::circleScan(4.0f));
    QVERIFY(v.autoFit());
    // 4 m (plus margin) fills the smaller half-extent (300 px).
    const double edge = v.toWidget(4.0, 0).y();
    QVERIFY2(edge > 0 && edge < 40, qPrintable(QString::number(edge)));
    QCOMPARE(v.toWidget(0, 0), QPointF(400, 300));

    // Small changes do not refit (no breathing); a scan reaching farther does.
    const double scale = v.pixelsPerMetre();
    v.setScan(lidarmap::testing::circleScan(3.6f));
    QCOMPARE(v.pixelsPerMetre(), scale);
    v.setScan(lidarmap::testing::circleScan(8.0f));
    QVERIFY(v.pixelsPerMetre() < scale * 0.6);
  }

  void wheelZoomsAboutCursorAndStopsFollowing() {
    ScanView v;
    v.resize(800, 600);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.setScan(lidarmap::testing::circleScan(5.0f));
    const QPointF cursor(500, 200);
    const QPointF under = v.toRobot(cursor);
    const double before = v.pixelsPerMetre();
    QWheelEvent wheel(cursor, v.mapToGlobal(cursor.toPoint()), QPoint(), QPoint(0, 120),
                      Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(&v, &wheel);
    QVERIFY(v.pixelsPerMetre() > before);
    QVERIFY(!v.autoFit());
    const QPointF after = v.toRobot(cursor);
    QVERIFY(std::abs(after.x() - under.x()) < 1e-6 && std::abs(after.y() - under.y()) < 1e-6);

    // Drag pans.
    const QPointF origin = v.toWidget(0, 0);
    QTest::mousePress(&v, Qt::LeftButton, Qt::NoModifier, QPoint(300, 300));
    QTest::mouseMove(&v, QPoint(340, 320));
    QTest::mouseRelease(&v, Qt::LeftButton, Qt::NoModifier, QPoint(340, 320));
    QCOMPARE(v.toWidget(0, 0), origin + QPointF(40, 20));

    v.fit();
    QVERIFY(v.autoFit());
    QCOMPARE(v.toWidget(0, 0), QPointF(400, 300));
  }

  void paintsValidPointsOnly() {
    ScanView v;
    v.resize(600, 600);
    LaserScan s = lidarmap::testing::circleScan(0.0f);  // all "no return"
    const std::size_t ahead = 270;                      // beam 270 is 0 deg: straight ahead
    QVERIFY(std::abs(s.angle(ahead)) < 1e-5f);
    s.ranges[ahead] = 5.0f;
    s.ranges[0] = 0.3f;  // inside range_min: not a valid point
    v.setScan(s);
    v.setShowContour(false);
    const QImage img = v.grab().toImage();
    const QPoint p = v.toWidget(5.0, 0).toPoint();
    QVERIFY2(isScanGreen(img.pixel(p)), qPrintable(QString::number(img.pixel(p), 16)));
    const QPointF near = v.toWidget(0.3 * std::cos(s.angle(0)), 0.3 * std::sin(s.angle(0)));
    QVERIFY(!isScanGreen(img.pixel(near.toPoint())));
    QCOMPARE(s.validCount(), std::size_t{1});
  }

  void coalescesRepaints() {
    ScanView v;
    v.resize(400, 300);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    PaintCounter counter;
    v.installEventFilter(&counter);
    QTest::qWait(50);
    counter.paints = 0;
    for (int i = 0; i < 10; ++i) v.setScan(lidarmap::testing::circleScan(3.0f + 0.01f * i));
    QTRY_VERIFY(counter.paints >= 1);
    QTest::qWait(50);
    QCOMPARE(counter.paints, 1);  // ten scans, one repaint
    QCOMPARE(v.scansReceived(), uint64_t{10});
    // No new data, no repaint.
    QTest::qWait(100);
    QCOMPARE(counter.paints, 1);
  }

  void staleScanIsKept() {
    ScanView v;
    v.setScan(lidarmap::testing::circleScan(2.0f));
    v.setStale(true, QStringLiteral("Disconnected"));
    QVERIFY(v.isStale());
    QVERIFY(v.hasScan());
    v.clearScan();
    QVERIFY(!v.hasScan());
  }
};

QTEST_MAIN(GuiScanViewTest)
#include "gui_scan_view_test.moc"
