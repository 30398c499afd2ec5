// Map editing in the real main window: a simulated recording of the 8 m x 6 m room with a person
// standing still in it (their "ghost" is in the map) is mapped; the Erase tool erases the ghost to
// free, the Keepout tool draws a keepout zone, and the navigation set and the costmap layers are
// exported: the ghost is free in the exported map and the static layer, the zone lethal in the
// exported master costmap and occupied in the keepout mask, cell for cell with the map. Undo /
// redo take the edits back and forth, and after the recording is mapped again the edits are
// applied to the new map.

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>
#include <cmath>

#include "costmap/costmap_file.h"
#include "edit/edit_file.h"
#include "edit/nav_masks.h"
#include "edit_overlay.h"
#include "io/map_file.h"
#include "io/recording_io.h"
#include "main_window.h"
#include "map_view.h"
#include "measure_panel.h"
#include "test_support.h"
#include "testing/sim_recording.h"
#include "theme.h"

using lidarmap::Pose2D;
using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;
using lidarmap::session::CostLayer;

namespace {

// The person: one circle (a standing person's outline, 0.15 m radius) at (0.5, 0.3) in the room,
// inside the robot's loop; the keepout zone: a 0.8 m square around (-1.5, -0.5).
constexpr double kGhostX = 0.5, kGhostY = 0.3, kGhostR = 0.15;
constexpr double kZoneX = -1.5, kZoneY = -0.5, kZoneHalf = 0.4;
constexpr double kSlowX = 1.5, kSlowY = -1.2;  // a 1 m x 0.6 m speed zone at 30 %

// The distance along the ray (ox, oy) + t (dx, dy) to the circle, or +inf.
double rayCircle(double ox, double oy, double dx, double dy) {
  const double fx = ox - kGhostX, fy = oy - kGhostY;
  const double b = fx * dx + fy * dy;
  const double c = fx * fx + fy * fy - kGhostR * kGhostR;
  const double disc = b * b - c;
  if (disc < 0) return INFINITY;
  const double t = -b - std::sqrt(disc);
  return t > 0 ? t : INFINITY;
}

bool writeRoomWithPerson(const QString& path, double seconds, Pose2D* first) {
  auto rec = lidarmap::testing::simulatedRecording("room", seconds, {true, true, 1.7e9, {}});
  for (std::size_t k = 0; k < rec->scans.size(); ++k) {
    lidarmap::io::RecordedScan& s = rec->scans.mutableAt(k);
    const Pose2D& p = *s.truth;
    for (std::size_t i = 0; i < s.scan.ranges.size(); ++i) {
      const double a = p.theta + s.scan.angle(i);
      const double t = rayCircle(p.x, p.y, std::cos(a), std::sin(a));
      float& r = s.scan.ranges[i];
      if (std::isfinite(t) && (r <= 0.0f || t < r)) r = static_cast<float>(t);
    }
  }
  *first = *rec->scans[0].truth;
  return lidarmap::io::writeRosBag(*rec, path.toStdString()).ok();
}

int8_t cellAt(const lidarmap::io::OccupancyMap& m, double x, double y) {
  const auto c = m.worldToCell(x, y);
  return c ? m.at(c->x, c->y) : int8_t{-2};
}

int8_t imageAt(const lidarmap::session::MapImage& m, double x, double y) {
  const int cx = static_cast<int>(std::floor((x - m.origin_x) / m.resolution));
  const int cy = static_cast<int>(std::floor((y - m.origin_y) / m.resolution));
  if (cx < 0 || cy < 0 || cx >= m.width || cy >= m.height) return -2;
  return m.at(cx, cy);
}

// The highest value of the map's cells within r of (x, y).
int maxAround(const lidarmap::session::MapImage& m, double x, double y, double r) {
  int best = -1;
  for (double dy = -r; dy <= r; dy += m.resolution / 2)
    for (double dx = -r; dx <= r; dx += m.resolution / 2)
      if (dx * dx + dy * dy <= r * r) best = std::max(best, static_cast<int>(imageAt(m, x + dx, y + dy)));
  return best;
}

}  // namespace

class GuiEditTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    lidarmap::app::applyDarkTheme(*qApp);
    QVERIFY(dir_.isValid());
    bag_ = dir_.filePath(QStringLiteral("room_person.bag"));
    QVERIFY(writeRoomWithPerson(bag_, 20.0, &first_));
  }

  void erasesAGhostDrawsAKeepoutZoneAndExports() {
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    mapRecording(w);
    if (QTest::currentTestFailed()) return;
    w.mapView()->fit();
    QTest::qWait(100);
    const Pose2D ghost = toMap(kGhostX, kGhostY), zone = toMap(kZoneX, kZoneY);
    // The ghost is in the map: occupied cells where the person stood.
    QVERIFY2(maxAround(*w.mapView()->map(), ghost.x, ghost.y, 0.2) >= 65,
             qPrintable(QString::number(maxAround(*w.mapView()->map(), ghost.x, ghost.y, 0.2))));
    QVERIFY(w.lastSnapshot()->edits == nullptr);
    QVERIFY(lidarmap::testing::saveScreenshot(w, QStringLiteral("edit_before.png")));

    // Erase: two corners of a rectangle around the ghost, the paint value Free.
    lidarmap::widgets::EditOverlay* overlay = w.mapView()->editOverlay();
    QAction* erase = w.findChild<QAction*>(QStringLiteral("editErase"));
    QVERIFY(erase);
    erase->trigger();
    QCOMPARE(overlay->tool(), lidarmap::widgets::EditTool::kErase);
    QCOMPARE(static_cast<int>(overlay->paintValue()), 0);
    clickMap(w, ghost.x - 0.4, ghost.y - 0.4);
    QCOMPARE(overlay->pendingPoints().size(), std::size_t{1});
    clickMap(w, ghost.x + 0.4, ghost.y + 0.4);
    QCOMPARE(w.mapEdits().size(), std::size_t{1});
    QTRY_VERIFY(w.lastSnapshot()->edits && w.lastSnapshot()->edits->edited_cells > 0);
    QCOMPARE(w.mapEdits().size(), std::size_t{1});
    QTRY_COMPARE(maxAround(*w.mapView()->map(), ghost.x, ghost.y, 0.3), 0);
    // The raw map is kept.
    QVERIFY(maxAround(*w.lastSnapshot()->raw_map, ghost.x, ghost.y, 0.2) >= 65);

    // Keepout: four corners, then Enter.
    QAction* keepout = w.findChild<QAction*>(QStringLiteral("editKeepout"));
    QVERIFY(keepout);
    keepout->trigger();
    QVERIFY(!erase->isChecked());
    const double h = kZoneHalf;
    clickMap(w, zone.x - h, zone.y - h);
    clickMap(w, zone.x + h, zone.y - h);
    clickMap(w, zone.x + h, zone.y + h);
    clickMap(w, zone.x - h, zone.y + h);
    QTest::keyClick(w.mapView(), Qt::Key_Return);
    QCOMPARE(w.mapEdits().size(), std::size_t{2});
    QTRY_VERIFY(w.lastSnapshot()->edits && w.lastSnapshot()->edits->zones.size() == 1);
    // The costmap shows the zone lethal at once.
    QTRY_VERIFY_WITH_TIMEOUT(masterAt(w, zone.x, zone.y) == 254, 5000);
    QCOMPARE(masterAt(w, zone.x + h - 0.1, zone.y - h + 0.1), 254);
    QCOMPARE(staticAt(w, ghost.x, ghost.y), 0);  // the erased ghost is free in the static layer
    // A speed zone at 30 %.
    QAction* speed = w.findChild<QAction*>(QStringLiteral("editSpeed"));
    QVERIFY(speed);
    speed->trigger();
    overlay->setSpeedLimit(30.0);
    const Pose2D slow = toMap(kSlowX, kSlowY);
    clickMap(w, slow.x - 0.5, slow.y - 0.3);
    clickMap(w, slow.x + 0.5, slow.y - 0.3);
    clickMap(w, slow.x + 0.5, slow.y + 0.3);
    clickMap(w, slow.x - 0.5, slow.y + 0.3);
    QTest::keyClick(w.mapView(), Qt::Key_Return);
    QTRY_VERIFY(w.lastSnapshot()->edits && w.lastSnapshot()->edits->zones.size() == 2);
    speed->trigger();  // leave the tool
    w.mapView()->setCostLayerVisible(CostLayer::kMaster, true);
    QTest::qWait(200);
    QVERIFY(lidarmap::testing::saveScreenshot(w, QStringLiteral("edit_keepout.png")));

    // Export: the navigation set and the costmap layers.
    QSignalSpy exported(&w, &MainWindow::exportFinished);
    const QString yaml = dir_.filePath(QStringLiteral("nav/room.yaml"));
    QVERIFY(QDir().mkpath(dir_.filePath(QStringLiteral("nav"))));
    w.exportNavigationSetTo(yaml);
    QTRY_COMPARE_WITH_TIMEOUT(exported.count(), 1, 10000);
    QVERIFY2(exported.first().at(2).toBool(), qPrintable(exported.first().at(3).toString()));
    const QString costmap_dir = dir_.filePath(QStringLiteral("costmap"));
    w.exportCostmapTo(costmap_dir);
    QTRY_COMPARE_WITH_TIMEOUT(exported.count(), 2, 10000);
    QVERIFY2(exported.last().at(2).toBool(), qPrintable(exported.last().at(3).toString()));

    const auto paths = lidarmap::edit::navigationSetPaths(yaml.toStdString());
    const auto map = lidarmap::io::loadMap(paths.map);
    const auto mask = lidarmap::io::loadMap(paths.keepout_mask);
    const auto master = lidarmap::costmap::loadCostmap(
        QDir(costmap_dir).filePath(QStringLiteral("master.yaml")).toStdString());
    const auto stat = lidarmap::costmap::loadCostmap(
        QDir(costmap_dir).filePath(QStringLiteral("static.yaml")).toStdString());
    QVERIFY2(map.ok() && mask.ok() && master.ok() && stat.ok(),
             (map.error() + mask.error() + master.error() + stat.error()).c_str());
    QCOMPARE(mask->map.width, map->map.width);
    QCOMPARE(mask->map.height, map->map.height);
    QCOMPARE(mask->map.origin_x, map->map.origin_x);
    QCOMPARE(mask->map.origin_y, map->map.origin_y);
    QCOMPARE(static_cast<int>(cellAt(mask->map, zone.x, zone.y)), 100);
    QCOMPARE(static_cast<int>(cellAt(mask->map, ghost.x, ghost.y)), 0);
    QCOMPARE(static_cast<int>(cellAt(map->map, ghost.x, ghost.y)), 0);
    std::size_t zone_cells = 0;
    for (int y = 0; y < mask->map.height; ++y) {
      for (int x = 0; x < mask->map.width; ++x) {
        if (mask->map.at(x, y) != 100) continue;
        ++zone_cells;
        double wx, wy;
        mask->map.cellToWorld(x, y, wx, wy);
        int mx, my;
        // Every keepout cell of the mask is lethal in the exported master costmap.
        QVERIFY(master->worldToMap(wx, wy, mx, my));
        QCOMPARE(static_cast<int>(master->getCost(mx, my)), 254);
      }
    }
    QVERIFY2(zone_cells >= 16 * 16 && zone_cells <= 18 * 18, qPrintable(QString::number(zone_cells)));
    int mx, my;
    QVERIFY(stat->worldToMap(ghost.x, ghost.y, mx, my));
    QCOMPARE(static_cast<int>(stat->getCost(mx, my)), 0);
    const auto speed_mask = lidarmap::io::loadMap(paths.speed_mask);
    QVERIFY2(speed_mask.ok(), speed_mask.error().c_str());
    QCOMPARE(speed_mask->map.width, map->map.width);
    const Pose2D slow_map = toMap(kSlowX, kSlowY);
    QCOMPARE(static_cast<int>(cellAt(speed_mask->map, slow_map.x, slow_map.y)), 30);
    QCOMPARE(static_cast<int>(cellAt(speed_mask->map, zone.x, zone.y)), 0);
    QVERIFY(QFileInfo::exists(QString::fromStdString(paths.keepout_params)));
    QVERIFY(QFileInfo::exists(dir_.filePath(QStringLiteral("nav/room.edits.yaml"))));
    const auto saved_edits = lidarmap::edit::loadEdits(dir_.filePath(QStringLiteral("nav/room.edits.yaml")).toStdString());
    QVERIFY2(saved_edits.ok(), saved_edits.error().c_str());
    QVERIFY(*saved_edits == w.mapEdits());

    // Undo takes the zones back, then the erase; redo brings them again.
    QUndoStack* undo = w.measurePanel()->undoStack();
    undo->undo();
    QTRY_VERIFY(w.lastSnapshot()->edits && w.lastSnapshot()->edits->zones.size() == 1);
    undo->undo();
    QTRY_VERIFY(w.lastSnapshot()->edits && w.lastSnapshot()->edits->zones.empty());
    QTRY_VERIFY_WITH_TIMEOUT(masterAt(w, zone.x, zone.y) < 253, 5000);
    undo->undo();
    QTRY_VERIFY(w.lastSnapshot()->edits == nullptr);
    QTRY_VERIFY(maxAround(*w.mapView()->map(), ghost.x, ghost.y, 0.2) >= 65);
    undo->redo();
    undo->redo();
    undo->redo();
    QTRY_VERIFY(w.lastSnapshot()->edits && w.lastSnapshot()->edits->zones.size() == 2);
    QCOMPARE(w.mapEdits().size(), std::size_t{3});

    // Mapped again, the edits apply to the new map.
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(
        !w.sourceOpen() && w.lastSnapshot() && w.lastSnapshot()->source_status.finished &&
            w.lastSnapshot()->edits && w.lastSnapshot()->scan_index > 900,
        30000);
    QTRY_COMPARE(maxAround(*w.mapView()->map(), ghost.x, ghost.y, 0.3), 0);
    QTRY_VERIFY_WITH_TIMEOUT(masterAt(w, zone.x, zone.y) == 254, 5000);
  }

  // Straighten: the map turned by 10 degrees first (an edit list set in code), the Straighten tool
  // clicked along the turned top wall turns it level again: the frame comes back to within a
  // degree of the raw one, and the path turns with the map.
  void straightensTheMapAlongAWall() {
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    mapRecording(w);
    if (QTest::currentTestFailed()) return;
    const std::vector<Pose2D> raw_path = *w.lastSnapshot()->trajectory;
    const double tilt = 10.0 * M_PI / 180.0;
    lidarmap::edit::MapEdits tilted;
    lidarmap::edit::MapEdit rot;
    rot.kind = lidarmap::edit::EditKind::kRotate;
    rot.angle = tilt;
    QVERIFY(tilted.push(rot).ok());
    w.setMapEdits(tilted);
    QTRY_VERIFY(w.lastSnapshot()->edits && std::abs(w.lastSnapshot()->edits->frame.theta - tilt) < 1e-12);
    w.mapView()->fit();
    QTest::qWait(100);
    QVERIFY(lidarmap::testing::saveScreenshot(w, QStringLiteral("edit_tilted.png")));
    // The top wall (world y = 3) in the tilted frame, 20 cm inside: the clicks snap onto it.
    const Pose2D t{0, 0, tilt};
    const Pose2D a = t.compose(toMap(-2.5, 2.85)), b = t.compose(toMap(2.5, 2.85));
    QAction* straighten = w.findChild<QAction*>(QStringLiteral("editStraighten"));
    QVERIFY(straighten);
    straighten->trigger();
    clickMap(w, a.x, a.y);
    clickMap(w, b.x, b.y);
    QTRY_COMPARE(w.mapEdits().size(), std::size_t{2});
    QTRY_VERIFY(w.lastSnapshot()->edits && std::abs(w.lastSnapshot()->edits->frame.theta - tilt) > 0.1);
    const auto s = w.lastSnapshot();
    const double turned = s->edits->frame.theta;
    // Level again relative to the first pose's frame, up to the first pose's own heading in the
    // room (the map frame is the first scan's) and the snapping.
    const double room_heading = std::remainder(first_.theta, M_PI / 2);
    qInfo("straightened: frame %.3f deg, room heading in the map %.3f deg",
          turned * 180 / M_PI, room_heading * 180 / M_PI);
    QVERIFY2(std::abs(std::remainder(turned - room_heading, M_PI / 2)) < 1.5 * M_PI / 180,
             qPrintable(QString::number(turned * 180 / M_PI)));
    // The path turned with the map.
    QCOMPARE(s->trajectory->size(), raw_path.size());
    const Pose2D frame = s->edits->frame;
    for (std::size_t k = 0; k < raw_path.size(); k += 50) {
      const Pose2D want = frame.compose(raw_path[k]);
      QVERIFY(std::abs((*s->trajectory)[k].x - want.x) < 1e-9);
      QVERIFY(std::abs((*s->trajectory)[k].y - want.y) < 1e-9);
    }
    straighten->trigger();
    w.mapView()->fit();
    QTest::qWait(100);
    QVERIFY(lidarmap::testing::saveScreenshot(w, QStringLiteral("edit_straightened.png")));
  }

 private:
  // Shows the window and maps the recording to its end.
  void mapRecording(MainWindow& w) {
    w.resize(1400, 840);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));  // the map view's keys need it
    w.setReplaySpeed(0.0);
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(
        !w.sourceOpen() && w.lastSnapshot() && w.lastSnapshot()->source_status.finished, 30000);
    QTRY_VERIFY(w.mapView()->map() && w.lastSnapshot()->costmap);
  }

  Pose2D toMap(double x, double y) const { return first_.inverse().compose({x, y, 0.0}); }

  void clickMap(MainWindow& w, double x, double y) {
    const QPointF at = w.mapView()->toWidget(x, y);
    QTest::mouseClick(w.mapView(), Qt::LeftButton, Qt::NoModifier, at.toPoint());
    QTest::qWait(20);
  }

  static int layerAt(MainWindow& w, CostLayer layer, double x, double y) {
    const auto s = w.lastSnapshot();
    if (!s || !s->costmap || !s->costmap->layer(layer)) return -1;
    const auto& c = *s->costmap->layer(layer);
    const int cx = static_cast<int>(std::floor((x - c.origin_x) / c.resolution));
    const int cy = static_cast<int>(std::floor((y - c.origin_y) / c.resolution));
    if (cx < 0 || cy < 0 || cx >= c.width || cy >= c.height) return -1;
    return c.costs[static_cast<std::size_t>(cy) * c.width + cx];
  }
  static int masterAt(MainWindow& w, double x, double y) { return layerAt(w, CostLayer::kMaster, x, y); }
  static int staticAt(MainWindow& w, double x, double y) { return layerAt(w, CostLayer::kStatic, x, y); }

  QTemporaryDir dir_;
  QString bag_;
  Pose2D first_;
};

QTEST_MAIN(GuiEditTest)
#include "gui_edit_test.moc"
