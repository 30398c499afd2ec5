// The Messages dock and cancellable long operations, in the real main window: a connection to a
// closed port shows an error with what to do; telegrams from the emulator that do not decode
// show a warning while the scans go on; a garbage recording shows an error and the replay
// that was running goes on; a recording cut short opens with a warning; cancelling the opening
// of a recording leaves the source before as it was; map, costmap and point-cloud exports
// cancelled part-way (held after their first chunk is on disk, then the dialog's Cancel) leave
// no file and no temporary file behind.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QFile>
#include <QProgressDialog>
#include <QPushButton>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QToolButton>
#include <QtTest>
#include <condition_variable>
#include <mutex>

#include "export_task.h"
#include "io/map_file.h"
#include "io/recording_io.h"
#include "main_window.h"
#include "message_panel.h"
#include "point_cloud_panel.h"
#include "sensor/lms100_emulator.h"
#include "test_support.h"
#include "testing/sim_recording.h"
#include "theme.h"

using lidarmap::app::ExportTask;
using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;
using lidarmap::app::MessageEntry;
using lidarmap::app::MessagePanel;
using lidarmap::app::MessageSeverity;

namespace {

// Holds the next export on its thread at its first progress report above `after` until
// release(), so that a test can look at the folder part-way and press Cancel. Installed with
// ExportTask's test hook; keep it alive until the export has answered.
class ExportHold {
 public:
  explicit ExportHold(double after) {
    ExportTask::setProgressHook([this, after](const QString&, double fraction) {
      if (fraction <= after) return;
      std::unique_lock<std::mutex> lock(mutex_);
      if (held_once_) return;
      held_once_ = true;
      reached_fraction_ = fraction;
      cv_.notify_all();
      cv_.wait(lock, [this] { return released_; });
    });
  }
  ~ExportHold() {
    release();
    ExportTask::setProgressHook({});
  }
  bool reached() {
    std::lock_guard<std::mutex> lock(mutex_);
    return held_once_;
  }
  double reachedFraction() {
    std::lock_guard<std::mutex> lock(mutex_);
    return reached_fraction_;
  }
  void release() {
    std::lock_guard<std::mutex> lock(mutex_);
    released_ = true;
    cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool held_once_ = false;
  bool released_ = false;
  double reached_fraction_ = 0.0;
};

// A TCP port on 127.0.0.1 that nobody listens on, below Linux's ephemeral range (32768 on): a
// client connecting to a free ephemeral port can be given that same port as its own and connect
// to itself. 0 when none is free.
quint16 closedPort() {
  for (quint16 port = 29111; port < 29311; ++port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) return 0;
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(port);
    const bool free = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    ::close(fd);
    if (free) return port;
  }
  return 0;
}

QStringList filesIn(const QString& dir) {
  return QDir(dir).entryList(QDir::Files | QDir::Hidden | QDir::NoDotAndDotDot, QDir::Name);
}

// The newest entry of `severity` from `source`, or a default entry.
MessageEntry newest(MessagePanel* panel, MessageSeverity severity, const QString& source) {
  for (int i = panel->count() - 1; i >= 0; --i) {
    const MessageEntry e = panel->entry(i);
    if (e.severity == severity && e.source == source) return e;
  }
  return {};
}

}  // namespace

class GuiMessagesTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    lidarmap::app::applyDarkTheme(*qApp);
    QVERIFY(dir_.isValid());
    bag_ = dir_.filePath(QStringLiteral("room.bag"));
    QVERIFY(lidarmap::testing::writeSimulatedBag(bag_.toStdString(), "room", 20.0));
  }

  // The hint table on the engine's own error texts: each names what to do, the YAML one the key.
  void hintsFitTheEnginesErrors() {
    using lidarmap::app::classifyProblem;
    using lidarmap::app::hintFor;
    using lidarmap::app::ProblemKind;
    const QString yaml = dir_.filePath(QStringLiteral("bad.yaml"));
    {
      QFile f(yaml);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(
          "image: bad.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
          "free_thresh: 0.196\nnegate: 0\ncolour: blue\n");
    }
    const auto loaded = lidarmap::io::loadMap(yaml.toStdString());
    QVERIFY(!loaded);
    const QString yaml_error = QString::fromStdString(loaded.error());
    QCOMPARE(int(classifyProblem(QStringLiteral("Import"), yaml_error)),
             int(ProblemKind::kMapYamlInvalid));
    QVERIFY2(hintFor(QStringLiteral("Import"), yaml_error).contains(QStringLiteral("'colour'")),
             qPrintable(hintFor(QStringLiteral("Import"), yaml_error)));
    const auto missing =
        lidarmap::io::openRecording(dir_.filePath(QStringLiteral("no.bag")).toStdString());
    QVERIFY(!missing);
    QCOMPARE(
        int(classifyProblem(QStringLiteral("Recording"), QString::fromStdString(missing.error()))),
        int(ProblemKind::kFileMissing));
    lidarmap::io::OccupancyMap m;
    m.width = m.height = 4;
    m.data.assign(16, 0);
    const auto saved = lidarmap::io::saveMap(m, "/nonexistent-dir/x.yaml");
    QVERIFY(!saved);
    QCOMPARE(int(classifyProblem(QStringLiteral("Export"), QString::fromStdString(saved.error()))),
             int(ProblemKind::kFolderMissing));
    QCOMPARE(
        int(classifyProblem(QStringLiteral("Sensor"),
                            QStringLiteral("no scan for 2034 ms: the scanner stopped answering"))),
        int(ProblemKind::kScannerSilent));
    QCOMPARE(
        int(classifyProblem(QStringLiteral("Sensor"),
                            QStringLiteral("connection to 10.0.0.9:2111 timed out after 2000 ms"))),
        int(ProblemKind::kConnectionTimedOut));
    QCOMPARE(int(classifyProblem(
                 QStringLiteral("Export"),
                 QStringLiteral("cannot write /x/.m.pgm.tmp-1: No space left on device"))),
             int(ProblemKind::kDiskFull));
    QCOMPARE(int(classifyProblem(QStringLiteral("Sensor"), QStringLiteral("all is well"))),
             int(ProblemKind::kUnknown));
    QVERIFY(hintFor(QStringLiteral("Sensor"), QStringLiteral("all is well")).isEmpty());
  }

  void closedPortShowsAnErrorWithWhatToDo() {
    // A port that nobody listens on: bound, then closed again.
    const quint16 port = closedPort();
    QVERIFY(port != 0);
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(!w.messagesDock()->isVisible());  // nothing to say yet
    QVERIFY(w.connectToSource(QStringLiteral("127.0.0.1:%1").arg(port), QString()));
    MessagePanel* panel = w.messagePanel();
    QTRY_VERIFY_WITH_TIMEOUT(
        !newest(panel, MessageSeverity::kError, QStringLiteral("Sensor")).text.isEmpty(), 10000);
    const MessageEntry e = newest(panel, MessageSeverity::kError, QStringLiteral("Sensor"));
    QVERIFY2(e.text.contains(QStringLiteral("refused"), Qt::CaseInsensitive), qPrintable(e.text));
    QVERIFY2(e.text.contains(QString::number(port)), qPrintable(e.text));
    QVERIFY2(
        e.hint.contains(QStringLiteral("2111")) && e.hint.contains(QStringLiteral("192.168.0.1")),
        qPrintable(e.hint));
    // The dock raised itself for the error.
    QTRY_VERIFY(w.messagesDock()->isVisible());
    // The client keeps retrying (with back-off): one entry, not one per attempt.
    QTest::qWait(3000);
    int sensor_errors = 0;
    for (int i = 0; i < panel->count(); ++i)
      sensor_errors += panel->entry(i).source == QStringLiteral("Sensor") &&
                       panel->entry(i).severity == MessageSeverity::kError;
    QCOMPARE(sensor_errors, 1);
    // The same message again is counted on its entry.
    const int before = panel->count();
    QVERIFY(panel->post(MessageSeverity::kWarning, QStringLiteral("Sensor"),
                        QStringLiteral("LMS100: link lost: connection reset by peer")));
    QVERIFY(!panel->post(MessageSeverity::kWarning, QStringLiteral("Sensor"),
                         QStringLiteral("LMS100: link lost: connection reset by peer")));
    QCOMPARE(panel->count(), before + 1);
    QCOMPARE(panel->entry(before).repeats, 2);
    QVERIFY(panel->entry(before).hint.contains(QStringLiteral("reconnects by itself")));
    // A warning shows too, and the text copies with its hint.
    panel->post(MessageSeverity::kWarning, QStringLiteral("Sensor"),
                QStringLiteral("LMS100: 3 telegrams could not be decoded and were skipped"));
    QVERIFY(panel->text(false).contains(QStringLiteral("What to do: ")));
    QTest::qWait(100);
    QVERIFY(
        lidarmap::testing::saveScreenshot(w, QStringLiteral("messages_connection_refused.png")));
    QVERIFY(
        lidarmap::testing::saveScreenshot(*w.messagesDock(), QStringLiteral("messages_dock.png")));
    // Cleared: empty, and the badge goes.
    panel->clear();
    QCOMPARE(panel->count(), 0);
    QVERIFY(!w.messageBadge()->isVisible());
    w.disconnectSource();
    QTRY_VERIFY(!w.sourceOpen());
  }

  // The emulator drops the link once, then stops: the lost link, the reconnection and the
  // refused reconnects each show, with what to do.
  void emulatorDroppingTheLinkIsReported() {
    lidarmap::sensor::EmulatorOptions eo;
    eo.port = 0;
    eo.world = "room";
    eo.faults.drop_link_after_scans = 100;
    lidarmap::sensor::Lms100Emulator emulator(eo);
    const lidarmap::Status up = emulator.start();
    QVERIFY2(up.ok(), up.error().c_str());
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.connectToSource(QStringLiteral("127.0.0.1:%1").arg(emulator.port()), QString()));
    MessagePanel* panel = w.messagePanel();
    QTRY_VERIFY_WITH_TIMEOUT(
        !newest(panel, MessageSeverity::kError, QStringLiteral("Sensor")).text.isEmpty(), 15000);
    const MessageEntry lost = newest(panel, MessageSeverity::kError, QStringLiteral("Sensor"));
    QVERIFY2(lost.text.contains(QStringLiteral("link lost")), qPrintable(lost.text));
    QVERIFY2(lost.hint.contains(QStringLiteral("reconnects by itself")), qPrintable(lost.hint));
    QTRY_VERIFY_WITH_TIMEOUT(newest(panel, MessageSeverity::kInfo, QStringLiteral("Sensor"))
                                 .text.contains(QStringLiteral("connected again")),
                             15000);
    emulator.stop();
    QTRY_VERIFY_WITH_TIMEOUT(newest(panel, MessageSeverity::kError, QStringLiteral("Sensor"))
                                 .text.contains(QStringLiteral("refused"), Qt::CaseInsensitive),
                             15000);
    QTest::qWait(100);
    QVERIFY(lidarmap::testing::saveScreenshot(w, QStringLiteral("messages_link_lost.png")));
    w.disconnectSource();
    QTRY_VERIFY(!w.sourceOpen());
  }

  // Every 5th scan telegram is well framed but does not decode or validate (the emulator's five
  // kinds in turn), over real TCP: a warning names the count and the reason with what to do, the
  // link stays up, the good scans keep arriving and the spoiled ones are not counted as dropped.
  void undecodableTelegramsAreReportedWhileScansGoOn() {
    lidarmap::sensor::EmulatorOptions eo;
    eo.port = 0;
    eo.world = "room";
    eo.faults.malformed_scan_every = 5;  // at 50 Hz: 10 a second
    lidarmap::sensor::Lms100Emulator emulator(eo);
    const lidarmap::Status up = emulator.start();
    QVERIFY2(up.ok(), up.error().c_str());
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.connectToSource(QStringLiteral("127.0.0.1:%1").arg(emulator.port()), QString()));
    MessagePanel* panel = w.messagePanel();
    QTRY_VERIFY_WITH_TIMEOUT(
        !newest(panel, MessageSeverity::kWarning, QStringLiteral("Sensor")).text.isEmpty(), 15000);
    const MessageEntry warning = newest(panel, MessageSeverity::kWarning, QStringLiteral("Sensor"));
    QVERIFY2(warning.text.contains(QStringLiteral(" could not be decoded and w")) &&
                 (warning.text.contains(
                      QStringLiteral(": 1 telegram could not be decoded and was skipped")) ||
                  warning.text.contains(
                      QStringLiteral(" telegrams could not be decoded and were skipped"))),
             qPrintable(warning.text));
    QVERIFY2(warning.text.contains(QStringLiteral("since connecting")), qPrintable(warning.text));
    QVERIFY2(warning.text.contains(QStringLiteral("rejected scan telegram: ")),
             qPrintable(warning.text));
    QVERIFY2(warning.hint.contains(QStringLiteral("did not decode were skipped")),
             qPrintable(warning.hint));
    QVERIFY2(w.messagesDock()->isVisible() || w.messageBadge()->isVisible(),
             "the warning is neither shown nor counted in the badge");
    // Scans keep arriving after it, through the same connection.
    QVERIFY(w.lastSnapshot());
    const uint64_t scans_then = w.lastSnapshot()->source_status.scans;
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->source_status.scans >= scans_then + 50, 10000);
    const lidarmap::session::SourceStatus st = w.lastSnapshot()->source_status;
    QVERIFY2(st.connected && st.state == "streaming", st.state.c_str());
    QVERIFY2(st.rejected >= 2, qPrintable(QString::number(st.rejected)));
    // About one in five telegrams was spoiled; none of them shows up again as dropped.
    QCOMPARE(st.dropped, uint64_t{0});
    QVERIFY2(st.rejected * 4 <= st.scans + 4 && st.rejected * 4 + 8 >= st.scans,
             qPrintable(QStringLiteral("%1 rejected, %2 scans").arg(st.rejected).arg(st.scans)));
    QCOMPARE(emulator.stats().connections, uint64_t{1});
    QVERIFY(newest(panel, MessageSeverity::kError, QStringLiteral("Sensor")).text.isEmpty());
    w.messagesDock()->show();
    QTest::qWait(300);
    QVERIFY(
        lidarmap::testing::saveScreenshot(w, QStringLiteral("messages_undecodable_telegrams.png")));
    QVERIFY(lidarmap::testing::saveScreenshot(*w.messagesDock(),
                                              QStringLiteral("messages_undecodable_dock.png")));
    w.disconnectSource();
    QTRY_VERIFY(!w.sourceOpen());
  }

  void hiddenDockCountsInTheBadge() {
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // A bad source text: an error, the dock shows; closed again, a warning shows in the badge.
    QVERIFY(!w.connectToSource(QStringLiteral("scanner:port"), QString()));
    QTRY_VERIFY(w.messagesDock()->isVisible());
    QVERIFY(w.messagePanel()->entry(0).hint.contains(QStringLiteral("HOST:PORT")));
    w.messagesDock()->hide();
    w.messagePanel()->post(
        MessageSeverity::kWarning, QStringLiteral("Recording"),
        QStringLiteral("x.bag is cut short: the 10 scans up to 0.2 s are loaded."));
    QTRY_VERIFY(w.messageBadge()->isVisible());
    QVERIFY2(w.messageBadge()->text().contains(QStringLiteral("1 warning")),
             qPrintable(w.messageBadge()->text()));
    QTest::qWait(50);
    QVERIFY(
        lidarmap::testing::saveScreenshot(*w.statusBar(), QStringLiteral("messages_badge.png")));
    QTest::mouseClick(w.messageBadge(), Qt::LeftButton);
    QTRY_VERIFY(w.messagesDock()->isVisible());
    QTRY_VERIFY(!w.messageBadge()->isVisible());
  }

  // A map that loads with a warning (free_thresh 0.25 reads map_saver's unknown grey as free):
  // it is imported all the same, and the warning is listed with what to do; a clean one is not.
  void importWarningsAreListed() {
    const QString pgm = dir_.filePath(QStringLiteral("grey.pgm"));
    {
      QFile f(pgm);
      QVERIFY(f.open(QIODevice::WriteOnly));
      QByteArray px(20 * 10, char(205));
      for (int i = 0; i < 20; ++i) px[i] = char(0);      // a wall along the first row
      for (int i = 40; i < 200; ++i) px[i] = char(254);  // free below
      f.write("P5\n20 10\n255\n");
      f.write(px);
    }
    auto writeYaml = [&](const QString& name, double free_thresh) {
      const QString path = dir_.filePath(name);
      QFile y(path);
      if (!y.open(QIODevice::WriteOnly)) return QString();
      y.write(QStringLiteral("image: grey.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
                             "negate: 0\noccupied_thresh: 0.65\nfree_thresh: %1\n")
                  .arg(free_thresh)
                  .toUtf8());
      return path;
    };
    const QString trap = writeYaml(QStringLiteral("trap.yaml"), 0.25);
    const QString clean = writeYaml(QStringLiteral("clean.yaml"), 0.196);
    QVERIFY(!trap.isEmpty() && !clean.isEmpty());
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QSignalSpy imported(&w, &MainWindow::staticMapImported);
    w.importStaticMap(clean);
    QTRY_COMPARE_WITH_TIMEOUT(imported.count(), 1, 10000);
    QVERIFY(imported.last().at(1).toBool());
    QCOMPARE(w.messagePanel()->count(), 0);
    w.importStaticMap(trap);
    QTRY_COMPARE_WITH_TIMEOUT(imported.count(), 2, 10000);
    QVERIFY(imported.last().at(1).toBool());  // imported all the same
    const MessageEntry e =
        newest(w.messagePanel(), MessageSeverity::kWarning, QStringLiteral("Import"));
    QVERIFY2(e.text.contains(QStringLiteral("free_thresh 0.25")), qPrintable(e.text));
    QVERIFY2(e.hint.contains(QStringLiteral("0.196")), qPrintable(e.hint));
    QTRY_VERIFY(w.messageBadge()->isVisible() || w.messagesDock()->isVisible());
  }

  void badRecordingsKeepTheReplayGoing() {
    // Garbage named like a bag, and a bag cut to 60 % of its length.
    const QString garbage = dir_.filePath(QStringLiteral("garbage.bag"));
    {
      QFile f(garbage);
      QVERIFY(f.open(QIODevice::WriteOnly));
      QByteArray junk;
      for (int i = 0; i < 200000; ++i) junk.append(static_cast<char>((i * 7919 + 13) % 251));
      f.write(junk);
    }
    const QString cut = dir_.filePath(QStringLiteral("cut.bag"));
    QVERIFY(QFile::copy(bag_, cut));
    {
      QFile f(cut);
      QVERIFY(f.resize(f.size() * 6 / 10));
    }
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setReplaySpeed(1.0);
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(w.sourceOpen() && w.lastSnapshot() && w.lastSnapshot()->map &&
                                 w.lastSnapshot()->total_scans > 20,
                             15000);
    const QString title = w.windowTitle();
    const std::shared_ptr<const lidarmap::session::Snapshot> before = w.lastSnapshot();

    QVERIFY(w.openRecording(garbage));
    MessagePanel* panel = w.messagePanel();
    QTRY_VERIFY_WITH_TIMEOUT(newest(panel, MessageSeverity::kError, QStringLiteral("Recording"))
                                 .text.contains(QStringLiteral("garbage.bag")),
                             15000);
    const MessageEntry e = newest(panel, MessageSeverity::kError, QStringLiteral("Recording"));
    QVERIFY2(!e.hint.isEmpty(), qPrintable(e.text));
    QVERIFY2(e.text.contains(QStringLiteral("goes on")), qPrintable(e.text));
    // The replay that was running goes on with its map: same source, more scans, the same map
    // growing (not a new one).
    QVERIFY(w.sourceOpen());
    QCOMPARE(w.windowTitle(), title);
    // The connection bar names what goes on again, not the file that failed.
    auto* source_box = w.findChild<QComboBox*>(QStringLiteral("sourceBox"));
    QVERIFY(source_box);
    QVERIFY2(source_box->currentText().endsWith(QStringLiteral("room.bag")),
             qPrintable(source_box->currentText()));
    const uint64_t scans = w.lastSnapshot()->total_scans;
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->total_scans > scans + 10, 10000);
    QVERIFY(w.lastSnapshot()->map);
    QCOMPARE(w.lastSnapshot()->source, before->source);
    QVERIFY(w.lastSnapshot()->map->known_cells >= before->map->known_cells);
    QVERIFY(w.stateText() != QStringLiteral("error"));
    QVERIFY(lidarmap::testing::saveScreenshot(w, QStringLiteral("messages_garbage_recording.png")));

    // Cut short: it opens, with a warning saying how much was loaded.
    QVERIFY(w.openRecording(cut));
    QTRY_VERIFY_WITH_TIMEOUT(newest(panel, MessageSeverity::kWarning, QStringLiteral("Recording"))
                                 .text.contains(QStringLiteral("cut short")),
                             15000);
    const MessageEntry warning =
        newest(panel, MessageSeverity::kWarning, QStringLiteral("Recording"));
    QVERIFY2(warning.text.contains(QStringLiteral("scans up to")) &&
                 warning.text.contains(QStringLiteral("are loaded")),
             qPrintable(warning.text));
    QVERIFY2(warning.hint.contains(QStringLiteral("cut short")), qPrintable(warning.hint));
    QTRY_VERIFY(w.sourceOpen());
    QTRY_VERIFY(w.windowTitle().contains(QStringLiteral("cut.bag")));
    w.disconnectSource();
    QTRY_VERIFY(!w.sourceOpen());
  }

  void cancellingAnOpeningLeavesTheSourceBefore() {
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setReplaySpeed(1.0);
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(
        w.sourceOpen() && w.lastSnapshot() && w.lastSnapshot()->total_scans > 10, 15000);
    const QString title = w.windowTitle();
    const QString other = dir_.filePath(QStringLiteral("other.bag"));
    QVERIFY(QFile::copy(bag_, other) || QFile::exists(other));
    QVERIFY(w.openRecording(other));
    w.cancelOpen();  // whether the reading has begun or not, it must not take over
    QTRY_VERIFY(!newest(w.messagePanel(), MessageSeverity::kInfo, QStringLiteral("Recording"))
                     .text.isEmpty());
    QVERIFY(newest(w.messagePanel(), MessageSeverity::kInfo, QStringLiteral("Recording"))
                .text.contains(QStringLiteral("cancelled")));
    const uint64_t scans = w.lastSnapshot()->total_scans;
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->total_scans > scans + 10, 10000);
    QTest::qWait(500);  // a reading that finished anyway would have taken over by now
    QCOMPARE(w.windowTitle(), title);
    QVERIFY(w.sourceOpen());
    w.disconnectSource();
    QTRY_VERIFY(!w.sourceOpen());
  }

  // Cancelled part-way: the reading is held at its first progress report past 0 until the
  // toolbar's Cancel was pressed; the replay that was running goes on as it was.
  void openingCancelledPartWayLeavesTheSourceBefore() {
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setReplaySpeed(1.0);
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(
        w.sourceOpen() && w.lastSnapshot() && w.lastSnapshot()->total_scans > 10, 15000);
    const QString title = w.windowTitle();
    std::mutex m;
    std::condition_variable cv;
    bool reached = false, released = false;
    double held_at = 0.0;
    lidarmap::app::MappingWorker::setOpenProgressHook([&](double fraction) {
      if (fraction <= 0.0) return;
      std::unique_lock<std::mutex> lock(m);
      if (reached) return;
      reached = true;
      held_at = fraction;
      cv.notify_all();
      cv.wait(lock, [&] { return released; });
    });
    const auto release = [&] {
      std::lock_guard<std::mutex> lock(m);
      released = true;
      cv.notify_all();
    };
    QVERIFY(w.openRecording(dir_.filePath(QStringLiteral("room.bag"))));
    QTRY_VERIFY_WITH_TIMEOUT(
        [&] {
          std::lock_guard<std::mutex> lock(m);
          return reached;
        }(),
        10000);
    QVERIFY(held_at > 0.0 && held_at < 1.0);
    auto* cancel = w.findChild<QAction*>(QStringLiteral("cancelOpenAction"));
    QVERIFY(cancel);
    QTRY_VERIFY(cancel->isVisible());  // next to the reading progress
    QVERIFY(lidarmap::testing::saveScreenshot(w, QStringLiteral("messages_open_progress.png")));
    cancel->trigger();
    release();
    QVERIFY(!cancel->isVisible());
    const MessageEntry info =
        newest(w.messagePanel(), MessageSeverity::kInfo, QStringLiteral("Recording"));
    QVERIFY2(info.text.contains(QStringLiteral("cancelled")), qPrintable(info.text));
    const uint64_t scans = w.lastSnapshot()->total_scans;
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot()->total_scans > scans + 10, 10000);
    QTest::qWait(300);  // the reading, if it went on, would have taken over by now
    QCOMPARE(w.windowTitle(), title);
    QVERIFY(w.sourceOpen());
    QVERIFY(w.lastSnapshot()->total_scans > scans);  // the same replay, not one from scan 1
    lidarmap::app::MappingWorker::setOpenProgressHook({});
    w.disconnectSource();
    QTRY_VERIFY(!w.sourceOpen());
  }

  void exportsCancelledPartWayLeaveNothing() {
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setReplaySpeed(0.0);
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(
        w.lastSnapshot() && w.lastSnapshot()->source_status.finished && !w.sourceOpen(), 30000);
    QVERIFY(w.lastSnapshot()->cloud && w.lastSnapshot()->cloud->size() > 1000);
    QVERIFY(w.lastSnapshot()->costmap);
    QSignalSpy exported(&w, &MainWindow::exportFinished);
    const QString cut_dir = dir_.filePath(QStringLiteral("cancelled"));
    QVERIFY(QDir().mkpath(cut_dir));

    struct Case {
      const char* what;
      std::function<void()> start;
      const char* folder;  // where the files would go
    };
    const QString costmap_dir = dir_.filePath(QStringLiteral("cancelled/costmap"));
    const std::vector<Case> cases = {
        {"map",
         [&] {
           w.exportMapTo(cut_dir + QStringLiteral("/map.yaml"), lidarmap::io::MapMode::kTrinary);
         },
         "cancelled"},
        {"costmap layers", [&] { w.exportCostmapTo(costmap_dir); }, "cancelled/costmap"},
        {"point cloud",
         [&] { w.pointCloudPanel()->exportPcdTo(cut_dir + QStringLiteral("/cloud.pcd")); },
         "cancelled"},
    };
    for (const Case& c : cases) {
      const QString folder = dir_.filePath(QLatin1String(c.folder));
      exported.clear();
      // Hold the export once it has written its first chunk (past the encoding share).
      ExportHold hold(0.4);
      c.start();
      QTRY_VERIFY_WITH_TIMEOUT(hold.reached(), 10000);
      // Part-way: a temporary file is on disk, nothing under a final name.
      const QStringList part = filesIn(folder);
      QVERIFY2(!part.isEmpty(), c.what);
      for (const QString& f : part)
        QVERIFY2(f.startsWith(QLatin1Char('.')) && f.contains(QStringLiteral(".tmp-")),
                 qPrintable(f));
      auto* dialog = w.findChild<QProgressDialog*>(QStringLiteral("exportProgress"));
      QVERIFY(dialog);
      QTRY_VERIFY_WITH_TIMEOUT(dialog->isVisible(), 3000);  // after half a second
      if (QLatin1String(c.what) == QLatin1String("map"))
        QVERIFY(lidarmap::testing::saveScreenshot(*dialog,
                                                  QStringLiteral("messages_export_progress.png")));
      QPushButton* cancel = dialog->findChild<QPushButton*>();
      QVERIFY(cancel);
      QTest::mouseClick(cancel, Qt::LeftButton);
      hold.release();
      QTRY_COMPARE_WITH_TIMEOUT(exported.count(), 1, 10000);
      QVERIFY(!exported.first().at(2).toBool());
      QVERIFY2(exported.first().at(3).toString().contains(QStringLiteral("cancelled")),
               qPrintable(exported.first().at(3).toString()));
      // Nothing at all in the folder: no file, no temporary file.
      QVERIFY2(filesIn(folder).isEmpty(), qPrintable(filesIn(folder).join(QLatin1Char(' '))));
      const MessageEntry info =
          newest(w.messagePanel(), MessageSeverity::kInfo, QStringLiteral("Export"));
      QVERIFY2(info.text.contains(QLatin1String(c.what)), qPrintable(info.text));
      QTRY_VERIFY(!w.findChild<QProgressDialog*>(QStringLiteral("exportProgress")));
    }
    // The app is as before: an export without cancelling still works.
    exported.clear();
    w.exportMapTo(cut_dir + QStringLiteral("/map.yaml"), lidarmap::io::MapMode::kTrinary);
    QTRY_COMPARE_WITH_TIMEOUT(exported.count(), 1, 10000);
    QVERIFY2(exported.first().at(2).toBool(), qPrintable(exported.first().at(3).toString()));
    QCOMPARE(filesIn(cut_dir),
             (QStringList{QStringLiteral("map.pgm"), QStringLiteral("map.yaml")}));
    w.messagesDock()->show();
    QTest::qWait(100);
    QVERIFY(lidarmap::testing::saveScreenshot(w, QStringLiteral("messages_after_cancels.png")));
  }

 private:
  QTemporaryDir dir_;
  QString bag_;
};

QTEST_MAIN(GuiMessagesTest)
#include "gui_messages_test.moc"
