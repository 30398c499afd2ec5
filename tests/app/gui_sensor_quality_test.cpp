// The Sensor quality dock in the real main window: the simulated wall at a known distance is
// replayed through the window; the dock's RMSE per scan, raw and mean-filtered, must be the
// engine's wall RMSE (filter::compareRawAndMean) of the very same scans, every scan counted, and
// within what the datasheet's noise allows (sigma 12 mm plus the device's systematic error).

#include <QApplication>
#include <QDockWidget>
#include <QTemporaryDir>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QXYSeries>
#include <QtTest>
#include <cmath>

#include "filter/wall_rmse.h"
#include "io/recording_io.h"
#include "main_window.h"
#include "sensor_quality_panel.h"
#include "sim/simulated_scanner.h"
#include "test_support.h"
#include "testing/sim_recording.h"
#include "theme.h"

using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;
using lidarmap::app::SensorQualityPanel;

namespace {

constexpr double kSystematic = 0.010;  // m, the simulated device's systematic range error
constexpr double kSigma = 0.012;       // m, the datasheet's statistical error (the simulator's)
constexpr double kSeconds = 10.0;      // 501 scans at 50 Hz

// The simulated scanner standing 1.000 m in front of the wall, as a ROS bag.
bool writeWallBag(const QString& path) {
  lidarmap::testing::SimRecordingOptions o;
  o.odometry = false;
  o.sim.seed = 7;
  o.sim.noise.fixed_systematic = true;
  o.sim.noise.systematic = kSystematic;
  return lidarmap::testing::writeSimulatedBag(path.toStdString(), "wall", kSeconds, o);
}

std::vector<lidarmap::LaserScan> readScans(const QString& path) {
  std::vector<lidarmap::LaserScan> scans;
  auto rec = lidarmap::io::openRecording(path.toStdString());
  if (!rec) return scans;
  for (const auto& s : rec->scans) scans.push_back(s.scan);
  return scans;
}

QtCharts::QXYSeries* seriesNamed(QtCharts::QChartView* view, const QString& prefix) {
  for (QtCharts::QAbstractSeries* s : view->chart()->series()) {
    if (s->name().startsWith(prefix)) return qobject_cast<QtCharts::QXYSeries*>(s);
  }
  return nullptr;
}

double spread(const QVector<QPointF>& points) {
  double sum = 0.0, sq = 0.0;
  for (const QPointF& p : points) sum += p.y();
  const double mean = sum / points.size();
  for (const QPointF& p : points) sq += (p.y() - mean) * (p.y() - mean);
  return std::sqrt(sq / points.size());
}

}  // namespace

class GuiSensorQualityTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    lidarmap::app::applyDarkTheme(*qApp);
    QVERIFY(dir_.isValid());
    bag_ = dir_.filePath(QStringLiteral("wall.bag"));
    QVERIFY(writeWallBag(bag_));
    scans_ = readScans(bag_);
    QCOMPARE(scans_.size(), std::size_t(501));
  }

  // Replayed at 4x (200 scans/s, the window redrawing at most 30 times a second): every scan
  // is in the series, each RMSE equal to the engine's on the same scan.
  void rmseOfEveryScanMatchesTheEngine() {
    MainWindowOptions o;
    o.connect_at_start = false;
    o.replay_speed = 4.0;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.sensorQualityDock()->raise();
    SensorQualityPanel* panel = w.sensorQualityPanel();
    QVERIFY(panel);
    panel->setSector(80.0, 100.0);  // 41 beams around the wall's normal
    panel->setKnownDistance(1.0);
    panel->setMeanScans(10);
    QCOMPARE(panel->options().sector_start_deg, 80.0);
    QCOMPARE(panel->options().known_distance, 1.0);

    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(
        w.lastSnapshot() && !w.sourceOpen() && w.lastSnapshot()->source_status.finished, 30000);
    QTRY_COMPARE_WITH_TIMEOUT(panel->rawSeries().size(), scans_.size(), 5000);
    QCOMPARE(panel->skippedScans(), uint64_t(0));

    const lidarmap::filter::RawAndMeanRmse engine =
        lidarmap::filter::compareRawAndMean(scans_, panel->options(), 10);
    QCOMPARE(engine.raw.sector_beams, 41);
    const auto& raw = panel->rawSeries();
    for (std::size_t k = 0; k < raw.size(); ++k) {
      QCOMPARE(raw[k].scan_index, uint64_t(k + 1));
      QVERIFY2(std::abs(raw[k].rmse - engine.raw.rmse[k]) < 1e-12,
               qPrintable(QStringLiteral("scan %1: panel %2, engine %3")
                              .arg(k)
                              .arg(raw[k].rmse)
                              .arg(engine.raw.rmse[k])));
      QCOMPARE(raw[k].beams, engine.raw.beams_used[k]);
    }
    const auto& mean = panel->meanSeries();
    QCOMPARE(mean.size(), engine.mean.rmse.size());  // one averaged scan per 10: 50
    QCOMPARE(mean.size(), std::size_t(50));
    for (std::size_t k = 0; k < mean.size(); ++k) {
      QVERIFY(std::abs(mean[k].rmse - engine.mean.rmse[k]) < 1e-12);
    }
    const SensorQualityPanel::Stats rs = panel->rawStats();
    const SensorQualityPanel::Stats ms = panel->meanStats();
    QVERIFY(std::abs(rs.mean - engine.raw.summary.mean) < 1e-12);
    QVERIFY(std::abs(ms.mean - engine.mean.summary.mean) < 1e-12);
    QVERIFY(std::abs(rs.std - engine.raw.summary.std) < 1e-12);

    // What the datasheet's noise gives: RMSE^2 ~ sigma^2 + systematic^2 raw, and the statistical
    // part divided by N after the filter (the systematic error stays).
    const double expect_raw = std::hypot(kSigma, kSystematic);                     // 15.6 mm
    const double expect_mean = std::hypot(kSigma / std::sqrt(10.0), kSystematic);  // 10.7 mm
    QVERIFY2(std::abs(rs.mean - expect_raw) < 0.1 * expect_raw,
             qPrintable(QStringLiteral("raw %1 mm").arg(rs.mean * 1000)));
    QVERIFY2(std::abs(ms.mean - expect_mean) < 0.1 * expect_mean,
             qPrintable(QStringLiteral("mean %1 mm").arg(ms.mean * 1000)));
    QVERIFY(rs.mean < std::hypot(kSigma, 0.030));  // the datasheet's worst device
    // The dock says so, in mm with two decimals (its texts follow within a redraw, 100 ms).
    QTRY_VERIFY2_WITH_TIMEOUT(panel->summaryText().contains(QStringLiteral("501 scans")),
                              qPrintable(panel->summaryText()), 2000);
    const QString summary = panel->summaryText();
    QVERIFY2(summary.contains(QStringLiteral("raw</b> RMSE %1 mm").arg(rs.mean * 1000, 0, 'f', 2)),
             qPrintable(summary));
    QVERIFY2(
        summary.contains(QStringLiteral("mean N=10</b> RMSE %1 mm").arg(ms.mean * 1000, 0, 'f', 2)),
        qPrintable(summary));

    // The RMSE chart holds both series; the before/after plot one point per sector beam, the
    // mean much flatter than the raw scan.
    QTRY_COMPARE_WITH_TIMEOUT(seriesNamed(panel->rmseChart(), QStringLiteral("raw"))->count(), 501,
                              2000);
    QCOMPARE(seriesNamed(panel->rmseChart(), QStringLiteral("mean N=10"))->count(), 50);
    auto* before = seriesNamed(panel->profileChart(), QStringLiteral("raw"));
    auto* after = seriesNamed(panel->profileChart(), QStringLiteral("mean of last"));
    QVERIFY(before && after);
    QCOMPARE(before->count(), 41);
    QCOMPARE(after->count(), 41);
    const double s_raw = spread(before->pointsVector()), s_mean = spread(after->pointsVector());
    QVERIFY2(s_raw > 8.0 && s_raw < 17.0, qPrintable(QString::number(s_raw)));  // mm, ~12
    QVERIFY2(s_mean < 0.5 * s_raw, qPrintable(QStringLiteral("%1 vs %2").arg(s_mean).arg(s_raw)));
    QVERIFY(panel->currentText().contains(QStringLiteral("mean of the last 10 scans")));
    QVERIFY(w.grab().save(lidarmap::testing::screenshotPath("sensor_quality_window.png")));
    QVERIFY(w.sensorQualityDock()->grab().save(
        lidarmap::testing::screenshotPath("sensor_quality_dock.png")));

    // A wrong known distance shows as a large RMSE, and a new setting starts the series afresh.
    panel->setKnownDistance(1.05);
    QVERIFY(panel->rawSeries().empty());
    QVERIFY(panel->summaryText().contains(QStringLiteral("Waiting")));
    // An invalid sector is refused with a message, not computed.
    panel->setSector(100.0, 80.0);
    QVERIFY(panel->summaryText().contains(QStringLiteral("start")));
  }

  // As fast as possible: more than 128 scans can pass between two snapshots the window sees;
  // those are counted as skipped, and the scans taken are still each the engine's.
  void fastReplayCountsWhatItSkips() {
    MainWindowOptions o;
    o.connect_at_start = false;
    o.replay_speed = 0.0;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    SensorQualityPanel* panel = w.sensorQualityPanel();
    panel->setMeanScans(1);
    w.costmapDock()->raise();  // the Sensor quality dock is a hidden tab while the replay runs
    QTRY_VERIFY(panel->visibleRegion().isEmpty());  // Qt moves a hidden tab out of sight
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(
        w.lastSnapshot() && !w.sourceOpen() && w.lastSnapshot()->source_status.finished, 30000);
    QTRY_COMPARE_WITH_TIMEOUT(
        panel->rawSeries().empty() ? uint64_t(0) : panel->rawSeries().back().scan_index,
        uint64_t(scans_.size()), 5000);
    const auto& raw = panel->rawSeries();
    QCOMPARE(raw.size() + panel->skippedScans(), scans_.size());
    const lidarmap::filter::WallRmseResult engine =
        lidarmap::filter::computeWallRmse(scans_, panel->options());
    for (const auto& p : raw) QVERIFY(std::abs(p.rmse - engine.rmse[p.scan_index - 1]) < 1e-12);
    QVERIFY(panel->meanSeries().empty());  // N = 1: no filter
    // Hidden behind the Costmap tab the dock's charts are not drawn; shown, they catch up.
    QCOMPARE(seriesNamed(panel->rmseChart(), QStringLiteral("raw"))->count(), 0);
    w.sensorQualityDock()->raise();
    QTRY_COMPARE_WITH_TIMEOUT(seriesNamed(panel->rmseChart(), QStringLiteral("raw"))->count(),
                              static_cast<int>(raw.size()), 2000);
    qInfo("max speed: %zu scans taken, %llu skipped", raw.size(),
          static_cast<unsigned long long>(panel->skippedScans()));
    if (panel->skippedScans() > 0) {
      QVERIFY(panel->summaryText().contains(QStringLiteral("skipped")));
    }
  }

  // Live: the built-in emulator streams the wall world at 50 Hz (real time); the dock takes
  // every scan in order, none skipped, and its RMSE is the engine's and in the datasheet's range.
  void liveEmulatorWallTakesEveryScan() {
    MainWindowOptions o;
    o.world = QStringLiteral("wall");
    MainWindow w(o);  // connects to the built-in emulator at start
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.sensorQualityDock()->raise();
    SensorQualityPanel* panel = w.sensorQualityPanel();
    panel->setMeanScans(5);
    QTRY_VERIFY_WITH_TIMEOUT(panel->rawSeries().size() >= 150, 20000);  // 3 s of scans
    const auto snap = w.lastSnapshot();
    const std::vector<SensorQualityPanel::Point> raw = panel->rawSeries();
    QCOMPARE(panel->skippedScans(), uint64_t(0));
    for (std::size_t k = 1; k < raw.size(); ++k) {
      QCOMPARE(raw[k].scan_index, raw[k - 1].scan_index + 1);  // every scan, in order
      QVERIFY(raw[k].t > raw[k - 1].t);
    }
    // The scans the last snapshot still carries: the panel's values are the engine's.
    const lidarmap::session::ScanList& recent = *snap->recent_scans;
    std::vector<lidarmap::LaserScan> scans;
    for (const auto& p : recent) scans.push_back(*p);
    const lidarmap::filter::WallRmseResult engine =
        lidarmap::filter::computeWallRmse(scans, panel->options());
    const uint64_t first = snap->scan_index - recent.size() + 1;
    std::size_t compared = 0;
    for (const auto& p : raw) {
      if (p.scan_index < first || p.scan_index > snap->scan_index) continue;
      QVERIFY(std::abs(p.rmse - engine.rmse[p.scan_index - first]) < 1e-12);
      ++compared;
    }
    QVERIFY2(compared >= 100, qPrintable(QString::number(compared)));
    // The emulator's device: sigma 12 mm and a systematic error within +-30 mm.
    const double mean = panel->rawStats().mean;
    QVERIFY2(mean > 0.9 * kSigma && mean < 1.1 * std::hypot(kSigma, 0.030),
             qPrintable(QStringLiteral("raw %1 mm").arg(mean * 1000)));
    qInfo("live wall: %zu scans, raw RMSE %.2f mm, mean N=5 %.2f mm", raw.size(), mean * 1000,
          panel->meanStats().mean * 1000);
    QVERIFY(w.grab().save(lidarmap::testing::screenshotPath("sensor_quality_live.png")));
  }

 private:
  QTemporaryDir dir_;
  QString bag_;
  std::vector<lidarmap::LaserScan> scans_;
};

QTEST_MAIN(GuiSensorQualityTest)
#include "gui_sensor_quality_test.moc"
