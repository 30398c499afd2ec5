// MappingWorker and MappingSession with a fake scan source: the worker on its own thread, the
// publish rate limit, ordered shutdown, failures; and the source spec parser the GUI uses.

#include "mapping_worker.h"

#include <QElapsedTimer>
#include <QFileInfo>
#include <QSemaphore>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QThread>
#include <QtTest>
#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "io/map_file.h"
#include "io/recording_io.h"
#include "session/mapping_session.h"
#include "session/sensor_control.h"
#include "session/source_spec.h"
#include "test_support.h"

using lidarmap::LaserScan;
using lidarmap::Status;
using lidarmap::app::MappingWorker;
using lidarmap::session::MappingSession;
using lidarmap::session::ScanSource;
using lidarmap::session::Snapshot;
using lidarmap::session::SourceSpec;
using lidarmap::session::SourceStatus;
using SnapshotPtr = std::shared_ptr<const Snapshot>;

namespace {

struct FakeSourceOptions {
  std::chrono::microseconds period{0};  // between scans; 0 = as fast as asked
  int64_t finish_after = -1;            // scans, then finished
  int64_t stall_after = -1;             // scans, then nothing more (but not finished)
  bool fail_start = false;
};

// Scans of a 3 m circle, numbered by scan_counter; thread-safe status().
class FakeSource : public ScanSource {
 public:
  explicit FakeSource(FakeSourceOptions o, std::atomic<int>* alive = nullptr)
      : o_(o), alive_(alive) {
    if (alive_) ++*alive_;
  }
  ~FakeSource() override {
    if (alive_) --*alive_;
  }
  Status start() override {
    if (o_.fail_start) return Status::failure("fake: the device said no");
    started_ = true;
    return Status::success();
  }
  void stop() override { started_ = false; }
  std::optional<LaserScan> next(std::chrono::milliseconds timeout) override {
    if (!started_ || finished()) {
      std::this_thread::sleep_for(
          std::min<std::chrono::milliseconds>(timeout, std::chrono::milliseconds(2)));
      return std::nullopt;
    }
    if (o_.stall_after >= 0 && count_ >= o_.stall_after) {
      std::this_thread::sleep_for(timeout);
      return std::nullopt;
    }
    if (o_.period.count() > 0) std::this_thread::sleep_for(o_.period);
    LaserScan s = lidarmap::testing::circleScan(3.0f);
    s.scan_counter = static_cast<uint32_t>(++count_);
    return s;
  }
  SourceStatus status() const override {
    SourceStatus s;
    s.state = finished() ? "finished" : (started_ ? "streaming" : "disconnected");
    s.connected = started_ && !finished();
    s.finished = finished();
    s.scans = static_cast<uint64_t>(count_.load());
    return s;
  }
  std::string describe() const override { return "fake source"; }

 private:
  bool finished() const { return o_.finish_after >= 0 && count_ >= o_.finish_after; }
  const FakeSourceOptions o_;
  std::atomic<int>* alive_;
  std::atomic<bool> started_{false};
  std::atomic<int64_t> count_{0};
};

// A FakeSource that is also a configurable LMS100: applySettings hands back a future the test
// fulfils when it likes (a device that takes its time), and counts the requests.
class FakeSensorSource : public FakeSource, public lidarmap::session::SensorControl {
 public:
  struct Shared {
    std::mutex mutex;
    std::vector<lidarmap::sensor::DeviceSettings> requests;
    std::promise<Status> pending;
  };
  FakeSensorSource(FakeSourceOptions o, std::shared_ptr<Shared> shared)
      : FakeSource(o), shared_(std::move(shared)) {}
  std::future<Status> applySettings(const lidarmap::sensor::DeviceSettings& s) override {
    std::lock_guard<std::mutex> lock(shared_->mutex);
    shared_->requests.push_back(s);
    shared_->pending = std::promise<Status>();
    return shared_->pending.get_future();
  }
  std::optional<lidarmap::sensor::ReceivedScan> nextReceived(
      std::chrono::milliseconds timeout) override {
    std::optional<LaserScan> s = next(timeout);
    if (!s) return std::nullopt;
    lidarmap::sensor::ReceivedScan r;
    r.scan = std::move(*s);
    r.raw = "sSN LMDscandata fake";
    return r;
  }
  lidarmap::sensor::ClientStatus clientStatus() const override {
    lidarmap::sensor::ClientStatus c;
    c.state = lidarmap::sensor::ClientState::kStreaming;
    c.ident = lidarmap::sensor::DeviceIdent{"FAKE", "V0"};
    return c;
  }

 private:
  std::shared_ptr<Shared> shared_;
};

// A worker on its own thread, shut down the way the main window does it.
struct WorkerOnThread {
  explicit WorkerOnThread(MappingWorker::SourceFactory f)
      : worker(new MappingWorker(std::move(f))) {
    worker->moveToThread(&thread);
    QObject::connect(&thread, &QThread::finished, worker, &QObject::deleteLater);
    thread.start();
  }
  ~WorkerOnThread() {
    thread.quit();
    thread.wait();
  }
  void connectTo(const SourceSpec& spec) {
    MappingWorker* w = worker;
    QMetaObject::invokeMethod(
        worker, [w, spec] { w->connectToSource(spec); }, Qt::QueuedConnection);
  }
  void disconnect() {
    MappingWorker* w = worker;
    QMetaObject::invokeMethod(
        worker, [w] { w->disconnectSource(); }, Qt::QueuedConnection);
  }
  QThread thread;
  MappingWorker* worker;
};

SnapshotPtr lastOf(const QSignalSpy& spy) {
  return spy.isEmpty() ? nullptr : spy.last().at(0).value<SnapshotPtr>();
}

}  // namespace

class MappingWorkerTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { MappingWorker::registerMetaTypes(); }

  void sessionVersionsAndScans() {
    FakeSourceOptions o;
    o.finish_after = 3;
    MappingSession session(std::make_unique<FakeSource>(o));
    QCOMPARE(session.snapshot()->version, uint64_t{0});
    QVERIFY(!session.snapshot()->scan);
    QVERIFY(session.start().ok());
    const uint64_t v0 = session.snapshot()->version;
    QVERIFY(session.step(std::chrono::milliseconds(10)));
    SnapshotPtr a = session.snapshot();
    QVERIFY(a->version > v0);
    QVERIFY(a->scan);
    QCOMPARE(a->scan_index, uint64_t{1});
    QCOMPARE(a->total_scans, uint64_t{1});
    QCOMPARE(a->source, std::string("fake source"));
    QVERIFY(session.step(std::chrono::milliseconds(10)));
    QVERIFY(session.step(std::chrono::milliseconds(10)));
    SnapshotPtr b = session.snapshot();
    QVERIFY(b->version > a->version);
    QVERIFY(b->scan != a->scan);
    QCOMPARE(b->scan->scan_counter, uint32_t{3});
    QCOMPARE(a->total_scans, uint64_t{1});  // snapshots are immutable
    QVERIFY(!session.step(std::chrono::milliseconds(10)));
    QVERIFY(session.finished());
    QVERIFY(session.snapshot()->source_status.finished);
    QVERIFY(!session.snapshot()->running);
    QCOMPARE(session.snapshot()->total_scans, uint64_t{3});
  }

  void rateFollowsTheSourceAndDecaysWhenItStalls() {
    FakeSourceOptions o;
    o.period = std::chrono::milliseconds(10);  // at most 100 scans/s (sleep overshoots)
    o.stall_after = 40;
    MappingSession session(std::make_unique<FakeSource>(o));
    QVERIFY(session.start().ok());
    for (int i = 0; i < 40; ++i) QVERIFY(session.step(std::chrono::milliseconds(50)));
    const double rate = session.snapshot()->scans_per_second;
    QVERIFY2(rate > 50.0 && rate <= 101.0, qPrintable(QString::number(rate)));
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < 1300) session.step(std::chrono::milliseconds(20));
    QCOMPARE(session.snapshot()->scans_per_second, 0.0);
    QCOMPARE(session.snapshot()->total_scans, uint64_t{40});
  }

  void publishesAtMostThirtyPerSecond() {
    FakeSourceOptions o;
    o.period = std::chrono::microseconds(500);  // 2000 scans/s
    WorkerOnThread w([o](const SourceSpec&) { return std::make_unique<FakeSource>(o); });
    QSignalSpy snaps(w.worker, &MappingWorker::snapshotReady);
    QSignalSpy started(w.worker, &MappingWorker::sourceStarted);
    w.connectTo(SourceSpec{});
    QTRY_COMPARE(started.count(), 1);
    QCOMPARE(started.first().at(0).toString(), QStringLiteral("fake source"));
    snaps.clear();
    QTest::qWait(1000);
    const int n = snaps.count();
    QVERIFY2(n >= 10 && n <= 32, qPrintable(QString::number(n)));
    SnapshotPtr last = lastOf(snaps);
    QVERIFY(last);
    QVERIFY2(last->total_scans > 200, qPrintable(QString::number(last->total_scans)));
    QVERIFY(last->scans_per_second > 200.0);
    // Versions only grow.
    uint64_t prev = 0;
    for (const QList<QVariant>& args : snaps) {
      const uint64_t v = args.at(0).value<SnapshotPtr>()->version;
      QVERIFY(v > prev);
      prev = v;
    }
  }

  void disconnectStopsAndReportsFinalCounts() {
    std::atomic<int> alive{0};
    FakeSourceOptions o;
    o.period = std::chrono::microseconds(2000);
    WorkerOnThread w(
        [o, &alive](const SourceSpec&) { return std::make_unique<FakeSource>(o, &alive); });
    QSignalSpy snaps(w.worker, &MappingWorker::snapshotReady);
    QSignalSpy stopped(w.worker, &MappingWorker::sourceStopped);
    w.connectTo(SourceSpec{});
    QTRY_VERIFY(lastOf(snaps) && lastOf(snaps)->total_scans > 10);
    w.disconnect();
    QTRY_COMPARE(stopped.count(), 1);
    QCOMPARE(alive.load(), 0);  // the source is gone
    SnapshotPtr last = lastOf(snaps);
    QVERIFY(!last->running);
    QVERIFY(!last->source_status.connected);
    QCOMPARE(last->source_status.state, std::string("disconnected"));
    const int count = snaps.count();
    QTest::qWait(100);
    QCOMPARE(snaps.count(), count);
  }

  void latestConnectWins() {
    std::atomic<int> alive{0};
    std::atomic<int> made{0};
    WorkerOnThread w([&](const SourceSpec&) {
      ++made;
      FakeSourceOptions o;
      o.period = std::chrono::microseconds(1000);
      return std::make_unique<FakeSource>(o, &alive);
    });
    QSignalSpy started(w.worker, &MappingWorker::sourceStarted);
    for (int i = 0; i < 5; ++i) w.connectTo(SourceSpec{});
    QTRY_COMPARE(started.count(), 5);
    QCOMPARE(made.load(), 5);
    QCOMPARE(alive.load(), 1);  // each connect closed the previous source
  }

  void finishedSourceDeliversEveryScan() {
    FakeSourceOptions o;
    o.finish_after = 500;
    WorkerOnThread w([o](const SourceSpec&) { return std::make_unique<FakeSource>(o); });
    QSignalSpy snaps(w.worker, &MappingWorker::snapshotReady);
    QSignalSpy stopped(w.worker, &MappingWorker::sourceStopped);
    w.connectTo(SourceSpec{});
    QTRY_COMPARE_WITH_TIMEOUT(stopped.count(), 1, 10000);
    SnapshotPtr last = lastOf(snaps);
    QCOMPARE(last->total_scans, uint64_t{500});  // the final snapshot is always published
    QCOMPARE(last->scan->scan_counter, uint32_t{500});
    QVERIFY(last->source_status.finished);
  }

  void sensorCommandsNeedAnLms100Source() {
    FakeSourceOptions o;
    o.period = std::chrono::microseconds(2000);
    WorkerOnThread w([o](const SourceSpec&) { return std::make_unique<FakeSource>(o); });
    QSignalSpy status(w.worker, &MappingWorker::sensorStatusReady);
    QSignalSpy applied(w.worker, &MappingWorker::sensorApplied);
    QSignalSpy started(w.worker, &MappingWorker::sourceStarted);
    w.connectTo(SourceSpec{});
    QTRY_COMPARE(started.count(), 1);
    QTRY_VERIFY(!status.isEmpty());
    QVERIFY(!status.last().at(0).value<std::shared_ptr<const lidarmap::sensor::ClientStatus>>());
    MappingWorker* worker = w.worker;
    QMetaObject::invokeMethod(
        worker, [worker] { worker->applySensorSettings({}); }, Qt::QueuedConnection);
    QTRY_COMPARE(applied.count(), 1);
    QVERIFY(!applied.first().at(0).toBool());
    QVERIFY(applied.first().at(1).toString().contains(QStringLiteral("not an LMS100")));
  }

  void sensorChangesAreValidatedAndAnsweredWithoutBlocking() {
    auto shared = std::make_shared<FakeSensorSource::Shared>();
    FakeSourceOptions o;
    o.period = std::chrono::microseconds(2000);
    WorkerOnThread w(
        [o, shared](const SourceSpec&) { return std::make_unique<FakeSensorSource>(o, shared); });
    QSignalSpy status(w.worker, &MappingWorker::sensorStatusReady);
    QSignalSpy applied(w.worker, &MappingWorker::sensorApplied);
    QSignalSpy snaps(w.worker, &MappingWorker::snapshotReady);
    w.connectTo(SourceSpec{});
    QTRY_VERIFY(!status.isEmpty() &&
                status.last().at(0).value<std::shared_ptr<const lidarmap::sensor::ClientStatus>>());
    MappingWorker* worker = w.worker;
    const auto send = [worker](lidarmap::sensor::DeviceSettings s) {
      QMetaObject::invokeMethod(
          worker, [worker, s] { worker->applySensorSettings(s); }, Qt::QueuedConnection);
    };
    // 50 Hz at 0.25 deg: refused by the worker, never sent to the device.
    lidarmap::sensor::DeviceSettings bad;
    bad.scan = lidarmap::sensor::DeviceScanConfig{5000, 2500, -450000, 2250000};
    send(bad);
    QTRY_COMPARE(applied.count(), 1);
    QVERIFY(!applied.at(0).at(0).toBool());
    QVERIFY(applied.at(0).at(1).toString().startsWith(QStringLiteral("Not sent")));
    {
      std::lock_guard<std::mutex> lock(shared->mutex);
      QCOMPARE(shared->requests.size(), std::size_t{0});
    }
    // A valid change is sent; while the device takes its time, scans go on and a second
    // change is refused.
    lidarmap::sensor::DeviceSettings good;
    good.scan = lidarmap::sensor::DeviceScanConfig{2500, 2500, -450000, 2250000};
    good.save_to_eeprom = true;
    send(good);
    QTRY_VERIFY([&] {
      std::lock_guard<std::mutex> lock(shared->mutex);
      return shared->requests.size() == 1;
    }());
    const int before = snaps.count();
    QTRY_VERIFY(snaps.count() > before + 3);  // the worker did not wait for the device
    QCOMPARE(applied.count(), 1);
    send(good);
    QTRY_COMPARE(applied.count(), 2);
    QVERIFY(applied.at(1).at(1).toString().contains(QStringLiteral("still being applied")));
    {
      std::lock_guard<std::mutex> lock(shared->mutex);
      QCOMPARE(shared->requests.size(), std::size_t{1});
      shared->pending.set_value(Status::success());
    }
    QTRY_COMPARE(applied.count(), 3);
    QVERIFY(applied.at(2).at(0).toBool());
    QVERIFY(applied.at(2).at(2).toBool());  // saved
  }

  void recordsTheScansOfTheSourceAsABag() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString path = dir.filePath(QStringLiteral("fake.bag"));
    FakeSourceOptions o;
    o.period = std::chrono::microseconds(2000);
    o.stall_after = 1000;  // 2 s of scans: the recording starts well before the source stalls
    WorkerOnThread w([o](const SourceSpec&) { return std::make_unique<FakeSource>(o); });
    QSignalSpy started(w.worker, &MappingWorker::recordingStarted);
    QSignalSpy stopped(w.worker, &MappingWorker::recordingStopped);
    QSignalSpy snaps(w.worker, &MappingWorker::snapshotReady);
    MappingWorker* worker = w.worker;
    // Nothing open: refused.
    QMetaObject::invokeMethod(
        worker, [worker, path] { worker->startRecording(path); }, Qt::QueuedConnection);
    QTRY_COMPARE(stopped.count(), 1);
    QVERIFY(!stopped.at(0).at(1).toBool());
    w.connectTo(SourceSpec{});
    QTRY_VERIFY(lastOf(snaps) && lastOf(snaps)->total_scans > 0);
    QMetaObject::invokeMethod(
        worker, [worker, path] { worker->startRecording(path); }, Qt::QueuedConnection);
    QTRY_COMPARE(started.count(), 1);
    // The source stalls after 1000 scans: everything from the start of the recording is in it.
    QTRY_VERIFY_WITH_TIMEOUT(lastOf(snaps) && lastOf(snaps)->total_scans == 1000, 20000);
    QTest::qWait(100);
    w.disconnect();  // closing the source ends the recording cleanly
    QTRY_COMPARE(stopped.count(), 2);
    QVERIFY2(stopped.at(1).at(1).toBool(), qPrintable(stopped.at(1).at(2).toString()));
    QVERIFY(QFileInfo::exists(path));
    auto rec = lidarmap::io::openRecording(path.toStdString());
    QVERIFY2(rec.ok(), rec.ok() ? "" : rec.error().c_str());
    QVERIFY(!rec->scans.empty());
    QVERIFY(rec->scans.size() < 1000);  // it started after the first scan
    // The last recorded scan is the source's last one; the counters are consecutive.
    QCOMPARE(rec->scans.back().scan.scan_counter, 1000u);
    for (std::size_t i = 1; i < rec->scans.size(); ++i)
      QCOMPARE(rec->scans[i].scan.scan_counter, rec->scans[i - 1].scan.scan_counter + 1);
    QVERIFY(stopped.at(1).at(2).toString().contains(QString::number(rec->scans.size())));
  }

  void startFailureIsReported() {
    FakeSourceOptions o;
    o.fail_start = true;
    WorkerOnThread w([o](const SourceSpec&) { return std::make_unique<FakeSource>(o); });
    QSignalSpy failed(w.worker, &MappingWorker::sourceFailed);
    QSignalSpy snaps(w.worker, &MappingWorker::snapshotReady);
    w.connectTo(SourceSpec{});
    QTRY_COMPARE(failed.count(), 1);
    QVERIFY(failed.first().at(0).toString().contains("the device said no"));
    QVERIFY(lastOf(snaps));
    QCOMPARE(lastOf(snaps)->source_status.state, std::string("error"));
  }

  // Invalid options are refused with the reason, never dropped silently; valid ones are not.
  void invalidOptionsAreReported() {
    FakeSourceOptions o;
    WorkerOnThread w([o](const SourceSpec&) { return std::make_unique<FakeSource>(o); });
    QSignalSpy rejected(w.worker, &MappingWorker::optionsRejected);
    MappingWorker* worker = w.worker;
    lidarmap::session::MapperSettings bad = lidarmap::session::defaultMapperSettings();
    bad.setResolution(-0.05);
    QMetaObject::invokeMethod(
        worker, [worker, bad] { worker->restartMapping(bad); }, Qt::QueuedConnection);
    QTRY_COMPARE(rejected.count(), 1);
    const QString why = rejected.first().at(0).toString();
    QVERIFY2(why.contains(QStringLiteral("map_resolution")), qPrintable(why));
    QMetaObject::invokeMethod(
        worker, [worker] { worker->setInflation(-1.0, 10.0); }, Qt::QueuedConnection);
    QTRY_COMPARE(rejected.count(), 2);
    QVERIFY2(rejected.at(1).at(0).toString().contains(QStringLiteral("inflation_radius")),
             qPrintable(rejected.at(1).at(0).toString()));
    QMetaObject::invokeMethod(
        worker, [worker] { worker->setInflation(0.5, 3.0); }, Qt::QueuedConnection);
    QTest::qWait(100);
    QCOMPARE(rejected.count(), 2);
  }

  void factoryExceptionIsReported() {
    WorkerOnThread w([](const SourceSpec&) -> std::unique_ptr<ScanSource> {
      throw std::runtime_error("cannot make it");
    });
    QSignalSpy failed(w.worker, &MappingWorker::sourceFailed);
    w.connectTo(SourceSpec{});
    QTRY_COMPARE(failed.count(), 1);
    QCOMPARE(failed.first().at(0).toString(), QStringLiteral("cannot make it"));
  }

  // The worker maps what it steps: circle scans make a round room in the map.
  void mapsScansAndSavesTheMapOnRequest() {
    FakeSourceOptions o;
    o.period = std::chrono::microseconds(2000);
    WorkerOnThread w([o](const SourceSpec&) { return std::make_unique<FakeSource>(o); });
    QSignalSpy snaps(w.worker, &MappingWorker::snapshotReady);
    QSignalSpy saved(w.worker, &MappingWorker::mapSaved);
    w.connectTo(SourceSpec{});
    QTRY_VERIFY(lastOf(snaps) && lastOf(snaps)->map && lastOf(snaps)->has_pose);
    const SnapshotPtr s = lastOf(snaps);
    QVERIFY(s->mapping);
    QVERIFY(s->map->known_cells > 1000);  // a 3 m circle: ~28 m^2 at 5 cm
    QVERIFY(std::abs(s->pose.x) < 0.05 && std::abs(s->pose.y) < 0.05);  // it does not move

    QTemporaryDir dir;
    const QString yaml = dir.filePath(QStringLiteral("circle.yaml"));
    MappingWorker* worker = w.worker;
    QMetaObject::invokeMethod(
        worker, [worker, yaml] { worker->saveMap(yaml); }, Qt::QueuedConnection);
    QTRY_COMPARE(saved.count(), 1);
    QVERIFY2(saved.first().at(1).toBool(), qPrintable(saved.first().at(2).toString()));
    const QSize cells = saved.first().at(3).toSize();
    // The circle's 270 degrees seen (5.1 m x 6 m) and a margin of 5 cells each side, at 5 cm.
    QVERIFY2(cells.width() >= 105 && cells.width() <= 125 && cells.height() >= 120 &&
                 cells.height() <= 140,
             qPrintable(QStringLiteral("%1 x %2").arg(cells.width()).arg(cells.height())));
    QCOMPARE(saved.first().at(4).toDouble(), 0.05);
    const auto loaded = lidarmap::io::loadMap(yaml.toStdString());
    QVERIFY2(loaded.ok(), loaded.error().c_str());
    QCOMPARE(loaded->map.width, cells.width());
    QCOMPARE(loaded->map.height, cells.height());

    // After a disconnect the last map can still be saved; a reset forgets it.
    w.disconnect();
    QTRY_VERIFY(!lastOf(snaps)->running);
    const QString after = dir.filePath(QStringLiteral("after.yaml"));
    QMetaObject::invokeMethod(
        worker, [worker, after] { worker->saveMap(after); }, Qt::QueuedConnection);
    QTRY_COMPARE(saved.count(), 2);
    QVERIFY2(saved.at(1).at(1).toBool(), qPrintable(saved.at(1).at(2).toString()));
    QCOMPARE(saved.at(1).at(3).toSize(), cells);
    QMetaObject::invokeMethod(
        worker, [worker] { worker->resetMap(); }, Qt::QueuedConnection);
    QTRY_VERIFY(!lastOf(snaps)->map);
    QVERIFY(lastOf(snaps)->trajectory->empty());
    const QString none = dir.filePath(QStringLiteral("none.yaml"));
    QMetaObject::invokeMethod(
        worker, [worker, none] { worker->saveMap(none); }, Qt::QueuedConnection);
    QTRY_COMPARE(saved.count(), 3);
    QVERIFY(!saved.at(2).at(1).toBool());
    QVERIFY(saved.at(2).at(2).toString().contains(QStringLiteral("no map")));
  }

  void mappingCanBeSwitchedOff() {
    FakeSourceOptions o;
    o.finish_after = 50;
    WorkerOnThread w([o](const SourceSpec&) { return std::make_unique<FakeSource>(o); });
    lidarmap::session::SessionOptions so;
    so.mapping = false;
    w.worker->setSessionOptions(so);  // before the first request reaches the thread
    QSignalSpy snaps(w.worker, &MappingWorker::snapshotReady);
    QSignalSpy stopped(w.worker, &MappingWorker::sourceStopped);
    w.connectTo(SourceSpec{});
    QTRY_COMPARE(stopped.count(), 1);
    QVERIFY(!lastOf(snaps)->mapping);
    QVERIFY(!lastOf(snaps)->map);
    QCOMPARE(lastOf(snaps)->total_scans, uint64_t{50});
  }

  // A newer request makes an older one that was not served yet drop out.
  void staleRequestsAreSkipped() {
    std::atomic<int> made{0};
    WorkerOnThread w([&](const SourceSpec&) {
      ++made;
      return std::make_unique<FakeSource>(FakeSourceOptions{});
    });
    QSignalSpy started(w.worker, &MappingWorker::sourceStarted);
    MappingWorker* worker = w.worker;
    // Hold the worker's thread until all five requests are made, so that it serves them only
    // when the last one is current (otherwise it may serve the first while it still is).
    QSemaphore hold;
    QMetaObject::invokeMethod(worker, [&hold] { hold.acquire(); }, Qt::QueuedConnection);
    for (int i = 0; i < 5; ++i) {
      const uint64_t id = worker->newRequest();
      QMetaObject::invokeMethod(
          worker, [worker, id] { worker->connectToSource(SourceSpec{}, id); },
          Qt::QueuedConnection);
    }
    hold.release();
    QTRY_COMPARE(started.count(), 1);
    QTest::qWait(100);
    QCOMPARE(started.count(), 1);
    QCOMPARE(made.load(), 1);
  }

  // The parser behind the connection bar and --connect. (Engine code; kept here until
  // tests/engine/session exists.)
  void sourceSpecParsing_data() {
    QTest::addColumn<QString>("text");
    QTest::addColumn<bool>("ok");
    QTest::addColumn<bool>("emulator");
    QTest::addColumn<QString>("host");
    QTest::addColumn<int>("port");
    QTest::newRow("builtin") << "built-in emulator" << true << true << "" << 2111;
    QTest::newRow("builtin case/space") << "  Built-in Emulator " << true << true << "" << 2111;
    QTest::newRow("emulator") << "emulator" << true << true << "" << 2111;
    QTest::newRow("empty") << "" << true << true << "" << 2111;
    QTest::newRow("host:port") << "192.168.0.1:2111" << true << false << "192.168.0.1" << 2111;
    QTest::newRow("name:port") << "lms.local:2112" << true << false << "lms.local" << 2112;
    QTest::newRow("host only") << "10.1.2.3" << true << false << "10.1.2.3" << 2111;
    QTest::newRow("ipv6") << "[::1]:2111" << true << false << "::1" << 2111;
    QTest::newRow("ipv6 no port") << "[fe80::1]" << true << false << "fe80::1" << 2111;
    QTest::newRow("bad port") << "10.0.0.1:99999" << false << false << "" << 0;
    QTest::newRow("port 0") << "10.0.0.1:0" << false << false << "" << 0;
    QTest::newRow("port text") << "10.0.0.1:abc" << false << false << "" << 0;
    QTest::newRow("no port after colon") << "10.0.0.1:" << false << false << "" << 0;
    QTest::newRow("no host") << ":2111" << false << false << "" << 0;
    QTest::newRow("bare ipv6") << "::1:2111" << false << false << "" << 0;
    QTest::newRow("space in host") << "my host:2111" << false << false << "" << 0;
  }
  void sourceSpecParsing() {
    QFETCH(QString, text);
    QFETCH(bool, ok);
    QFETCH(bool, emulator);
    QFETCH(QString, host);
    QFETCH(int, port);
    const auto r = lidarmap::session::parseSourceSpec(text.toStdString());
    QCOMPARE(r.ok(), ok);
    if (!ok) {
      QVERIFY(!r.error().empty());
      return;
    }
    QCOMPARE(r->kind == SourceSpec::Kind::kEmulator, emulator);
    if (!emulator) {
      QCOMPARE(QString::fromStdString(r->host), host);
      QCOMPARE(int{r->port}, port);
      // text() reads back to the same spec.
      const auto again = lidarmap::session::parseSourceSpec(r->text());
      QVERIFY(again.ok());
      QCOMPARE(again->host, r->host);
      QCOMPARE(again->port, r->port);
    }
  }
};

QTEST_GUILESS_MAIN(MappingWorkerTest)
#include "mapping_worker_test.moc"
