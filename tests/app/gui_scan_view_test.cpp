// ScanView: the robot-frame geometry on screen, fitting, interaction and repaint coalescing.

#include <QElapsedTimer>
#include <QImage>
#include <QPixmap>
#include <QWheelEvent>
#include <QtTest>
#include <cstdio>

#include "filter/range_gate.h"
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

// An LMS100-shaped scan with no returns except `beam` at `range`.
LaserScan oneBeamScan(std::size_t beam, float range) {
  LaserScan s = lidarmap::testing::circleScan(0.0f);
  s.ranges[beam] = range;
  return s;
}

constexpr double kDeg = M_PI / 180.0;

// A 10 x 6 m room around the sensor (3 m from the back wall, 2 m from the right one), with
// RSSI falling with range.
LaserScan roomScan() {
  LaserScan s = lidarmap::testing::circleScan(0.0f);
  s.intensities.assign(s.size(), 0.0f);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double a = s.angle(i);
    const double c = std::cos(a), sn = std::sin(a);
    double r = 1e9;
    if (c > 1e-9) r = std::min(r, 7.0 / c);
    if (c < -1e-9) r = std::min(r, -3.0 / c);
    if (sn > 1e-9) r = std::min(r, 4.0 / sn);
    if (sn < -1e-9) r = std::min(r, -2.0 / sn);
    s.ranges[i] = static_cast<float>(r);
    s.intensities[i] = static_cast<float>(250.0 / (1.0 + 0.15 * r) + 20.0 * std::sin(7.0 * a));
  }
  return s;
}

// Some pixel within `radius` of `at` is red-dominated (the removed beams' rings).
bool reddishNear(const QImage& img, const QPoint& at, int radius) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const QRgb c = img.pixel(at + QPoint(dx, dy));
      if (qRed(c) > 140 && qRed(c) > qGreen(c) + 50) return true;
    }
  return false;
}

// Two pixels of one colour, allowing for antialiasing at a dot's fractional centre.
bool sameColour(QRgb a, QRgb b) {
  return std::abs(qRed(a) - qRed(b)) < 16 && std::abs(qGreen(a) - qGreen(b)) < 16 &&
         std::abs(qBlue(a) - qBlue(b)) < 16;
}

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

  void hoverReadsOutTheBeamUnderTheCursor() {
    ScanView v;
    v.resize(700, 600);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    const std::size_t beam = 300;  // -135 + 300 * 0.5 = +15 deg
    const float range = 4.0f;
    LaserScan s = oneBeamScan(beam, range);
    s.intensities.assign(s.size(), 0.0f);
    s.intensities[beam] = 180.0f;
    v.setScan(s);
    const double a = s.angle(beam);
    QVERIFY(std::abs(a - 15.0 * kDeg) < 1e-5);
    // The hit point on screen; a pixel is well under half a step (17 mm at 4 m) there.
    QVERIFY(0.5 * 0.0175 * range * v.pixelsPerMetre() > 1.0);
    const QPoint at = v.toWidget(range * std::cos(a), range * std::sin(a)).toPoint();
    QTest::mouseMove(&v, at);
    const ScanView::HoverReadout& h = v.hoverReadout();
    QVERIFY(h.active);
    QVERIFY(h.on_beam);
    QCOMPARE(h.beam, int(beam));
    QVERIFY2(std::abs(h.angle_deg - 15.0) < 1e-4, qPrintable(QString::number(h.angle_deg)));
    QVERIFY(h.has_return);
    QCOMPARE(h.range, double(range));
    QVERIFY(std::abs(h.x - range * std::cos(a)) < 1e-9);
    QVERIFY(std::abs(h.y - range * std::sin(a)) < 1e-9);
    QVERIFY(h.has_rssi);
    QCOMPARE(h.rssi, 180.0);
    // r1 = r2 = 4 m, alpha = 0.5 deg: D_min = 2 * 4 * sin(0.25 deg) = 34.9 mm.
    const double dmin = 2.0 * 4000.0 * std::sin(0.25 * kDeg);
    QVERIFY2(std::abs(h.dmin_mm - dmin) < 1e-3, qPrintable(QString::number(h.dmin_mm)));
    QVERIFY(std::abs(h.dmin_mm - 34.9) < 0.05);
    // The cursor's own range and D_min there follow the cursor, not the beam.
    QVERIFY(std::abs(h.cursor_range - range) < 1.5 / v.pixelsPerMetre());
    const QImage hover_img = v.grab().toImage();
    QVERIFY(
        hover_img.save(lidarmap::testing::screenshotPath(QStringLiteral("scan_view_hover.png"))));

    // A neighbouring beam with no return: its index, no range, D_min at the cursor's range.
    const double a2 = s.angle(beam + 2);
    const QPoint at2 = v.toWidget(3.0 * std::cos(a2), 3.0 * std::sin(a2)).toPoint();
    QTest::mouseMove(&v, at2);
    QVERIFY(v.hoverReadout().on_beam);
    QCOMPARE(v.hoverReadout().beam, int(beam + 2));
    QVERIFY(!v.hoverReadout().has_return);
    const double cr = v.hoverReadout().cursor_range;
    QVERIFY(std::abs(cr - 3.0) < 1.5 / v.pixelsPerMetre());
    QVERIFY(std::abs(v.hoverReadout().cursor_dmin_mm - 2000.0 * cr * std::sin(0.25 * kDeg)) < 1e-6);
    QVERIFY(v.grab().toImage().save(
        lidarmap::testing::screenshotPath(QStringLiteral("scan_view_hover_no_return.png"))));

    // Straight behind the robot: outside the -135..+135 deg field of view, no beam.
    QTest::mouseMove(&v, v.toWidget(-2.0, 0.0).toPoint());
    QVERIFY(v.hoverReadout().active);
    QVERIFY(!v.hoverReadout().on_beam);
    QCOMPARE(v.hoverReadout().beam, -1);
    QVERIFY(std::abs(v.hoverReadout().cursor_dmin_mm - 2000.0 * 2.0 * std::sin(0.25 * kDeg)) < 0.2);

    // Just inside the edge (-135 deg plus 0.1 deg) is beam 0; a step outside is none.
    const double edge = s.angle_min;
    QTest::mouseMove(
        &v,
        v.toWidget(3.0 * std::cos(edge + 0.1 * kDeg), 3.0 * std::sin(edge + 0.1 * kDeg)).toPoint());
    QCOMPARE(v.hoverReadout().beam, 0);
    QTest::mouseMove(
        &v,
        v.toWidget(3.0 * std::cos(edge - 1.0 * kDeg), 3.0 * std::sin(edge - 1.0 * kDeg)).toPoint());
    QCOMPARE(v.hoverReadout().beam, -1);
  }

  void hoverFindsBeamsOfAScanRunningPast180Degrees() {
    ScanView v;
    v.resize(600, 600);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    LaserScan s;  // a 360-beam scanner, 0..359 deg
    s.angle_min = 0.0f;
    s.angle_increment = static_cast<float>(1.0 * kDeg);
    s.ranges.assign(360, 3.0f);
    v.setScan(s);
    QTest::mouseMove(&v, v.toWidget(0.0, -2.0).toPoint());  // straight right: -90 = 270 deg
    QVERIFY(v.hoverReadout().on_beam);
    QCOMPARE(v.hoverReadout().beam, 270);
    QVERIFY(std::abs(v.hoverReadout().y + 3.0) < 1e-5);
  }

  void colourModes() {
    ScanView v;
    v.resize(700, 600);
    v.setShowContour(false);
    LaserScan s = lidarmap::testing::circleScan(0.0f);
    const std::size_t near_beam = 340, far_beam = 110;  // +35 deg, -80 deg (clear of the panels)
    s.ranges[near_beam] = 1.0f;
    s.ranges[far_beam] = 15.0f;
    v.setScan(s);
    const auto at = [&](std::size_t i) {
      return v.toWidget(s.ranges[i] * std::cos(s.angle(i)), s.ranges[i] * std::sin(s.angle(i)))
          .toPoint();
    };
    QCOMPARE(v.colourMode(), ScanView::ColourMode::Plain);
    QImage img = v.grab().toImage();
    QVERIFY(sameColour(img.pixel(at(near_beam)), img.pixel(at(far_beam))));  // one colour
    QVERIFY(isScanGreen(img.pixel(at(near_beam))));

    v.setColourMode(ScanView::ColourMode::Range);
    img = v.grab().toImage();
    const QColor cn(img.pixel(at(near_beam))), cf(img.pixel(at(far_beam)));
    QVERIFY2(!sameColour(cn.rgb(), cf.rgb()), qPrintable(cn.name() + QLatin1Char(' ') + cf.name()));
    // The ramp runs dark blue (near) to yellow (far): the far point is brighter.
    QVERIFY2(cf.lightness() > cn.lightness() + 30,
             qPrintable(cn.name() + QLatin1Char(' ') + cf.name()));
    QVERIFY(!v.rssiFallback());

    // RSSI without intensities: reported, and drawn plain.
    v.setColourMode(ScanView::ColourMode::Rssi);
    QVERIFY(v.rssiFallback());
    img = v.grab().toImage();
    QVERIFY(isScanGreen(img.pixel(at(near_beam))));
    QVERIFY(sameColour(img.pixel(at(near_beam)), img.pixel(at(far_beam))));
    QVERIFY(
        img.save(lidarmap::testing::screenshotPath(QStringLiteral("scan_view_rssi_fallback.png"))));

    // With intensities: the strong return differs from the weak one.
    s.intensities.assign(s.size(), 0.0f);
    s.intensities[near_beam] = 20.0f;
    s.intensities[far_beam] = 250.0f;
    v.setScan(s);
    QVERIFY(!v.rssiFallback());
    img = v.grab().toImage();
    QVERIFY(!sameColour(img.pixel(at(near_beam)), img.pixel(at(far_beam))));
    QVERIFY(!isScanGreen(img.pixel(at(near_beam))));
  }

  // Raw | Filtered: the filtered view shows the scan as the engine's range gate left it, marks
  // the returns it removed at their raw place, and reads out the filtered values.
  void filteredViewShowsWhatTheGateLeft() {
    const LaserScan raw = roomScan();
    LaserScan filtered = raw;
    lidarmap::filter::RangeGateOptions gate;
    gate.min_range = 0.5;
    gate.max_range = 3.0;
    const std::size_t cleared = lidarmap::filter::RangeGate(gate).apply(filtered);
    std::size_t beyond = 0, far_beam = 0, near_beam = 0;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (!raw.valid(i)) continue;
      if (raw.ranges[i] > 3.0f) {
        ++beyond;
        if (far_beam == 0 && raw.ranges[i] > 4.0f && raw.ranges[i] < 5.0f) far_beam = i;
      } else if (near_beam == 0 && raw.ranges[i] < 2.8f) {
        near_beam = i;
      }
    }
    QVERIFY(beyond > 100 && far_beam > 0 && near_beam > 0);
    QCOMPARE(cleared, beyond);

    ScanView v;
    v.resize(800, 600);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.setShowContour(false);
    v.setScans(raw, &filtered);
    QCOMPARE(v.scanKind(), ScanView::ScanKind::Raw);  // the default
    QVERIFY(!v.showsFiltered());
    QCOMPARE(v.drawnPoints(), raw.validCount());
    QCOMPARE(v.removedBeams(), beyond);
    const double fa = raw.angle(far_beam), fr = raw.ranges[far_beam];
    const QPoint far_at = v.toWidget(fr * std::cos(fa), fr * std::sin(fa)).toPoint();
    QImage img = v.grab().toImage();
    QVERIFY(isScanGreen(img.pixel(far_at)));
    QVERIFY(!reddishNear(img, far_at, 4));
    QTest::mouseMove(&v, far_at);
    QVERIFY(v.hoverReadout().has_return && !v.hoverReadout().filtered);
    QCOMPARE(v.hoverReadout().beam, int(far_beam));
    QVERIFY(std::abs(v.hoverReadout().range - fr) < 1e-6);
    QVERIFY(v.grab().toImage().save(
        lidarmap::testing::screenshotPath(QStringLiteral("scan_view_gated_raw.png"))));

    v.setScanKind(ScanView::ScanKind::Filtered);
    QVERIFY(v.showsFiltered());
    QCOMPARE(v.drawnPoints(), raw.validCount() - beyond);
    for (std::size_t i = 0; i < v.shownScan().size(); ++i)
      if (v.shownScan().valid(i)) QVERIFY(v.shownScan().ranges[i] <= 3.0f);
    // The read-out is of the filtered scan: the far beam has no return there, and says why.
    const ScanView::HoverReadout& h = v.hoverReadout();
    QVERIFY(h.filtered && h.on_beam && !h.has_return && h.removed);
    QCOMPARE(h.beam, int(far_beam));
    QVERIFY(std::abs(h.raw_range - fr) < 1e-6);
    img = v.grab().toImage();
    QVERIFY(!isScanGreen(img.pixel(far_at)));
    QVERIFY(reddishNear(img, far_at, 4));  // drawn distinctly where the raw scan had it
    QVERIFY(v.grab().toImage().save(
        lidarmap::testing::screenshotPath(QStringLiteral("scan_view_gated_filtered.png"))));
    // A kept beam reads out as before.
    const double na = raw.angle(near_beam), nr = raw.ranges[near_beam];
    QTest::mouseMove(&v, v.toWidget(nr * std::cos(na), nr * std::sin(na)).toPoint());
    QVERIFY(v.hoverReadout().has_return && !v.hoverReadout().removed);
    QCOMPARE(v.hoverReadout().beam, int(near_beam));
    QVERIFY(std::abs(v.hoverReadout().range - filtered.ranges[near_beam]) < 1e-6);

    // Without a filtered scan (mapping off) the raw one stands in.
    v.setScan(raw);
    QVERIFY(!v.showsFiltered());
    QCOMPARE(v.drawnPoints(), raw.validCount());
    QCOMPARE(v.removedBeams(), std::size_t{0});
  }

  void colourModeScreenshots() {
    // A room-like scan: walls at varying range, RSSI falling with range.
    LaserScan s = lidarmap::testing::circleScan(0.0f);
    s.intensities.assign(s.size(), 0.0f);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double a = s.angle(i);
      // A 10 x 6 m room, the robot 3 m from the back wall and 2 m from the right wall.
      const double c = std::cos(a), sn = std::sin(a);
      double r = 1e9;
      if (c > 1e-9) r = std::min(r, 7.0 / c);
      if (c < -1e-9) r = std::min(r, -3.0 / c);
      if (sn > 1e-9) r = std::min(r, 4.0 / sn);
      if (sn < -1e-9) r = std::min(r, -2.0 / sn);
      s.ranges[i] = static_cast<float>(r);
      s.intensities[i] = static_cast<float>(250.0 / (1.0 + 0.15 * r) + 20.0 * std::sin(7.0 * a));
    }
    ScanView v;
    v.resize(800, 600);
    v.setScan(s);
    const std::pair<ScanView::ColourMode, const char*> modes[] = {
        {ScanView::ColourMode::Plain, "scan_view_plain.png"},
        {ScanView::ColourMode::Range, "scan_view_range.png"},
        {ScanView::ColourMode::Rssi, "scan_view_rssi.png"}};
    for (const auto& [mode, file] : modes) {
      v.setColourMode(mode);
      QVERIFY(v.grab().toImage().save(lidarmap::testing::screenshotPath(QLatin1String(file))));
    }
  }

  void printsHoverAndRepaintTimes() {
    // Figures, not limits: the read-out per mouse move and a full repaint with the label.
    ScanView v;
    v.resize(900, 700);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    LaserScan s = lidarmap::testing::circleScan(6.0f);
    s.intensities.assign(s.size(), 100.0f);
    v.setScan(s);
    v.setColourMode(ScanView::ColourMode::Range);
    const int moves = 2000;
    QElapsedTimer t;
    t.start();
    for (int k = 0; k < moves; ++k) {
      const QPointF at(200 + k % 500, 150 + (k / 500) * 40);
      QMouseEvent move(QEvent::MouseMove, at, v.mapToGlobal(at.toPoint()), Qt::NoButton,
                       Qt::NoButton, Qt::NoModifier);
      QApplication::sendEvent(&v, &move);
    }
    const double move_us = t.nsecsElapsed() / 1e3 / moves;
    QVERIFY(v.hoverReadout().active);
    const int paints = 50;
    QPixmap pm(v.size());
    t.restart();
    for (int k = 0; k < paints; ++k) v.render(&pm);
    const double paint_ms = t.nsecsElapsed() / 1e6 / paints;
    std::printf(
        "scan view, 541 beams, range colours, hover label: mouse move (event + read-out) "
        "%.2f us, repaint %.2f ms\n",
        move_us, paint_ms);

    // The filtered view of the room gated at 3 m: a third of the beams drawn as rings.
    const LaserScan raw = roomScan();
    LaserScan gated = raw;
    lidarmap::filter::RangeGate({0.5, 3.0}).apply(gated);
    const int sets = 2000;
    t.restart();
    for (int k = 0; k < sets; ++k) v.setScans(raw, &gated);
    const double set_us = t.nsecsElapsed() / 1e3 / sets;
    v.setScanKind(ScanView::ScanKind::Filtered);
    QVERIFY(v.showsFiltered() && v.removedBeams() > 0);
    t.restart();
    for (int k = 0; k < paints; ++k) v.render(&pm);
    const double filtered_ms = t.nsecsElapsed() / 1e6 / paints;
    std::printf(
        "scan view, raw + filtered scans: setScans %.2f us; filtered view with %zu removed "
        "returns as rings: repaint %.2f ms\n",
        set_us, v.removedBeams(), filtered_ms);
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
