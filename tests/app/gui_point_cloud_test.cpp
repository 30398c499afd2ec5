// The 3D View dock in the real main window: a simulated room is replayed, the point cloud grows
// in the dock while it plays, the colour modes switch the legend to the cloud's height, time and
// RSSI ranges, and File > Export > Point Cloud (PCD) writes the engine's cloud, which PCL reads
// back point for point. A failing export says why; a map reset empties the view. Screenshots of
// the dock in each colour mode go to the screenshot folder.

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QImage>
#include <QMessageBox>
#include <QSet>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include "io/pcd_file.h"
#include "io/recording_io.h"
#include "main_window.h"
#include "message_panel.h"
#include "point_cloud_panel.h"
#include "point_cloud_view.h"
#include "sim/simulated_scanner.h"
#include "test_support.h"
#include "testing/sim_recording.h"
#include "theme.h"

using lidarmap::CloudBounds;
using lidarmap::PointCloud;
using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;
using lidarmap::widgets::CloudColor;
using lidarmap::widgets::PointCloudView;

namespace {

bool writeRoomBag(const QString& path, double seconds) {
  return lidarmap::testing::writeSimulatedBag(path.toStdString(), "room", seconds);
}


// Pixels of `image` that are neither background-grey nor the legend's white text: clearly
// coloured (one channel well above another), counted as reddish and bluish.
struct ColourCount {
  int reddish = 0;
  int bluish = 0;
  int distinct = 0;
};
ColourCount countColours(const QImage& image) {
  ColourCount c;
  QSet<QRgb> seen;
  const QImage img = image.convertToFormat(QImage::Format_RGB32);
  for (int y = 0; y < img.height(); ++y) {
    const auto* line = reinterpret_cast<const QRgb*>(img.constScanLine(y));
    for (int x = 0; x < img.width(); ++x) {
      const QRgb p = line[x];
      seen.insert(p);
      if (qRed(p) > 150 && qBlue(p) < 90) ++c.reddish;
      if (qBlue(p) > 150 && qRed(p) < 90) ++c.bluish;
    }
  }
  c.distinct = seen.size();
  return c;
}

}  // namespace

class GuiPointCloudTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    lidarmap::app::applyDarkTheme(*qApp);
    QVERIFY(dir_.isValid());
    bag_ = dir_.filePath(QStringLiteral("room.bag"));
    QVERIFY(writeRoomBag(bag_, 20.0));
  }

  void cloudGrowsColoursAndExports() {
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    lidarmap::app::PointCloudPanel* panel = w.pointCloudPanel();
    QVERIFY(panel && w.pointCloudDock());
    PointCloudView* view = panel->view();
    // Behind the Costmap tab the OpenGL view does not exist yet.
    QVERIFY(!view->hasRenderer());
    QVERIFY(w.findChild<QAction*>(QStringLiteral("exportPointCloud")));
    w.pointCloudDock()->raise();
    QTRY_VERIFY(view->isVisible() && view->hasRenderer());

    // Replay at 4x: the cloud must be seen growing in the view while the replay runs.
    w.setReplaySpeed(4.0);
    QVERIFY(w.openRecording(bag_));
    std::vector<std::size_t> seen;
    QElapsedTimer clock;
    clock.start();
    while (clock.elapsed() < 30000) {
      QTest::qWait(50);
      const std::size_t n = view->shownPoints();
      if (n > 0 && (seen.empty() || n != seen.back())) seen.push_back(n);
      const auto s = w.lastSnapshot();
      if (!w.sourceOpen() && s && s->source_status.finished) break;
    }
    QVERIFY2(seen.size() >= 3, qPrintable(QStringLiteral("%1 sizes seen").arg(seen.size())));
    for (std::size_t i = 1; i < seen.size(); ++i) QVERIFY(seen[i] > seen[i - 1]);
    QTRY_VERIFY(w.lastSnapshot() && w.lastSnapshot()->source_status.finished);
    const std::shared_ptr<const PointCloud> engine = w.lastSnapshot()->cloud;
    QVERIFY(engine && engine->size() > 1000);
    QTRY_COMPARE(view->shownPoints(), engine->size());
    QCOMPARE(panel->cloud(), engine);
    QVERIFY2(panel->statusText().contains(QLocale().toString(qulonglong(engine->size()))),
             qPrintable(panel->statusText()));
    qInfo(
        "cloud: %zu points from %llu scans, %llu merged, %llu dropped; view updates %llu, "
        "slowest %.1f ms",
        engine->size(), static_cast<unsigned long long>(engine->scans),
        static_cast<unsigned long long>(engine->merged),
        static_cast<unsigned long long>(engine->dropped),
        static_cast<unsigned long long>(view->updates()), view->maxUpdateMs());
    // A 20 s replay at 4x takes ~5 s: at most 4 updates a second.
    QVERIFY(view->updates() <= 4 * 30);

    // The view shows exactly the engine's points.
    const CloudBounds b = lidarmap::cloudBounds(*engine);
    const auto vb = view->shownBounds();
    for (int k = 0; k < 3; ++k) {
      QCOMPARE(vb[2 * k], double(b.min[k]));
      QCOMPARE(vb[2 * k + 1], double(b.max[k]));
    }
    QVERIFY(b.max[2] > b.min[2]);  // time stacked as z

    // The colour modes: the legend follows the cloud's ranges.
    QComboBox* box = panel->colorBox();
    const struct {
      CloudColor mode;
      float lo, hi;
      const char* shot;
    } modes[] = {
        {CloudColor::kHeight, b.min[2], b.max[2], "point_cloud_height.png"},
        {CloudColor::kTime, b.time_min, b.time_max, "point_cloud_time.png"},
        {CloudColor::kIntensity, b.intensity_min, b.intensity_max, "point_cloud_intensity.png"}};
    for (const auto& m : modes) {
      box->setCurrentIndex(box->findData(static_cast<int>(m.mode)));
      QCOMPARE(view->colorMode(), m.mode);
      const auto range = view->colorRange();
      QCOMPARE(range[0], double(m.lo));
      if (m.hi - m.lo > 1e-6) QCOMPARE(range[1], double(m.hi));
      QTest::qWait(100);
      const QImage frame = view->renderImage();
      QVERIFY(!frame.isNull());
      // Above the legend (the bottom 15 %): a rendered cloud on a blue-to-red scale, both ends
      // of the scale appear.
      const ColourCount c = countColours(frame.copy(0, 0, frame.width(), frame.height() * 8 / 10));
      QVERIFY2(c.reddish > 50 && c.bluish > 50 && c.distinct > 200,
               qPrintable(QStringLiteral("%1: reddish %2 bluish %3 distinct %4")
                              .arg(m.shot)
                              .arg(c.reddish)
                              .arg(c.bluish)
                              .arg(c.distinct)));
      const QString shot = lidarmap::testing::screenshotPath(QString::fromLatin1(m.shot));
      QVERIFY2(frame.save(shot, "PNG"), qPrintable(shot));
    }
    QVERIFY(
        w.grab().save(lidarmap::testing::screenshotPath(QStringLiteral("point_cloud_window.png"))));

    // Export: PCL reads back the engine's cloud, point for point.
    QSignalSpy exported(&w, &MainWindow::exportFinished);
    const QString pcd = dir_.filePath(QStringLiteral("cloud.pcd"));
    panel->exportPcdTo(pcd);
    QTRY_COMPARE_WITH_TIMEOUT(exported.count(), 1, 10000);
    QVERIFY2(exported.at(0).at(2).toBool(), qPrintable(exported.at(0).at(3).toString()));
    const auto back = lidarmap::io::readPcd(pcd.toStdString());
    QVERIFY2(back.ok(), back.error().c_str());
    QCOMPARE(back->size(), engine->size());
    const CloudBounds bb = lidarmap::cloudBounds(*back);
    for (int k = 0; k < 3; ++k) {
      QCOMPARE(bb.min[k], b.min[k]);
      QCOMPARE(bb.max[k], b.max[k]);
    }
    QCOMPARE(bb.time_max, b.time_max);
    QCOMPARE(bb.intensity_max, b.intensity_max);
    for (std::size_t i = 0; i < engine->size(); i += 97) {
      QCOMPARE((*back)[i].x, (*engine)[i].x);
      QCOMPARE((*back)[i].y, (*engine)[i].y);
      QCOMPARE((*back)[i].time, (*engine)[i].time);
    }

    // A folder that does not exist: the export fails with the reason, in the Messages dock.
    panel->exportPcdTo(dir_.filePath(QStringLiteral("missing/cloud.pcd")));
    QTRY_COMPARE_WITH_TIMEOUT(exported.count(), 2, 10000);
    QVERIFY(!exported.at(1).at(2).toBool());
    QVERIFY2(exported.at(1).at(3).toString().contains(QStringLiteral("does not exist")),
             qPrintable(exported.at(1).at(3).toString()));
    QVERIFY(w.findChildren<QMessageBox*>().isEmpty());
    QTRY_VERIFY(w.messagePanel()->count() > 0);
    QVERIFY(w.messagePanel()->entry(w.messagePanel()->count() - 1).text.contains(
        QStringLiteral("missing/cloud.pcd")));

    // A map reset empties the view.
    w.resetMap();
    QTRY_VERIFY(!w.lastSnapshot()->cloud);
    QTRY_COMPARE(view->shownPoints(), std::size_t(0));

    // A figure, not a limit: one update that takes a 1 M point cloud at once, and one that
    // appends 16 k points to it (what a few hundred scans add).
    auto big = std::make_shared<PointCloud>();
    for (int i = 0; i < 1000000; ++i)
      big->push_back({float(i % 1000) * 0.01f, float(i / 1000) * 0.01f, float(i) * 1e-6f,
                      float(i % 200), float(i) * 1e-5f});
    QSignalSpy shown(view, &PointCloudView::cloudShown);
    view->setCloud(big);
    QTRY_VERIFY_WITH_TIMEOUT(shown.count() >= 1, 20000);
    QCOMPARE(view->shownPoints(), big->size());
    const double first_ms = view->maxUpdateMs();
    auto more = std::make_shared<PointCloud>(*big);
    for (int i = 0; i < 16384; ++i)
      more->push_back({0.0f, 0.0f, 2.0f + float(i) * 1e-4f, 0.0f, 0.0f});
    QElapsedTimer append;
    append.start();
    view->setCloud(more);
    QTRY_COMPARE_WITH_TIMEOUT(view->shownPoints(), more->size(), 20000);
    QCOMPARE(view->shownBounds()[5], double(more->operator[](more->size() - 1).z));
    qInfo(
        "1 M points: first update %.0f ms; +16 k points shown %lld ms after setCloud "
        "(the coalescing wait, %d ms, stretched to 4x the last update)",
        first_ms, static_cast<long long>(append.elapsed()), PointCloudView::kUpdateInterval);
    QVERIFY(view->renderImage().save(
        lidarmap::testing::screenshotPath(QStringLiteral("point_cloud_1M.png"))));
  }

 private:
  QTemporaryDir dir_;
  QString bag_;
};

QTEST_MAIN(GuiPointCloudTest)
#include "gui_point_cloud_test.moc"
