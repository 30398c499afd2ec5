// File > Export and File > Import Map as Static Layer in the real main window: a simulated
// room is mapped, the map is exported in the three map_server modes, the costmap layers and a
// PNG of the view are exported, and the exported map is loaded back as the costmap's static
// layer (after the replay, and while one runs), whose cells must be the exported map's.
// Failures show an entry in the Messages dock and change nothing.

#include <QApplication>
#include <QDockWidget>
#include <QImage>
#include <QMessageBox>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include "costmap/costmap_file.h"
#include "costmap_panel.h"
#include "io/map_file.h"
#include "io/recording_io.h"
#include "main_window.h"
#include "map_view.h"
#include "message_panel.h"
#include "session/map_image.h"
#include "sim/simulated_scanner.h"
#include "test_support.h"
#include "testing/sim_recording.h"
#include "theme.h"

using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;
using lidarmap::io::MapMode;
using lidarmap::session::CostLayer;

namespace {

bool writeRoomBag(const QString& path, double seconds) {
  return lidarmap::testing::writeSimulatedBag(path.toStdString(), "room", seconds);
}

// The static layer's cost of a loaded map value (StaticLayer's trinary defaults).
uint8_t staticCost(int8_t v) {
  if (v < 0) return 255;
  return v >= 100 ? 254 : 0;
}

// Every cell of `image` against the map: the same geometry and cost by cost. Returns a problem.
QString compareStatic(const lidarmap::session::CostImage& image,
                      const lidarmap::io::OccupancyMap& map) {
  if (image.width != map.width || image.height != map.height)
    return QStringLiteral("size %1x%2 vs %3x%4")
        .arg(image.width)
        .arg(image.height)
        .arg(map.width)
        .arg(map.height);
  if (std::abs(image.origin_x - map.origin_x) > 1e-9 ||
      std::abs(image.origin_y - map.origin_y) > 1e-9 ||
      std::abs(image.resolution - map.resolution) > 1e-12)
    return QStringLiteral("origin or resolution differ");
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      if (image.at(x, y) != staticCost(map.at(x, y)))
        return QStringLiteral("cell %1,%2: cost %3, map %4")
            .arg(x)
            .arg(y)
            .arg(image.at(x, y))
            .arg(map.at(x, y));
    }
  }
  return {};
}

}  // namespace

class GuiExportTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    lidarmap::app::applyDarkTheme(*qApp);
    QVERIFY(dir_.isValid());
    bag_ = dir_.filePath(QStringLiteral("room.bag"));
    QVERIFY(writeRoomBag(bag_, 30.0));
  }

  void exportsAndImportsTheMapAsTheStaticLayer() {
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setReplaySpeed(0.0);
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(
        !w.sourceOpen() && w.lastSnapshot() && w.lastSnapshot()->source_status.finished, 30000);
    QTRY_VERIFY(w.mapView()->map() && w.lastSnapshot()->costmap);
    const auto map = w.mapView()->map();
    const lidarmap::io::OccupancyMap cropped = lidarmap::session::cropToKnown(*map, 5);
    QSignalSpy exported(&w, &MainWindow::exportFinished);

    // The map in the three modes.
    const QString trinary = dir_.filePath(QStringLiteral("export/trinary.yaml"));
    const QString scale = dir_.filePath(QStringLiteral("export/scale.yaml"));
    const QString raw = dir_.filePath(QStringLiteral("export/raw.yaml"));
    QVERIFY(QDir().mkpath(dir_.filePath(QStringLiteral("export"))));
    w.exportMapTo(trinary, MapMode::kTrinary);
    w.exportMapTo(scale, MapMode::kScale);
    w.exportMapTo(raw, MapMode::kRaw);
    QTRY_COMPARE_WITH_TIMEOUT(exported.count(), 3, 10000);
    for (const auto& answer : exported)
      QVERIFY2(answer.at(2).toBool(), qPrintable(answer.at(3).toString()));
    QVERIFY(QFileInfo::exists(dir_.filePath(QStringLiteral("export/trinary.pgm"))));
    QVERIFY(QFileInfo::exists(dir_.filePath(QStringLiteral("export/scale.png"))));
    QVERIFY(QFileInfo::exists(dir_.filePath(QStringLiteral("export/raw.pgm"))));
    const auto t = lidarmap::io::loadMap(trinary.toStdString());
    const auto s = lidarmap::io::loadMap(scale.toStdString());
    const auto r = lidarmap::io::loadMap(raw.toStdString());
    QVERIFY2(t.ok() && s.ok() && r.ok(), (t.error() + s.error() + r.error()).c_str());
    QCOMPARE(t->meta.mode, MapMode::kTrinary);
    QCOMPARE(s->meta.mode, MapMode::kScale);
    QCOMPARE(r->meta.mode, MapMode::kRaw);
    QCOMPARE(r->map.width, cropped.width);
    QCOMPARE(r->map.height, cropped.height);
    std::size_t occupied = 0, unknown_scale = 0, unknown_cropped = 0;
    for (std::size_t i = 0; i < cropped.data.size(); ++i) {
      const int8_t v = cropped.data[i];
      QCOMPARE(r->map.data[i], v);  // raw keeps every value
      const int8_t want = v < 0 ? -1 : v >= 65 ? 100 : v <= 25 ? 0 : -1;
      QCOMPARE(t->map.data[i], want);  // trinary: map_server's rule
      occupied += want == 100 ? 1 : 0;
      unknown_scale += s->map.data[i] < 0 ? 1 : 0;
      unknown_cropped += v < 0 ? 1 : 0;
    }
    QCOMPARE(unknown_scale, unknown_cropped);  // PNG scale keeps unknown (alpha)
    QVERIFY2(occupied > 400, qPrintable(QString::number(occupied)));

    // The costmap layers.
    exported.clear();
    const QString costmap_dir = dir_.filePath(QStringLiteral("costmap"));
    w.exportCostmapTo(costmap_dir);
    QTRY_COMPARE_WITH_TIMEOUT(exported.count(), 1, 10000);
    QVERIFY2(exported.first().at(2).toBool(), qPrintable(exported.first().at(3).toString()));
    const auto master = lidarmap::costmap::loadCostmap(
        QDir(costmap_dir).filePath(QStringLiteral("master.yaml")).toStdString());
    QVERIFY2(master.ok(), master.error().c_str());
    const auto& shown_master = *w.lastSnapshot()->costmap->layer(CostLayer::kMaster);
    QCOMPARE(master->sizeX(), shown_master.width);
    QCOMPARE(master->sizeY(), shown_master.height);
    QVERIFY(master->cells() == shown_master.costs);
    for (const char* name : {"static", "obstacle", "inflation", "master"}) {
      QVERIFY2(QFileInfo::exists(QDir(costmap_dir).filePath(QString::fromLatin1(name) + ".png")),
               name);
    }

    // A PNG of the view.
    exported.clear();
    const QString png = dir_.filePath(QStringLiteral("view.png"));
    w.exportViewTo(png);
    QCOMPARE(exported.count(), 1);
    QVERIFY2(exported.first().at(2).toBool(), qPrintable(exported.first().at(3).toString()));
    const QImage view(png);
    QVERIFY(!view.isNull());
    QCOMPARE(view.size(), w.mapView()->grab().size());

    // Import the trinary map back as the static layer: no session runs, so the worker
    // publishes the costmap of the map alone.
    QSignalSpy imported(&w, &MainWindow::staticMapImported);
    w.importStaticMap(trinary);
    QTRY_COMPARE_WITH_TIMEOUT(imported.count(), 1, 10000);
    QVERIFY2(imported.first().at(1).toBool(), qPrintable(imported.first().at(2).toString()));
    QTRY_VERIFY(w.lastSnapshot()->costmap->layer(CostLayer::kStatic) &&
                w.lastSnapshot()->costmap->layer(CostLayer::kStatic)->width == t->map.width);
    const QString diff =
        compareStatic(*w.lastSnapshot()->costmap->layer(CostLayer::kStatic), t->map);
    QVERIFY2(diff.isEmpty(), qPrintable(diff));
    QVERIFY(w.mapView()->costLayerVisible(CostLayer::kStatic));
    QVERIFY(w.costmapPanel()->layerChecked(CostLayer::kStatic));
    for (CostLayer l : {CostLayer::kObstacle, CostLayer::kInflation}) {  // the static layer alone
      w.costmapPanel()->setLayerChecked(l, false);
      w.mapView()->setCostLayerVisible(l, false);
    }
    w.mapView()->fit();
    QTest::qWait(100);
    QVERIFY(lidarmap::testing::saveScreenshot(w, QStringLiteral("export_static_layer.png")));

    // Errors: a missing map, an unwritable place. Messages, nothing changes.
    imported.clear();
    const auto before = w.lastSnapshot()->costmap;
    w.importStaticMap(dir_.filePath(QStringLiteral("missing.yaml")));
    QTRY_COMPARE_WITH_TIMEOUT(imported.count(), 1, 10000);
    QVERIFY(!imported.first().at(1).toBool());
    QVERIFY(imported.first().at(2).toString().contains(QStringLiteral("missing.yaml")));
    QCOMPARE(w.lastSnapshot()->costmap, before);
    expectError(w, QStringLiteral("Import"), QStringLiteral("missing.yaml"));
    exported.clear();
    w.exportMapTo(QStringLiteral("/nonexistent-dir/map.yaml"), MapMode::kTrinary);
    QTRY_COMPARE_WITH_TIMEOUT(exported.count(), 1, 10000);
    QVERIFY(!exported.first().at(2).toBool());
    expectError(w, QStringLiteral("Export"), QStringLiteral("/nonexistent-dir/map.yaml"));
    // The folder that is not there is named in what to do.
    QVERIFY2(w.messagePanel()
                 ->entry(w.messagePanel()->count() - 1)
                 .hint.contains(QStringLiteral("folder")),
             qPrintable(w.messagePanel()->entry(w.messagePanel()->count() - 1).hint));
  }

  // Imported while a replay maps: the session's static layer keeps the imported map instead of
  // the live one.
  void importWhileMapping() {
    const QString yaml = dir_.filePath(QStringLiteral("export/trinary.yaml"));
    const auto loaded = lidarmap::io::loadMap(yaml.toStdString());
    QVERIFY2(loaded.ok(), loaded.error().c_str());
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.setReplaySpeed(1.0);
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(w.lastSnapshot() && w.lastSnapshot()->costmap &&
                                 w.lastSnapshot()->costmap->layer(CostLayer::kStatic),
                             15000);
    // The live map's static layer first (the full grid, not the cropped file).
    QVERIFY(w.lastSnapshot()->costmap->layer(CostLayer::kStatic)->width != loaded->map.width);
    QSignalSpy imported(&w, &MainWindow::staticMapImported);
    w.importStaticMap(yaml);
    QTRY_COMPARE_WITH_TIMEOUT(imported.count(), 1, 10000);
    QVERIFY2(imported.first().at(1).toBool(), qPrintable(imported.first().at(2).toString()));
    QTRY_VERIFY_WITH_TIMEOUT(
        w.lastSnapshot()->costmap->layer(CostLayer::kStatic)->width == loaded->map.width, 5000);
    QVERIFY(w.sourceOpen());
    const QString diff =
        compareStatic(*w.lastSnapshot()->costmap->layer(CostLayer::kStatic), loaded->map);
    QVERIFY2(diff.isEmpty(), qPrintable(diff));
    // The master takes the imported map's geometry.
    QCOMPARE(w.lastSnapshot()->costmap->layer(CostLayer::kMaster)->width, loaded->map.width);
    w.disconnectSource();
    QTRY_VERIFY_WITH_TIMEOUT(!w.sourceOpen(), 5000);
  }

 private:
  // The newest entry of the Messages dock is an error from `source` naming `what`, with what to
  // do, and the dock shows (no pop-up).
  void expectError(MainWindow& w, const QString& source, const QString& what) {
    lidarmap::app::MessagePanel* panel = w.messagePanel();
    QTRY_VERIFY(panel->count() > 0);
    const lidarmap::app::MessageEntry e = panel->entry(panel->count() - 1);
    QCOMPARE(int(e.severity), int(lidarmap::app::MessageSeverity::kError));
    QCOMPARE(e.source, source);
    QVERIFY2(e.text.contains(what), qPrintable(e.text));
    QVERIFY2(!e.hint.isEmpty(), qPrintable(e.text));
    QTRY_VERIFY(w.messagesDock()->isVisible());
    QVERIFY(w.findChildren<QMessageBox*>().isEmpty());
  }

  QTemporaryDir dir_;
  QString bag_;
};

QTEST_MAIN(GuiExportTest)
#include "gui_export_test.moc"
