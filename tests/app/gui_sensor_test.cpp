// The Sensor dock in the real main window against the built-in emulator: it shows the device's
// identity and status, a change to 25 Hz / 0.25 deg made in the dock reaches the emulator (its
// own configuration, and scans with 1081 beams), a combination the LMS100 refuses is refused
// before anything is sent, Save to device writes the EEPROM once, and the dock is disabled with
// a hint for a recording.

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QtTest>
#include <atomic>
#include <memory>

#include "io/recording_io.h"
#include "main_window.h"
#include "sensor_panel.h"
#include "session/emulated_lms100_source.h"
#include "sim/simulated_scanner.h"
#include "test_support.h"
#include "theme.h"

using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;
using lidarmap::app::SensorPanel;

namespace {

// The emulated source the worker made last; the session owns it (valid while connected).
std::atomic<lidarmap::session::EmulatedLms100Source*> g_emulated{nullptr};

MainWindowOptions observedEmulator() {
  MainWindowOptions o;
  o.source_factory = [](const lidarmap::session::SourceSpec& spec) {
    std::unique_ptr<lidarmap::session::ScanSource> source = lidarmap::session::makeSource(spec);
    if (auto* e = dynamic_cast<lidarmap::session::EmulatedLms100Source*>(source.get()))
      g_emulated = e;
    return source;
  };
  return o;
}

lidarmap::sensor::EmulatorStats emulatorStats() {
  auto* e = g_emulated.load();
  if (!e) return {};
  return e->emulatorStats().value_or(lidarmap::sensor::EmulatorStats{});
}

std::size_t shownBeams(const MainWindow& w) {
  const auto s = w.lastSnapshot();
  return s && s->scan ? s->scan->ranges.size() : 0;
}

void selectData(QComboBox* box, int value) {
  const int i = box->findData(value);
  QVERIFY(i >= 0);
  box->setCurrentIndex(i);
}

void screenshot(QWidget& w, const char* name) {
  const QString path = lidarmap::testing::screenshotPath(QString::fromLatin1(name));
  QVERIFY2(w.grab().save(path, "PNG"), qPrintable(path));
  qInfo("screenshot: %s", qPrintable(path));
}

}  // namespace

class GuiSensorTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { lidarmap::app::applyDarkTheme(*qApp); }

  void configurationChangeReachesTheEmulator() {
    MainWindow w(observedEmulator());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.sensorDock()->raise();
    SensorPanel* panel = w.sensorPanel();
    QVERIFY(panel);
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->source_status.connected,
                             15000);
    QTRY_COMPARE_WITH_TIMEOUT(shownBeams(w), std::size_t{541}, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(panel->available(), 5000);
    // Identity as the client read it (DeviceIdent; serial number from the scan telegrams).
    QTRY_VERIFY_WITH_TIMEOUT(panel->identityText().contains(QStringLiteral("LMS10x_FieldEval")),
                             5000);
    QTRY_VERIFY_WITH_TIMEOUT(panel->identityText().contains(QStringLiteral("V1.36")), 5000);
    QTRY_VERIFY_WITH_TIMEOUT(panel->identityText().contains(QStringLiteral("0xA037B9")), 5000);
    // Status: the STlms poll (every second) says "measurement"; the rate approaches 50/s.
    QTRY_VERIFY_WITH_TIMEOUT(panel->statusText().contains(QStringLiteral("measurement")), 5000);
    QVERIFY2(panel->statusText().contains(QStringLiteral("clean")), qPrintable(panel->statusText()));
    QVERIFY2(panel->statusText().contains(QStringLiteral("within range")),
             qPrintable(panel->statusText()));
    QTRY_VERIFY_WITH_TIMEOUT(panel->statusText().contains(QStringLiteral("of 50 scans/s")), 5000);

    auto* freq = panel->findChild<QComboBox*>(QStringLiteral("sensorFrequency"));
    auto* res = panel->findChild<QComboBox*>(QStringLiteral("sensorResolution"));
    auto* apply = panel->findChild<QPushButton*>(QStringLiteral("sensorApply"));
    QVERIFY(freq && res && apply);
    // The form follows the device: 50 Hz, 0.5 deg.
    QCOMPARE(freq->currentData().toInt(), 5000);
    QCOMPARE(res->currentData().toInt(), 5000);
    screenshot(w, "sensor_dock_50hz.png");

    // An invalid combination (50 Hz at 0.25 deg) is refused before sending.
    QSignalSpy requests(panel, &SensorPanel::applyRequested);
    selectData(res, 2500);
    QVERIFY(!panel->validationMessage().isEmpty());
    QVERIFY(!apply->isEnabled());
    QVERIFY(!panel->apply());
    QCOMPARE(requests.count(), 0);
    QVERIFY2(panel->messageText().startsWith(QStringLiteral("Not sent")),
             qPrintable(panel->messageText()));
    screenshot(w, "sensor_dock_invalid.png");
    QTest::qWait(300);
    QCOMPARE(emulatorStats().config.resolution, 5000u);  // nothing reached the device

    // 25 Hz at 0.25 deg is valid: Apply sends it, and the emulator runs with it.
    selectData(freq, 2500);
    QVERIFY2(panel->validationMessage().isEmpty(), qPrintable(panel->validationMessage()));
    QVERIFY(apply->isEnabled());
    QTest::mouseClick(apply, Qt::LeftButton);
    QCOMPARE(requests.count(), 1);
    QVERIFY(panel->applyPending());
    QTRY_VERIFY_WITH_TIMEOUT(!panel->applyPending(), 10000);
    QVERIFY2(panel->messageText().startsWith(QStringLiteral("Applied")),
             qPrintable(panel->messageText()));
    const lidarmap::sensor::EmulatorStats st = emulatorStats();
    QCOMPARE(st.config.frequency, 2500u);
    QCOMPARE(st.config.resolution, 2500u);
    QCOMPARE(st.eeprom_writes, uint64_t{0});
    QTRY_COMPARE_WITH_TIMEOUT(shownBeams(w), std::size_t{1081}, 10000);
    QTRY_VERIFY_WITH_TIMEOUT(panel->statusText().contains(QStringLiteral("of 25 scans/s")), 5000);
    // Reconfiguring is not losing scans: the telegrams made while unsubscribed are not gaps.
    QCOMPARE(w.lastSnapshot()->dropped, uint64_t{0});
    // The form now shows the configuration read back from the device.
    QCOMPARE(freq->currentData().toInt(), 2500);
    QCOMPARE(res->currentData().toInt(), 2500);
    QTest::qWait(1500);  // a measured rate at the new configuration in the screenshot
    screenshot(w, "sensor_dock_25hz.png");

    // Save to device (the confirmation turned off): the mean filter and RSSI with it.
    auto* mean = panel->findChild<QCheckBox*>(QStringLiteral("sensorMeanFilter"));
    auto* mean_n = panel->findChild<QSpinBox*>(QStringLiteral("sensorMeanScans"));
    auto* rssi = panel->findChild<QCheckBox*>(QStringLiteral("sensorRssi"));
    QVERIFY(mean && mean_n && rssi);
    mean->setChecked(true);
    mean_n->setValue(5);
    rssi->setChecked(true);
    panel->setConfirmSave(false);
    QVERIFY(panel->saveToDevice());
    QTRY_VERIFY_WITH_TIMEOUT(!panel->applyPending(), 10000);
    QVERIFY2(panel->messageText().contains(QStringLiteral("saved to the device")),
             qPrintable(panel->messageText()));
    const lidarmap::sensor::EmulatorStats saved = emulatorStats();
    QCOMPARE(saved.eeprom_writes, uint64_t{1});
    QVERIFY(saved.mean_filter.enabled);
    QCOMPARE(saved.mean_filter.scans, 5u);
    QVERIFY(saved.rssi);
    // The scans now carry intensities; the configured rate is 25 / 5 = 5 scans/s.
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->scan && !w.lastSnapshot()->scan->intensities.empty(),
                             10000);
    QTRY_VERIFY_WITH_TIMEOUT(panel->statusText().contains(QStringLiteral("of 5 scans/s")), 5000);
    QTRY_VERIFY_WITH_TIMEOUT(mean->isChecked() && rssi->isChecked() && mean_n->value() == 5, 3000);
    w.disconnectSource();
    QTRY_VERIFY_WITH_TIMEOUT(!panel->available(), 5000);
    g_emulated = nullptr;
  }

  // The panel on its own, fed a client status: what the form lets through.
  void validationRefusesWhatTheLms100DoesNot() {
    SensorPanel panel;
    panel.setAvailable(true);
    auto st = std::make_shared<lidarmap::sensor::ClientStatus>();
    st->state = lidarmap::sensor::ClientState::kConnecting;
    panel.setSensorStatus(st);
    QSignalSpy requests(&panel, &SensorPanel::applyRequested);
    QVERIFY(panel.validationMessage().isEmpty());  // the device's 50 Hz, 0.5 deg
    QVERIFY(!panel.apply());  // not streaming yet
    auto streaming = std::make_shared<lidarmap::sensor::ClientStatus>(*st);
    streaming->state = lidarmap::sensor::ClientState::kStreaming;
    panel.setSensorStatus(streaming);

    auto* freq = panel.findChild<QComboBox*>(QStringLiteral("sensorFrequency"));
    auto* res = panel.findChild<QComboBox*>(QStringLiteral("sensorResolution"));
    auto* start = panel.findChild<QDoubleSpinBox*>(QStringLiteral("sensorStartAngle"));
    auto* stop = panel.findChild<QDoubleSpinBox*>(QStringLiteral("sensorStopAngle"));
    auto* mean = panel.findChild<QCheckBox*>(QStringLiteral("sensorMeanFilter"));
    auto* mean_n = panel.findChild<QSpinBox*>(QStringLiteral("sensorMeanScans"));
    QVERIFY(freq && res && start && stop && mean && mean_n);
    selectData(freq, 2500);
    selectData(res, 2500);
    QVERIFY(panel.validationMessage().isEmpty());
    // A sector: on the resolution's grid it is fine, off it not; start must be below stop.
    start->setValue(0.0);
    stop->setValue(180.0);
    QVERIFY(panel.validationMessage().isEmpty());
    QCOMPARE(panel.formSettings().scan->beamCount(), 721);
    start->setValue(0.1);
    QVERIFY(panel.validationMessage().contains(QStringLiteral("multiples")));
    start->setValue(180.0);
    QVERIFY(panel.validationMessage().contains(QStringLiteral("below")));
    start->setValue(-45.0);
    stop->setValue(225.0);
    // The device mean filter: N up to half the frequency (a scan at least every 0.5 s).
    mean->setChecked(true);
    mean_n->setValue(12);
    QVERIFY(panel.validationMessage().isEmpty());
    mean_n->setValue(13);
    QVERIFY(panel.validationMessage().contains(QStringLiteral("N \u2264 12")));
    QVERIFY(!panel.apply());
    selectData(res, 5000);
    selectData(freq, 5000);
    QVERIFY(panel.validationMessage().isEmpty());  // at 50 Hz, N = 13 is fine
    QVERIFY(panel.apply());
    QCOMPARE(requests.count(), 1);
    const auto sent = requests.at(0).at(0).value<lidarmap::sensor::DeviceSettings>();
    QCOMPARE(sent.scan->frequency, 5000u);
    QCOMPARE(sent.mean_filter->scans, 13u);
    QVERIFY(sent.mean_filter->enabled);
    QVERIFY(!sent.save_to_eeprom);
    QVERIFY(panel.applyPending());
    QVERIFY(!panel.apply());  // one change at a time
    panel.showApplyResult(false, QStringLiteral("invalid scan area"), false);
    QVERIFY(!panel.applyPending());
    QVERIFY(panel.messageText().contains(QStringLiteral("invalid scan area")));
  }

  void disabledWithAHintForARecording() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString bag = dir.filePath(QStringLiteral("lab2.bag"));
    {
      lidarmap::sim::SimulatedScanner scanner(lidarmap::sim::World::builtin("lab"),
                                              lidarmap::sim::RobotPath::builtinFor("lab"));
      lidarmap::io::Recording rec;
      for (uint64_t k = 0; k < 100; ++k) {
        lidarmap::io::RecordedScan r;
        r.scan = scanner.scan(k, lidarmap::sim::BeamGeometry{}).scan;
        rec.scans.push_back(std::move(r));
      }
      QVERIFY(lidarmap::io::writeRosBag(rec, bag.toStdString()).ok());
    }
    MainWindowOptions o;
    o.connect_at_start = false;
    o.replay_speed = 0.25;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.sensorDock()->raise();
    QVERIFY(!w.sensorPanel()->available());
    QVERIFY(w.openRecording(bag));
    QTRY_VERIFY_WITH_TIMEOUT(w.sourceOpen(), 10000);
    auto* hint = w.sensorPanel()->findChild<QLabel*>(QStringLiteral("sensorHint"));
    QVERIFY(hint);
    QTRY_VERIFY_WITH_TIMEOUT(hint->text().contains(QStringLiteral("recording")), 5000);
    QVERIFY(!w.sensorPanel()->available());
    QVERIFY(!w.sensorPanel()->apply());
    auto* apply = w.sensorPanel()->findChild<QPushButton*>(QStringLiteral("sensorApply"));
    QVERIFY(apply && !apply->isEnabled());
    screenshot(w, "sensor_dock_recording.png");
  }
};

QTEST_MAIN(GuiSensorTest)
#include "gui_sensor_test.moc"
