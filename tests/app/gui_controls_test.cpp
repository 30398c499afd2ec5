// The Controls dock in the real main window, on a recording replayed at real time: the range gate
// reaches the scans the mapper uses (far points gone from the snapshot's mapped scan, while the
// scan as delivered keeps them), a new map resolution asks for a restart and the restarted map has
// it, and the footprint reaches the costmap without a restart. The mapper and its options: chosen
// in the dock (in step with the toolbar's Mapper box), pending until Restart mapping, refused
// with the options' own message when invalid, and the running filter has the particles asked
// for. A mapper only the test registers brings its own rows and runs from the toolbar. The Live
// scan dock's Filtered view shows the gated scan the mapper got, Raw the whole one.

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QToolButton>
#include <QtTest>
#include <algorithm>

#include "controls_panel.h"
#include "io/recording_io.h"
#include "main_window.h"
#include "map_view.h"
#include "scan_view.h"
#include "sim/simulated_scanner.h"
#include "test_support.h"
#include "testing/mapper_testing.h"
#include "testing/odometry_replay_mapper.h"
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

// The farthest valid reading of a scan (0 without one).
float farthestValid(const lidarmap::LaserScan& s) {
  float far = 0.0f;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.valid(i)) far = std::max(far, s.ranges[i]);
  return far;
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
    QVERIFY2(!restart->isEnabled(), qPrintable(panel->noteText()));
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

  void mapperAndItsOptionsRestartFromTheControls() {
    MainWindowOptions o;
    o.connect_at_start = false;
    o.replay_speed = 1.0;
    o.session.publish_interval = std::chrono::milliseconds(100);
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ControlsPanel* panel = w.controlsPanel();
    w.controlsDock()->show();
    w.controlsDock()->raise();
    auto* toolbar_box = w.findChild<QComboBox*>(QStringLiteral("mapperBox"));
    auto* mapper = child<QComboBox>(*panel, "controlsMapperBox");
    auto* particles = child<QSpinBox>(*panel, "rbpf.particles");
    auto* restart = child<QPushButton>(*panel, "restartMappingButton");
    auto* levels = child<QSpinBox>(*panel, "hector.map_multi_res_levels");
    QVERIFY(toolbar_box && mapper && particles && restart && levels);
    QCOMPARE(mapper->currentText(), QStringLiteral("Hector"));
    QVERIFY(panel->shownMapper() == "hector" && levels->isVisible() && !particles->isVisible());
    QCOMPARE(particles->value(), 30);  // RbpfOptions' default
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->map, 15000);
    QVERIFY(!w.lastSnapshot()->particles);

    // The particle filter with 7 particles: pending until the restart, the toolbar unchanged.
    mapper->setCurrentIndex(mapper->findText(QStringLiteral("Particle filter")));
    QVERIFY(panel->shownMapper() == "rbpf" && particles->isVisible() && !levels->isVisible());
    particles->setValue(7);
    QVERIFY(panel->restartPending() && restart->isEnabled());
    QVERIFY2(panel->noteText().contains(QStringLiteral("particles 30 \u2192 7")) &&
                 panel->noteText().contains(QStringLiteral("Particle filter")),
             qPrintable(panel->noteText()));
    QCOMPARE(toolbar_box->currentText(), QStringLiteral("Hector"));
    QTest::qWait(300);
    QVERIFY(!w.lastSnapshot()->particles);
    QVERIFY(w.grab().save(
        lidarmap::testing::screenshotPath(QStringLiteral("controls_mapper_pending.png"))));
    QTest::mouseClick(restart, Qt::LeftButton);
    QVERIFY(!panel->restartPending() && !restart->isEnabled());
    QCOMPARE(toolbar_box->currentText(), QStringLiteral("Particle filter"));  // Controls -> toolbar
    // The running session's filter has 7 particles, and the map view draws those.
    const auto seven = [&w] {
      const auto s = w.lastSnapshot();
      return s && s->particles && s->particles->size() == 7u &&
             w.mapView()->particles() == s->particles;
    };
    QTRY_VERIFY_WITH_TIMEOUT(seven(), 15000);
    QVERIFY(w.lastSnapshot()->best_particle >= 0 && w.lastSnapshot()->best_particle < 7);

    // An invalid option is refused with the options' own message and never sent; the toolbar
    // then cannot switch either, and says why.
    mapper->setCurrentIndex(mapper->findText(QStringLiteral("Hector")));
    auto* factor_free = child<QDoubleSpinBox>(*panel, "hector.update_factor_free");
    QVERIFY(factor_free);
    factor_free->setValue(0.5);  // HectorOptions wants (0, 0.5)
    auto* error = child<QLabel>(*panel, "mapperSettingsError");
    QVERIFY(error->isVisible());
    QVERIFY2(error->text().contains(QStringLiteral("update_factor_free")), qPrintable(error->text()));
    QVERIFY(!restart->isEnabled());
    QVERIFY(!panel->restartMapping());
    const int hector_index = toolbar_box->findText(QStringLiteral("Hector"));
    toolbar_box->setCurrentIndex(hector_index);
    emit toolbar_box->activated(hector_index);
    QCOMPARE(toolbar_box->currentText(), QStringLiteral("Particle filter"));
    QVERIFY2(w.statusBar()->currentMessage().contains(QStringLiteral("update_factor_free")),
             qPrintable(w.statusBar()->currentMessage()));
    QTest::qWait(100);  // the layout settles
    QVERIFY(w.grab().save(
        lidarmap::testing::screenshotPath(QStringLiteral("controls_mapper_invalid.png"))));
    QTest::qWait(300);
    QVERIFY(seven());

    // Toolbar -> Controls: Hector from the toolbar (with the corrected option) is one restart.
    factor_free->setValue(0.35);
    QVERIFY(!error->isVisible());
    mapper->setCurrentIndex(mapper->findText(QStringLiteral("Particle filter")));
    QVERIFY(panel->noteText().contains(QStringLiteral("update_factor_free 0.4 \u2192 0.35")));
    toolbar_box->setCurrentIndex(hector_index);
    emit toolbar_box->activated(hector_index);
    QCOMPARE(mapper->currentText(), QStringLiteral("Hector"));
    QVERIFY(!panel->restartPending());
    const lidarmap::session::MapperSettings& active = panel->activeSettings();
    QCOMPARE(std::get<double>(*active.find("hector")->options().get("update_factor_free")), 0.35);
    QCOMPARE(std::get<double>(*active.find("rbpf")->options().get("particles")), 7.0);
    QTRY_VERIFY_WITH_TIMEOUT(!w.lastSnapshot()->particles && !w.mapView()->particles() &&
                                 w.lastSnapshot()->map && w.lastSnapshot()->has_pose,
                             15000);
    QTest::qWait(100);  // the layout settles
    QVERIFY(w.grab().save(
        lidarmap::testing::screenshotPath(QStringLiteral("controls_mapper_hector.png"))));

    // The next particle filter starts with the 7 particles set before.
    const int rbpf_index = toolbar_box->findText(QStringLiteral("Particle filter"));
    toolbar_box->setCurrentIndex(rbpf_index);
    emit toolbar_box->activated(rbpf_index);
    QCOMPARE(mapper->currentText(), QStringLiteral("Particle filter"));
    QTRY_VERIFY_WITH_TIMEOUT(seven(), 15000);
    w.disconnectSource();
  }

  // A mapper registered by name (one only the tests have) brings its rows to the dock and its
  // entry to the toolbar's Mapper box, and the window runs it: nothing else in the window knows
  // it.
  void aRegisteredMapperBringsItsRowsAndRuns() {
    lidarmap::testing::registerOdometryReplayMapper();
    const QString name = QString::fromLatin1(lidarmap::testing::kOdometryReplayMapper);
    MainWindowOptions o;
    o.connect_at_start = false;
    o.replay_speed = 2.0;
    o.session.publish_interval = std::chrono::milliseconds(100);
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ControlsPanel* panel = w.controlsPanel();
    w.controlsDock()->show();
    w.controlsDock()->raise();
    auto* every = panel->findChild<QSpinBox*>(name + QStringLiteral(".map_every"));
    auto* mapper = child<QComboBox>(*panel, "controlsMapperBox");
    auto* toolbar_box = w.findChild<QComboBox*>(QStringLiteral("mapperBox"));
    QVERIFY(every && mapper && toolbar_box);
    QVERIFY(!every->isVisible());
    QCOMPARE(every->value(), 1);  // its default
    const int index = toolbar_box->findData(name);
    QVERIFY(index >= 0);
    QCOMPARE(toolbar_box->itemText(index), QStringLiteral("Odometry replay (test)"));
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->map, 15000);

    // Its option in the dock, then the mapper from the toolbar: one restart with both.
    mapper->setCurrentIndex(mapper->findData(name));
    QVERIFY(every->isVisible());
    every->setValue(4);
    QVERIFY2(panel->noteText().contains(QStringLiteral("map_every 1 \u2192 4")),
             qPrintable(panel->noteText()));
    toolbar_box->setCurrentIndex(index);
    emit toolbar_box->activated(index);
    QVERIFY(!panel->restartPending());
    const auto running = [&w, &name] {
      const auto s = w.lastSnapshot();
      return s && s->mapper == name.toStdString() && s->map &&
             lidarmap::testing::counterOf(*s, "integrated") > 5;
    };
    QTRY_VERIFY_WITH_TIMEOUT(running(), 15000);
    // map_every 4: a quarter of its scans went into the map.
    const auto s = w.lastSnapshot();
    QVERIFY(lidarmap::testing::counterOf(*s, "integrated") <=
            static_cast<long long>(s->trajectory->size() + 3) / 4);
    QVERIFY(!s->particles);
    // The status bar shows its counter.
    auto* label = w.findChild<QLabel*>(QStringLiteral("mapperLabel"));
    QTRY_VERIFY_WITH_TIMEOUT(label && label->text().contains(QStringLiteral("integrated")), 5000);
    QVERIFY(w.grab().save(
        lidarmap::testing::screenshotPath(QStringLiteral("controls_registered_mapper.png"))));
    w.disconnectSource();
  }

  void liveScanShowsRawOrWhatTheMapperGot() {
    MainWindowOptions o;
    o.connect_at_start = false;
    o.replay_speed = 1.0;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    lidarmap::widgets::ScanView* view = w.scanView();
    auto* raw_button = w.findChild<QToolButton*>(QStringLiteral("scanRawButton"));
    auto* filtered_button = w.findChild<QToolButton*>(QStringLiteral("scanFilteredButton"));
    QVERIFY(view && raw_button && filtered_button);
    QVERIFY(raw_button->isChecked());
    QCOMPARE(view->scanKind(), lidarmap::widgets::ScanView::ScanKind::Raw);
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(view->hasScan() && farthestValid(view->shownScan()) > 5.5f, 15000);

    // Range gate 0.5..3 m from the Controls dock.
    ControlsPanel* panel = w.controlsPanel();
    child<QDoubleSpinBox>(*panel, "rangeGateMax")->setValue(3.0);
    child<QCheckBox>(*panel, "rangeGateBox")->setChecked(true);
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->filter_stats.last_gated > 0 &&
                                 view->removedBeams() > 0,
                             5000);
    // Raw still shows the far beams.
    QVERIFY(!view->showsFiltered());
    QVERIFY(farthestValid(view->shownScan()) > 3.5f);
    QTest::mouseClick(filtered_button, Qt::LeftButton);
    QVERIFY(filtered_button->isChecked() && !raw_button->isChecked());
    QVERIFY(view->showsFiltered());
    // Over several scans: nothing beyond 3 m is drawn, and the removed ones are counted.
    const uint64_t received = view->scansReceived();
    QTRY_VERIFY_WITH_TIMEOUT(view->scansReceived() > received + 5, 5000);
    for (int k = 0; k < 5; ++k) {
      const float far = farthestValid(view->shownScan());
      QVERIFY2(far > 0.0f && far <= 3.0f, qPrintable(QString::number(far)));
      QVERIFY(view->removedBeams() > 0);
      QCOMPARE(view->drawnPoints() + view->removedBeams(), view->scan().validCount());
      QTest::qWait(60);
    }
    QTest::qWait(100);  // the layout settles
    QVERIFY(w.grab().save(
        lidarmap::testing::screenshotPath(QStringLiteral("live_scan_filtered.png"))));
    QVERIFY(view->grab().save(
        lidarmap::testing::screenshotPath(QStringLiteral("live_scan_filtered_view.png"))));
    QTest::mouseClick(raw_button, Qt::LeftButton);
    QVERIFY(!view->showsFiltered());
    QVERIFY(farthestValid(view->shownScan()) > 3.5f);
    w.disconnectSource();
  }

 private:
  QTemporaryDir dir_;
  QString bag_;
};

QTEST_MAIN(GuiControlsTest)
#include "gui_controls_test.moc"
