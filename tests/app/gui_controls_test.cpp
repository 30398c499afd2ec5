// The Controls dock in the real main window, on a recording replayed at real time: the range gate
// reaches the scans the mapper uses (far points gone from the snapshot's mapped scan, while the
// scan as delivered keeps them), a new map resolution asks for a restart and the restarted map has
// it, and the footprint reaches the costmap without a restart.

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTemporaryDir>
#include <QtTest>
#include <algorithm>

#include "controls_panel.h"
#include "io/recording_io.h"
#include "main_window.h"
#include "sim/simulated_scanner.h"
#include "test_support.h"
#include "testing/sim_recording.h"
#include "theme.h"

using lidarmap::app::ControlsPanel;
using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;

namespace {

bool writeLabBag(const QString& path, double seconds) {
  lidarmap::testing::SimRecordingOptions o;
  o.truth = false;
  return lidarmap::testing::writeSimulatedBag(path.toStdString(), "lab", seconds, o);
}


float farthest(const std::shared_ptr<const lidarmap::LaserScan>& s) {
  if (!s) return -1.0f;
  return *std::max_element(s->ranges.begin(), s->ranges.end());
}

template <typename T>
T* child(QObject& parent, const char* name) {
  T* c = parent.findChild<T*>(QString::fromLatin1(name));
  if (!c) qWarning("no child %s", name);
  return c;
}

}  // namespace

class GuiControlsTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    lidarmap::app::applyDarkTheme(*qApp);
    QVERIFY(dir_.isValid());
    bag_ = dir_.filePath(QStringLiteral("lab40.bag"));
    QVERIFY(writeLabBag(bag_, 40.0));
  }

  void rangeGateResolutionAndFootprintReachTheMapping() {
    MainWindowOptions o;
    o.connect_at_start = false;
    o.replay_speed = 1.0;
    o.session.publish_interval = std::chrono::milliseconds(100);
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ControlsPanel* panel = w.controlsPanel();
    QVERIFY(panel);
    w.controlsDock()->show();
    w.controlsDock()->raise();
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->mapped_scans > 25, 15000);
    QVERIFY(farthest(w.lastSnapshot()->mapped_scan) > 5.5f);  // the lab's far walls

    // Range gate 0.5..5 m: the mapper's scans lose the far points, the delivered ones keep them.
    auto* gate = child<QCheckBox>(*panel, "rangeGateBox");
    auto* gate_max = child<QDoubleSpinBox>(*panel, "rangeGateMax");
    QVERIFY(gate && gate_max);
    gate_max->setValue(5.0);
    gate->setChecked(true);
    const uint64_t before = w.lastSnapshot()->mapped_scans;
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->filter_stats.last_gated > 0 &&
                                 w.lastSnapshot()->mapped_scans > before + 5,
                             5000);
    auto s = w.lastSnapshot();
    QVERIFY(s->mapped_scan && s->mapped_scan != s->scan);
    QVERIFY2(farthest(s->mapped_scan) <= 5.0f,
             qPrintable(QString::number(farthest(s->mapped_scan))));
    QVERIFY(farthest(s->scan) > 5.5f);
    QVERIFY(s->filter_stats.gated_readings >= s->filter_stats.last_gated);
    QVERIFY2(panel->statusText().contains(QStringLiteral("cleared")),
             qPrintable(panel->statusText()));
    QCOMPARE(s->mapped_scans, s->total_scans);  // a gate drops readings, never scans

    // An invalid band is refused with a message and changes nothing.
    auto* gate_min = child<QDoubleSpinBox>(*panel, "rangeGateMin");
    gate_min->setValue(6.0);
    QVERIFY(child<QLabel>(*panel, "filterError")->isVisible());
    QTest::qWait(300);
    QVERIFY(farthest(w.lastSnapshot()->mapped_scan) <= 5.0f);
    QVERIFY(farthest(w.lastSnapshot()->mapped_scan) > 0.0f);
    gate_min->setValue(0.5);
    QVERIFY(!child<QLabel>(*panel, "filterError")->isVisible());

    // Map resolution: asks for a restart; until then mapping goes on at 0.05 m.
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->map, 5000);
    QCOMPARE(w.lastSnapshot()->map->resolution, 0.05);
    auto* resolution = child<QDoubleSpinBox>(*panel, "mapResolution");
    auto* restart = child<QPushButton>(*panel, "restartMappingButton");
    QVERIFY(resolution && restart);
    QVERIFY(!restart->isEnabled());
    resolution->setValue(0.1);
    QVERIFY(panel->restartPending());
    QVERIFY(restart->isEnabled());
    QVERIFY(child<QLabel>(*panel, "restartNote")->isVisible());
    QVERIFY2(panel->noteText().contains(QStringLiteral("restart")), qPrintable(panel->noteText()));
    QTest::qWait(400);
    QCOMPARE(w.lastSnapshot()->map->resolution, 0.05);
    QVERIFY(w.grab().save(
        lidarmap::testing::screenshotPath(QStringLiteral("controls_restart_asked.png"))));
    const std::size_t poses_before = w.lastSnapshot()->trajectory->size();
    QTest::mouseClick(restart, Qt::LeftButton);
    QVERIFY(!panel->restartPending());
    QVERIFY(!restart->isEnabled());
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->map && w.lastSnapshot()->map->resolution == 0.1,
                             10000);
    // A new map: its path started again after the restart.
    QVERIFY(w.lastSnapshot()->trajectory->size() < poses_before);

    // Footprint: a circle of 0.3 m without padding; the costmap's inscribed radius follows.
    auto* kind = child<QComboBox>(*panel, "footprintKind");
    auto* radius = child<QDoubleSpinBox>(*panel, "robotRadius");
    auto* padding = child<QDoubleSpinBox>(*panel, "footprintPadding");
    QVERIFY(kind && radius && padding);
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->costmap, 10000);
    QVERIFY(std::abs(w.lastSnapshot()->costmap->inscribed_radius - 0.3) > 0.05);
    padding->setValue(0.0);
    radius->setValue(0.3);
    kind->setCurrentIndex(1);
    QMetaObject::invokeMethod(kind, "activated", Q_ARG(int, 1));
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(w.lastSnapshot()->costmap->inscribed_radius - 0.3) < 1e-6,
                             10000);
    // A broken polygon is refused with the parser's message.
    kind->setCurrentIndex(0);
    auto* polygon = child<QLineEdit>(*panel, "footprintPolygon");
    polygon->setText(QStringLiteral("[[0.3, 0.2], [0.3"));
    QMetaObject::invokeMethod(kind, "activated", Q_ARG(int, 0));
    QVERIFY(!panel->footprintError().isEmpty());
    QTest::qWait(400);
    QVERIFY(std::abs(w.lastSnapshot()->costmap->inscribed_radius - 0.3) < 1e-6);
    QVERIFY(w.grab().save(lidarmap::testing::screenshotPath(QStringLiteral("controls_dock.png"))));
    w.disconnectSource();
  }

 private:
  QTemporaryDir dir_;
  QString bag_;
};

QTEST_MAIN(GuiControlsTest)
#include "gui_controls_test.moc"
