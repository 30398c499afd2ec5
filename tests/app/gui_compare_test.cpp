// Tools > Compare Mappers from the real main window: a simulated lab recording (ground truth and
// odometry) is opened in the window, then compared with Hector against laser odometry. Both maps
// must show with their trajectories, the difference chart must hold a point per scan, and the
// ground-truth errors in the table must be the engine's figures (session::compareMappers run
// here on the same file), for each kind of relation (consecutive, random, revisit) and all of
// them. Also: the revisits of a run that comes back, Cancel stops a run, an unreadable recording
// is a clear error, and a recording without ground truth says so.

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QFile>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtTest>
#include <cmath>

#include "compare_window.h"
#include "io/recording_io.h"
#include "main_window.h"
#include "map_view.h"
#include "session/compare_run.h"
#include "sim/simulated_scanner.h"
#include "test_support.h"
#include "testing/sim_recording.h"
#include "theme.h"

using lidarmap::app::CompareWindow;
using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;
using lidarmap::session::ComparedMapper;

namespace {

bool writeLabBag(const QString& path, double seconds, bool truth = true) {
  lidarmap::testing::SimRecordingOptions o;
  o.truth = truth;
  return lidarmap::testing::writeSimulatedBag(path.toStdString(), "lab", seconds, o);
}

constexpr double kSeconds = 20.0;  // 1001 scans at 50 Hz

// `seconds` of the simulated lab tour as a ROS bag, with ground truth unless `truth` is false.

// The table's text in row `name`, column `col`; empty when there is no such row.
QString figure(QTableWidget* t, const QString& name, int col) {
  for (int r = 0; r < t->rowCount(); ++r) {
    if (t->verticalHeaderItem(r) && t->verticalHeaderItem(r)->text() == name) {
      return t->item(r, col) ? t->item(r, col)->text() : QString();
    }
  }
  return {};
}

// The leading number of a table text ("12.3 ± 4.5 mm" -> 12.3).
double leadingNumber(const QString& s) { return s.section(QLatin1Char(' '), 0, 0).toDouble(); }

// The relation table's text for a kind (0..2: RelationKind, 3: all), a side and a column (2 mean
// trans. mm, 3 max trans. mm, 4 mean rot. deg, 5 matched).
QString relationFigure(CompareWindow* c, std::size_t kind, int side, int col) {
  const QTableWidgetItem* it =
      c->relationTable()->item(CompareWindow::relationRow(static_cast<int>(kind), side), col);
  return it ? it->text() : QString();
}

// The window's relation table shows the engine's figures of `e` for `kind` and `side`.
void checkRelationRow(CompareWindow* c, std::size_t kind, int side,
                      const lidarmap::slam::RelationError& e) {
  QCOMPARE(relationFigure(c, kind, side, 5), QStringLiteral("%1 / %2").arg(e.matched).arg(e.total));
  const double mean_mm = relationFigure(c, kind, side, 2).toDouble();
  QVERIFY2(std::abs(mean_mm - e.trans_mean * 1000.0) <= 0.05 + 1e-9,
           qPrintable(relationFigure(c, kind, side, 2)));
  QVERIFY(std::abs(relationFigure(c, kind, side, 3).toDouble() - e.trans_max * 1000.0) <=
          0.05 + 1e-9);
  QVERIFY(std::abs(relationFigure(c, kind, side, 4).toDouble() - e.rot_mean) <= 0.0005 + 1e-9);
}

CompareWindow* openCompareWindow(MainWindow& w) {
  auto* action = w.findChild<QAction*>(QStringLiteral("compareMappersAction"));
  if (!action) return nullptr;
  action->trigger();
  return w.findChild<CompareWindow*>();
}

}  // namespace

class GuiCompareTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    lidarmap::app::applyDarkTheme(*qApp);
    QVERIFY(dir_.isValid());
    bag_ = dir_.filePath(QStringLiteral("lab.bag"));
    QVERIFY(writeLabBag(bag_, kSeconds));
  }

  void hectorAgainstLaserOdometryOnTheOpenRecording() {
    MainWindowOptions o;
    o.connect_at_start = false;
    o.replay_speed = 0.0;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->source_status.finished, 30000);

    CompareWindow* c = openCompareWindow(w);
    QVERIFY(c);
    QVERIFY(QTest::qWaitForWindowExposed(c));
    QCOMPARE(c->recordingPath(), bag_);  // the recording open in the main window
    c->setConfiguration(0, ComparedMapper::kHector);
    c->setConfiguration(1, ComparedMapper::kOdometry);
    QSignalSpy done(c, &CompareWindow::finished);
    auto* run = c->findChild<QPushButton*>(QStringLiteral("compareRun"));
    QVERIFY(run && run->isEnabled());
    QTest::mouseClick(run, Qt::LeftButton);
    QVERIFY(c->running());
    QVERIFY(!run->isEnabled());
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 90000);
    QCOMPARE(done.at(0).at(0).toBool(), true);
    QVERIFY2(c->errorText().isEmpty(), qPrintable(c->errorText()));
    const lidarmap::session::CompareResult* r = c->result();
    QVERIFY(r);
    QVERIFY(!r->cancelled);
    QCOMPARE(r->recording_scans, std::size_t(1001));
    QCOMPARE(c->progressBar(0)->value(), 1001);
    QCOMPARE(c->progressBar(1)->value(), 1001);

    // Both maps show, with the trajectory of every scan.
    for (int i = 0; i < 2; ++i) {
      lidarmap::widgets::MapView* v = c->mapView(i);
      QVERIFY(v->map());
      QVERIFY(v->map()->known_cells > 5000);
      QVERIFY(v->map()->occupied_cells > 500);
      QVERIFY(v->trajectory());
      QCOMPARE(v->trajectory()->size(), std::size_t(1001));
      QVERIFY(v->hasPose());
    }
    QVERIFY(c->mapView(0)->map() != c->mapView(1)->map());

    // The difference chart: a point per scan, not all zero, the last at the recording's end.
    QCOMPARE(c->translationSeries()->count(), 1001);
    QCOMPARE(c->rotationSeries()->count(), 1001);
    double max_mm = 0;
    for (const QPointF& p : c->translationSeries()->pointsVector())
      max_mm = std::max(max_mm, p.y());
    QVERIFY(max_mm > 1.0);
    QCOMPARE(max_mm, r->max_translation_difference * 1000.0);
    QVERIFY(std::abs(c->translationSeries()->at(1000).x() - kSeconds) < 1e-6);

    // The engine on the same file gives the same figures; the table shows them.
    lidarmap::session::CompareOptions eo;
    eo.configs[0].kind = ComparedMapper::kHector;
    eo.configs[1].kind = ComparedMapper::kOdometry;
    auto rec = lidarmap::io::openRecording(bag_.toStdString());
    QVERIFY(rec);
    auto engine = lidarmap::session::compareMappers(*rec, eo);
    QVERIFY(engine);
    QVERIFY(engine->has_ground_truth);
    using lidarmap::slam::RelationKind;
    // 20 s: 20 consecutive relations, 20 random pairs, no revisit (nothing 30 s apart).
    QCOMPARE(lidarmap::slam::relationsOfKind(engine->relations, RelationKind::kConsecutive).size(),
             std::size_t(20));
    QCOMPARE(engine->relations.size(), std::size_t(40));
    QTableWidget* t = c->figuresTable();
    for (int i = 0; i < 2; ++i) {
      const auto& e = *engine->runs[static_cast<std::size_t>(i)].error;
      const auto& g = *r->runs[static_cast<std::size_t>(i)].error;
      QCOMPARE(g.all.matched, e.all.matched);
      QCOMPARE(g.all.trans_mean, e.all.trans_mean);
      QCOMPARE(g.of(RelationKind::kRevisit).total, std::size_t(0));
      for (std::size_t k = 0; k < 2; ++k) {
        QCOMPARE(g.by_kind[k].trans_mean, e.by_kind[k].trans_mean);
        QCOMPARE(g.by_kind[k].rot_max, e.by_kind[k].rot_max);
        checkRelationRow(c, k, i, e.by_kind[k]);
      }
      checkRelationRow(c, 3, i, e.all);
      QCOMPARE(relationFigure(c, 0, i, 5), QStringLiteral("20 / 20"));
      QCOMPARE(relationFigure(c, 3, i, 5), QStringLiteral("40 / 40"));
      QCOMPARE(relationFigure(c, 2, i, 2), QStringLiteral("none: no place revisited"));
      QVERIFY(leadingNumber(figure(t, QStringLiteral("Scans per second"), i)) > 0);
      QVERIFY(figure(t, QStringLiteral("Map size"), i).contains(QStringLiteral("cells")));
      qInfo(
          "%s: %zu scans, %.0f scans/s, relation error %.1f mm / %.3f deg (max %.1f mm / %.3f deg)",
          r->runs[static_cast<std::size_t>(i)].label.c_str(),
          r->runs[static_cast<std::size_t>(i)].scans,
          r->runs[static_cast<std::size_t>(i)].scans_per_second,
          g.of(RelationKind::kConsecutive).trans_mean * 1000,
          g.of(RelationKind::kConsecutive).rot_mean,
          g.of(RelationKind::kConsecutive).trans_max * 1000,
          g.of(RelationKind::kConsecutive).rot_max);
    }
    QCOMPARE(r->max_translation_difference, engine->max_translation_difference);
    // The error chart: a point per consecutive relation and side, each the engine's error.
    for (int i = 0; i < 2; ++i) {
      const auto& e =
          engine->runs[static_cast<std::size_t>(i)].error->of(RelationKind::kConsecutive);
      QtCharts::QLineSeries* s = c->errorSeries(i);
      QCOMPARE(s->count(), 20);
      for (int k = 0; k < 20; ++k) {
        QCOMPARE(s->at(k).y(), e.samples[static_cast<std::size_t>(k)].trans * 1000.0);
      }
    }
    qInfo("difference A-B: mean %.1f mm, max %.1f mm", r->mean_translation_difference * 1000,
          r->max_translation_difference * 1000);
    QVERIFY(c->statusText().contains(QStringLiteral("ground truth")));
    QVERIFY2(c->statusText().contains(QStringLiteral("revisit none")), qPrintable(c->statusText()));

    QTest::qWait(300);
    QVERIFY(c->grab().save(
        lidarmap::testing::screenshotPath(QStringLiteral("compare_hector_vs_odometry.png"))));

    // Save Results: the files slam_score.py reads, as the engine writes them.
    auto* save = c->findChild<QPushButton*>(QStringLiteral("compareSave"));
    QVERIFY(save && save->isEnabled());
    const QString out = dir_.filePath(QStringLiteral("compare-out"));
    QVERIFY2(c->saveResultsTo(out), qPrintable(c->errorText()));
    for (const auto& [name, lines] :
         std::vector<std::pair<const char*, int>>{{"trajectory_a.txt", 1001},
                                                  {"trajectory_b.txt", 1001},
                                                  {"relations.txt", 40},
                                                  {"relations.consecutive.txt", 20},
                                                  {"relations.random.txt", 20},
                                                  {"relations.revisit.txt", 0},
                                                  {"difference.txt", 1001}}) {
      QFile f(QDir(out).filePath(QString::fromLatin1(name)));
      QVERIFY2(f.open(QIODevice::ReadOnly), name);
      QCOMPARE(static_cast<int>(f.readAll().count('\n')), lines);
    }
    QVERIFY(c->statusText().startsWith(QStringLiteral("Saved")));
  }

  // 60 s of the lab tour come back to the south lane (first passed at ~15 s) after ~55 s: the
  // revisit rows show the engine's figures, and the status says how many and where.
  void revisitsOfARunThatComesBack() {
    const QString bag = dir_.filePath(QStringLiteral("lab60.bag"));
    QVERIFY(writeLabBag(bag, 60.0));
    CompareWindow c;
    c.show();
    QVERIFY(QTest::qWaitForWindowExposed(&c));
    c.setRecordingPath(bag);
    c.setConfiguration(0, ComparedMapper::kHector);
    c.setConfiguration(1, ComparedMapper::kOdometry);
    QSignalSpy done(&c, &CompareWindow::finished);
    QVERIFY(c.run());
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 90000);
    QVERIFY(c.result());
    lidarmap::session::CompareOptions eo;
    eo.configs[0].kind = ComparedMapper::kHector;
    eo.configs[1].kind = ComparedMapper::kOdometry;
    auto rec = lidarmap::io::openRecording(bag.toStdString());
    QVERIFY(rec);
    auto engine = lidarmap::session::compareMappers(*rec, eo);
    QVERIFY(engine);
    using lidarmap::slam::RelationKind;
    const std::size_t revisits =
        lidarmap::slam::relationsOfKind(engine->relations, RelationKind::kRevisit).size();
    QVERIFY(revisits > 0);
    QVERIFY(revisits <= 60);
    for (int i = 0; i < 2; ++i) {
      const auto& e = *engine->runs[static_cast<std::size_t>(i)].error;
      for (std::size_t k = 0; k < 3; ++k) checkRelationRow(&c, k, i, e.by_kind[k]);
      checkRelationRow(&c, 3, i, e.all);
    }
    // Laser odometry drifts: it misses the revisited places by more than over 1 s.
    const auto& odo = *engine->runs[1].error;
    QVERIFY(odo.of(RelationKind::kRevisit).trans_mean >
            odo.of(RelationKind::kConsecutive).trans_mean);
    const QString places =
        QStringLiteral("revisit %1 (at %2 places)").arg(revisits).arg(engine->revisit_stats.places);
    QVERIFY2(c.statusText().contains(places), qPrintable(c.statusText()));
    QTest::qWait(300);
    QVERIFY(c.grab().save(
        lidarmap::testing::screenshotPath(QStringLiteral("compare_relations_60s.png"))));
  }

  void cancelStopsARun() {
    CompareWindow c;
    c.show();
    QVERIFY(QTest::qWaitForWindowExposed(&c));
    c.setRecordingPath(bag_);
    c.setConfiguration(0, ComparedMapper::kRbpf);  // slow enough to be caught under way
    c.setConfiguration(1, ComparedMapper::kHector);
    QSignalSpy done(&c, &CompareWindow::finished);
    QVERIFY(c.run());
    QTRY_VERIFY_WITH_TIMEOUT(c.progressBar(0)->maximum() > 0 && c.progressBar(0)->value() > 0,
                             30000);
    auto* cancel = c.findChild<QPushButton*>(QStringLiteral("compareCancel"));
    QVERIFY(cancel && cancel->isEnabled());
    QTest::mouseClick(cancel, Qt::LeftButton);
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 30000);
    QVERIFY(c.result());
    QVERIFY(c.result()->cancelled);
    QVERIFY(c.result()->runs[0].scans < 1001);
    QVERIFY(c.statusText().startsWith(QStringLiteral("Cancelled")));
    QVERIFY(c.findChild<QPushButton*>(QStringLiteral("compareRun"))->isEnabled());
  }

  void anUnreadableRecordingIsAClearError() {
    CompareWindow c;
    c.show();
    QVERIFY(QTest::qWaitForWindowExposed(&c));
    const QString missing = dir_.filePath(QStringLiteral("no-such.bag"));
    c.setRecordingPath(missing);
    QSignalSpy done(&c, &CompareWindow::finished);
    QVERIFY(c.run());
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 10000);
    QCOMPARE(done.at(0).at(0).toBool(), false);
    QVERIFY(!c.result());
    QVERIFY2(c.errorText().contains(QStringLiteral("no-such.bag")), qPrintable(c.errorText()));
    QCOMPARE(c.statusText(), c.errorText());

    // A bad options file is refused before anything runs, naming the side and the key.
    const QString bad = dir_.filePath(QStringLiteral("bad.yaml"));
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("map_resolutoin: 0.1\n");
    f.close();
    c.setRecordingPath(bag_);
    c.setConfiguration(1, ComparedMapper::kHector, bad);
    QVERIFY(!c.run());
    QVERIFY2(c.errorText().startsWith(QStringLiteral("B: ")) &&
                 c.errorText().contains(QStringLiteral("map_resolutoin")),
             qPrintable(c.errorText()));
    QVERIFY(!c.running());
    QVERIFY(c.grab().save(lidarmap::testing::screenshotPath(QStringLiteral("compare_error.png"))));
  }

  void withoutGroundTruthTheTableSaysSo() {
    const QString plain = dir_.filePath(QStringLiteral("no-truth.bag"));
    QVERIFY(writeLabBag(plain, 4.0, false));
    CompareWindow c;
    c.show();
    QVERIFY(QTest::qWaitForWindowExposed(&c));
    c.setRecordingPath(plain);
    c.setConfiguration(0, ComparedMapper::kHector, {}, 0.05);
    c.setConfiguration(1, ComparedMapper::kHector, {}, 0.1, true);  // two option sets of one mapper
    QSignalSpy done(&c, &CompareWindow::finished);
    QVERIFY(c.run());
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 60000);
    QVERIFY(c.result());
    QVERIFY(!c.result()->has_ground_truth);
    QCOMPARE(c.mapView(0)->map()->resolution, 0.05);
    QCOMPARE(c.mapView(1)->map()->resolution, 0.1);
    for (std::size_t k = 0; k < 4; ++k) {
      for (int i = 0; i < 2; ++i)
        QCOMPARE(relationFigure(&c, k, i, 2), QStringLiteral("no ground truth"));
    }
    QVERIFY(c.statusText().contains(QStringLiteral("no ground truth")));
    QCOMPARE(c.translationSeries()->count(), 201);
    QCOMPARE(c.errorSeries(0)->count(), 0);
    // B (a coarser map, the odometry prior) does not follow A exactly.
    QVERIFY(c.result()->max_translation_difference > 0.0);
    QVERIFY(
        c.grab().save(lidarmap::testing::screenshotPath(QStringLiteral("compare_no_truth.png"))));
  }

 private:
  QTemporaryDir dir_;
  QString bag_;
};

QTEST_MAIN(GuiCompareTest)
#include "gui_compare_test.moc"
