// The GUI's frame time and scan-to-screen latency while the real main window maps a 50 Hz stream
// into a large map. Run under Xvfb (or a desktop); it prints figures and never fails on times:
//
//   xvfb-run -a -s "-screen 0 1600x1000x24" build/tests/bench/bench_gui [--seconds 60]
//       [--world MAP.yaml|NAME] [--resolution 0.02] [--speed 1] [--screenshot FILE.png]
//
// It simulates `seconds` of a 50 Hz LMS100 (541 beams) exploring the world (by default the Nav2
// warehouse, 30 x 50 m; at 0.02 m the map grows to about 1500 x 2500 cells), writes it as a ROS
// bag and replays that through File > Open Recording at real time. It measures:
//  - the duration of every paintEvent of the map view and the scan view, and of every window
//    frame (the top-level's UpdateRequest: painting every dirty widget and flushing to the
//    display);
//  - the event loop's responsiveness: how late a 10 ms timer fires;
//  - scan-to-screen latency: from the moment the mapping session took a scan from its source
//    (Snapshot::scan_arrival, steady_clock) to the end of the first frame whose scan view painted
//    it;
//  - the accounting: scans in the recording, delivered by the source, received by the session,
//    handed to the mapper, dropped; and, over every snapshot the GUI saw, whether each one's
//    recent_scans reaches back to the previous one's scan (so that no scan is out of the GUI's
//    reach even though it paints at most 30 a second).

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QEvent>
#include <QTemporaryDir>
#include <QTimer>
#include <QWidget>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "io/recording_io.h"
#include "main_window.h"
#include "map_view.h"
#include "scan_view.h"
#include "session/snapshot.h"
#include "sim/robot_path.h"
#include "sim/simulated_scanner.h"
#include "sim/world.h"
#include "theme.h"

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0, Clock::time_point t1) {
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}

struct Series {
  explicit Series(const char* n) : name(n) {}
  const char* name;
  std::vector<double> ms;
  void add(double v) { ms.push_back(v); }
  double pct(double p) const {
    if (ms.empty()) return 0.0;
    std::vector<double> s = ms;
    std::sort(s.begin(), s.end());
    const auto k = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(s.size())));
    return s[std::min(s.size() - 1, k == 0 ? 0 : k - 1)];
  }
  void print() const {
    double sum = 0.0;
    for (double v : ms) sum += v;
    std::printf("%-34s %6zu %8.2f %8.2f %8.2f %8.2f %8.2f\n", name, ms.size(),
                ms.empty() ? 0.0 : sum / static_cast<double>(ms.size()), pct(50), pct(95), pct(99),
                ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end()));
  }
};

// Times paint events of the views and frames of the window by handling them itself (calling the
// widget's own event()) between two clock reads.
class Probe : public QObject {
 public:
  Probe(lidarmap::app::MainWindow& w) : w_(w) {
    w.installEventFilter(this);
    w.mapView()->installEventFilter(this);
    w.scanView()->installEventFilter(this);
  }

  bool eventFilter(QObject* o, QEvent* e) override {
    const bool paint = e->type() == QEvent::Paint;
    const bool frame = e->type() == QEvent::UpdateRequest && o == &w_;
    if ((!paint && !frame) || !measuring) return QObject::eventFilter(o, e);
    if (paint && o == w_.scanView()) noteScanPaint();
    const Clock::time_point t0 = Clock::now();
    const bool handled = o->event(e);
    const Clock::time_point t1 = Clock::now();
    if (frame) {
      frames.add(msSince(t0, t1));
      if (pending_) {  // the scan view painted a new scan in this frame: it is on screen now
        latency.add(msSince(pending_arrival_, t1));
        pending_ = false;
      }
    } else if (o == w_.mapView()) {
      map_paints.add(msSince(t0, t1));
    } else {
      scan_paints.add(msSince(t0, t1));
    }
    (void)handled;
    return true;
  }

  // Every snapshot the window has taken (polled often; a snapshot missed here only makes the
  // contiguity check stricter).
  void observe() {
    const auto s = w_.lastSnapshot();
    if (!s || s == last_) return;
    last_ = s;
    ++snapshots;
    if (measuring && s->scan && s->scan_index != received_index_) {
      received_index_ = s->scan_index;
      received.add(msSince(s->scan_arrival, Clock::now()));
    }
    if (s->scan_index > seen_index_) {
      const uint64_t gap = s->scan_index - seen_index_;
      max_gap = std::max(max_gap, gap);
      // The scans since the last snapshot seen are all in this one's recent_scans.
      if (gap > s->recent_scans->size()) ++non_contiguous;
      if (s->recent_scans->empty() || s->recent_scans->back() != s->scan) ++non_contiguous;
      seen_index_ = s->scan_index;
    }
  }

  bool measuring = false;
  Series frames{"window frame (sync + flush)"};
  Series map_paints{"map view paintEvent"};
  Series scan_paints{"scan view paintEvent"};
  Series latency{"scan arrival -> on screen"};
  Series received{"scan arrival -> GUI has snapshot"};
  uint64_t snapshots = 0, max_gap = 0, non_contiguous = 0, scans_shown = 0;

 private:
  void noteScanPaint() {
    const auto s = w_.lastSnapshot();
    if (!s || !s->scan || s->scan_index == painted_index_) return;
    painted_index_ = s->scan_index;
    ++scans_shown;
    pending_ = true;
    pending_arrival_ = s->scan_arrival;
  }

  lidarmap::app::MainWindow& w_;
  std::shared_ptr<const lidarmap::session::Snapshot> last_;
  uint64_t seen_index_ = 0, painted_index_ = 0, received_index_ = 0;
  bool pending_ = false;
  Clock::time_point pending_arrival_{};
};

const char* arg(int argc, char** argv, const char* name, const char* fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return argv[i + 1];
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0) {
      std::printf(
          "usage: bench_gui [--seconds 60] [--world MAP.yaml|NAME] [--resolution 0.02] "
          "[--speed 1] [--screenshot FILE.png]\n");
      return 0;
    }
  }
  const double seconds = std::atof(arg(argc, argv, "--seconds", "60"));
  const std::string world_spec =
      arg(argc, argv, "--world", LIDARMAP_SHARED_DIR "/data/maps/nav2_warehouse/warehouse.yaml");
  const double resolution = std::atof(arg(argc, argv, "--resolution", "0.02"));
  const double speed = std::atof(arg(argc, argv, "--speed", "1"));
  const QString screenshot = QString::fromLocal8Bit(arg(argc, argv, "--screenshot", ""));
  if (!(seconds > 0) || !(resolution > 0) || !(speed > 0)) {
    std::fprintf(stderr, "bench_gui: --seconds, --resolution and --speed must be positive\n");
    return 2;
  }

  QApplication app(argc, argv);
  lidarmap::app::applyDarkTheme(app);
  QTemporaryDir dir;
  if (!dir.isValid()) {
    std::fprintf(stderr, "bench_gui: no temporary directory\n");
    return 1;
  }

  // The recording: `seconds` at 50 Hz exploring the world.
  const QString bag = dir.filePath(QStringLiteral("bench.bag"));
  std::size_t n = 0;
  {
    const Clock::time_point t0 = Clock::now();
    lidarmap::sim::World world = lidarmap::sim::World::builtin("lab");
    try {
      world = lidarmap::sim::World::fromSpec(world_spec);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_gui: %s\n", e.what());
      return 1;
    }
    lidarmap::sim::RobotPath path =
        lidarmap::sim::RobotPath::explore(world, seconds, 1, 0.5, 0.8, 0.8);
    lidarmap::sim::SimulatedScanner scanner(std::move(world), std::move(path));
    const lidarmap::sim::BeamGeometry g;
    lidarmap::io::Recording rec;
    n = static_cast<std::size_t>(seconds / g.scan_period) + 1;
    for (std::size_t k = 0; k < n; ++k) {
      lidarmap::sim::SimulatedScan s = scanner.scan(k, g);
      lidarmap::io::RecordedScan r;
      r.scan = std::move(s.scan);
      r.scan.stamp += 1.7e9;
      r.truth = s.truth;
      r.odometry = s.odometry;
      rec.scans.push_back(std::move(r));
    }
    if (const auto s = lidarmap::io::writeRosBag(rec, bag.toStdString()); !s) {
      std::fprintf(stderr, "bench_gui: %s\n", s.error().c_str());
      return 1;
    }
    std::printf("simulated %zu scans (%.0f s at 50 Hz) of %s in %.1f s\n", n, seconds,
                world_spec.c_str(), msSince(t0, Clock::now()) / 1000.0);
  }

  lidarmap::app::MainWindowOptions o;
  o.connect_at_start = false;
  o.replay_speed = speed;
  o.session.mappers.setResolution(resolution);
  lidarmap::app::MainWindow w(o);
  w.show();
  Probe probe(w);

  Series lateness{"10 ms timer lateness"};
  QTimer tick;
  tick.setTimerType(Qt::PreciseTimer);
  tick.setInterval(10);
  Clock::time_point last_tick{};
  QObject::connect(&tick, &QTimer::timeout, [&] {
    const Clock::time_point now = Clock::now();
    if (probe.measuring && last_tick != Clock::time_point{})
      lateness.add(std::max(0.0, msSince(last_tick, now) - 10.0));
    last_tick = now;
  });
  QTimer poll;
  poll.setInterval(2);
  QObject::connect(&poll, &QTimer::timeout, [&] { probe.observe(); });

  bool started = false, stopped = false;
  QElapsedTimer replay_clock;
  QObject::connect(&poll, &QTimer::timeout, [&] {
    if (!started && w.sourceOpen()) {
      started = true;
      probe.measuring = true;
      replay_clock.start();
    }
    if (started && !w.sourceOpen()) stopped = true;
    if (stopped || (started && replay_clock.elapsed() >
                                   static_cast<qint64>(1000.0 * (seconds / speed + 60.0))))
      app.quit();
  });
  QTimer::singleShot(500, &w, [&] {
    w.openRecording(bag);
    tick.start();
    poll.start();
  });
  // A watchdog in case the recording never opens.
  QTimer::singleShot(static_cast<int>(1000.0 * (seconds / speed + 180.0)), &app,
                     &QApplication::quit);
  app.exec();
  probe.measuring = false;
  probe.observe();

  const auto s = w.lastSnapshot();
  if (!s) {
    std::fprintf(stderr, "bench_gui: no snapshot arrived\n");
    return 1;
  }
  if (!screenshot.isEmpty()) w.grab().save(screenshot);
  const int map_w = s->map ? s->map->width : 0, map_h = s->map ? s->map->height : 0;
  std::printf(
      "replayed at %gx in %.1f s; map %d x %d cells at %g m (%.2f M cells); window %d x %d\n",
      speed, replay_clock.elapsed() / 1000.0, map_w, map_h, resolution,
      map_w * static_cast<double>(map_h) / 1e6, w.width(), w.height());
  std::printf("%-34s %6s %8s %8s %8s %8s %8s   (ms)\n", "what", "n", "mean", "p50", "p95", "p99",
              "max");
  probe.frames.print();
  probe.map_paints.print();
  probe.scan_paints.print();
  lateness.print();
  probe.received.print();
  probe.latency.print();
  const uint64_t dropped_by_gui =
      s->total_scans - std::min<uint64_t>(s->total_scans, s->mapped_scans);
  std::printf(
      "scans: recording %zu, source delivered %llu, session received %llu, mapped %llu, "
      "dropped (source) %llu, not mapped %llu\n",
      n, static_cast<unsigned long long>(s->source_status.scans),
      static_cast<unsigned long long>(s->total_scans),
      static_cast<unsigned long long>(s->mapped_scans), static_cast<unsigned long long>(s->dropped),
      static_cast<unsigned long long>(dropped_by_gui));
  std::printf(
      "GUI: %llu snapshots seen, %llu scans painted, largest scan gap between snapshots %llu "
      "(recent_scans holds %zu), snapshots out of reach of the previous one %llu\n",
      static_cast<unsigned long long>(probe.snapshots),
      static_cast<unsigned long long>(probe.scans_shown),
      static_cast<unsigned long long>(probe.max_gap), lidarmap::session::kRecentScans,
      static_cast<unsigned long long>(probe.non_contiguous));
  std::printf(
      "RESULT frame_p50_ms=%.2f frame_p95_ms=%.2f frame_p99_ms=%.2f frame_max_ms=%.2f "
      "map_paint_p95_ms=%.2f scan_paint_p95_ms=%.2f timer_late_p95_ms=%.2f "
      "latency_p50_ms=%.1f latency_p95_ms=%.1f latency_max_ms=%.1f scans=%zu mapped=%llu "
      "dropped=%llu map_cells=%dx%d\n",
      probe.frames.pct(50), probe.frames.pct(95), probe.frames.pct(99),
      probe.frames.ms.empty() ? 0.0
                              : *std::max_element(probe.frames.ms.begin(), probe.frames.ms.end()),
      probe.map_paints.pct(95), probe.scan_paints.pct(95), lateness.pct(95), probe.latency.pct(50),
      probe.latency.pct(95),
      probe.latency.ms.empty()
          ? 0.0
          : *std::max_element(probe.latency.ms.begin(), probe.latency.ms.end()),
      n, static_cast<unsigned long long>(s->mapped_scans),
      static_cast<unsigned long long>(n - std::min<uint64_t>(n, s->mapped_scans)), map_w, map_h);
  return 0;
}
