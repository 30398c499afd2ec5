// No scan is dropped by the GUI: a simulated 50 Hz recording replayed at real time through the
// real main window is mapped scan for scan, and the snapshots the window receives (at most 30 a
// second, so not one per scan) account for every scan contiguously, also across a GUI stall.
// Counts only; the times are bench_gui's business.

#include <QApplication>
#include <QElapsedTimer>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>
#include <map>
#include <vector>

#include "io/recording_io.h"
#include "main_window.h"
#include "sim/simulated_scanner.h"
#include "test_support.h"
#include "theme.h"

using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;
using lidarmap::session::Snapshot;

namespace {

std::size_t writeLabBag(const QString& path, double seconds) {
  lidarmap::sim::SimulatedScanner scanner(lidarmap::sim::World::builtin("lab"),
                                          lidarmap::sim::RobotPath::builtinFor("lab"));
  const lidarmap::sim::BeamGeometry g;
  lidarmap::io::Recording rec;
  const auto n = static_cast<uint64_t>(seconds / g.scan_period) + 1;
  for (uint64_t k = 0; k < n; ++k) {
    lidarmap::sim::SimulatedScan s = scanner.scan(k, g);
    lidarmap::io::RecordedScan r;
    r.scan = std::move(s.scan);
    r.scan.stamp += 1.7e9;
    r.odometry = s.odometry;
    rec.scans.push_back(std::move(r));
  }
  return lidarmap::io::writeRosBag(rec, path.toStdString()).ok() ? rec.scans.size() : 0;
}

// Watches every snapshot the window holds and checks that together they reach every scan.
struct Watcher {
  std::shared_ptr<const Snapshot> last;
  std::vector<bool> covered;                                // by 1-based scan number
  std::map<uint64_t, const lidarmap::LaserScan*> previous;  // scan number -> object, last snapshot
  uint64_t snapshots = 0, last_index = 0, out_of_reach = 0, changed_identity = 0, max_gap = 0;

  void observe(const std::shared_ptr<const Snapshot>& s) {
    if (!s || s == last) return;
    last = s;
    ++snapshots;
    if (s->scan_index == 0) return;
    const auto& list = *s->recent_scans;
    if (list.empty() || list.back() != s->scan) {
      ++out_of_reach;
      return;
    }
    const uint64_t first = s->scan_index + 1 - list.size();
    if (s->scan_index > last_index) {
      max_gap = std::max(max_gap, s->scan_index - last_index);
      if (first > last_index + 1) ++out_of_reach;  // scans between the two are in neither
    }
    std::map<uint64_t, const lidarmap::LaserScan*> now;
    for (std::size_t k = 0; k < list.size(); ++k) {
      const uint64_t index = first + k;
      if (covered.size() <= index) covered.resize(index + 1, false);
      covered[index] = true;
      const auto it = previous.find(index);
      if (it != previous.end() && it->second != list[k].get()) ++changed_identity;
      now[index] = list[k].get();
    }
    previous = std::move(now);
    last_index = s->scan_index;
  }
};

}  // namespace

class GuiNoDropTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    lidarmap::app::applyDarkTheme(*qApp);
    QVERIFY(dir_.isValid());
  }

  void everyScanOfARealTimeReplayIsMappedAndAccountedFor() {
    const QString bag = dir_.filePath(QStringLiteral("lab12.bag"));
    const std::size_t n = writeLabBag(bag, 12.0);
    QCOMPARE(n, std::size_t{601});

    MainWindowOptions o;
    o.connect_at_start = false;
    o.replay_speed = 1.0;  // real time: 50 scans a second
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));

    Watcher watch;
    QTimer poll;
    poll.setInterval(1);
    connect(&poll, &QTimer::timeout, &w, [&] { watch.observe(w.lastSnapshot()); });
    poll.start();
    // A GUI stall of 0.6 s (30 scans) in the middle: the worker goes on, the next snapshot the
    // window gets still reaches back over every scan it missed.
    bool stalled = false;
    QTimer::singleShot(5000, &w, [&] {
      QElapsedTimer t;
      t.start();
      while (t.elapsed() < 600) {
      }
      stalled = true;
    });

    QElapsedTimer clock;
    clock.start();
    QVERIFY(w.openRecording(bag));
    QTRY_VERIFY_WITH_TIMEOUT(w.sourceOpen(), 10000);
    QTRY_VERIFY_WITH_TIMEOUT(!w.sourceOpen(), 60000);
    poll.stop();
    watch.observe(w.lastSnapshot());
    QVERIFY(stalled);
    // Real time: the replay took about as long as the recording (not as fast as possible).
    QVERIFY2(clock.elapsed() >= 11000, qPrintable(QString::number(clock.elapsed())));

    const auto s = w.lastSnapshot();
    QVERIFY(s);
    QCOMPARE(s->replay.size, n);
    QCOMPARE(s->source_status.scans, uint64_t{n});  // the source delivered them all
    QCOMPARE(s->total_scans, uint64_t{n});          // the session received them all
    QCOMPARE(s->mapped_scans, uint64_t{n});         // and handed every one to the mapper
    QCOMPARE(s->trajectory->size(), n);
    QCOMPARE(s->dropped, uint64_t{0});
    QCOMPARE(s->scan_index, uint64_t{n});

    // The window's snapshots: fewer than the scans (at most ~30 a second), yet each one reaches
    // back to the one before, the same scan objects throughout, and together every scan.
    QVERIFY2(watch.snapshots < n, qPrintable(QString::number(watch.snapshots)));
    QVERIFY(watch.snapshots > 100);
    QCOMPARE(watch.out_of_reach, uint64_t{0});
    QCOMPARE(watch.changed_identity, uint64_t{0});
    QVERIFY2(watch.max_gap >= 20, qPrintable(QString::number(watch.max_gap)));  // the stall
    QVERIFY(watch.max_gap <= lidarmap::session::kRecentScans);
    std::size_t missing = 0;
    for (std::size_t k = 1; k <= n; ++k)
      missing += (k < watch.covered.size() && watch.covered[k]) ? 0 : 1;
    QCOMPARE(missing, std::size_t{0});
    qInfo("%llu snapshots for %zu scans, largest gap %llu scans",
          static_cast<unsigned long long>(watch.snapshots), n,
          static_cast<unsigned long long>(watch.max_gap));
    QVERIFY(w.grab().save(lidarmap::testing::screenshotPath(QStringLiteral("no_drop_replay.png"))));
  }

 private:
  QTemporaryDir dir_;
};

QTEST_MAIN(GuiNoDropTest)
#include "gui_no_drop_test.moc"
