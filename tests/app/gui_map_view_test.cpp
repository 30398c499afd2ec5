// MapView: the world frame on screen, the map's colours, the image cache (one conversion per
// map revision), zoom about the cursor, pan, fit, and the drawing cost of a 4096 x 4096 map.

#include <QElapsedTimer>
#include <QImage>
#include <QMouseEvent>
#include <QWheelEvent>
#include <QtTest>
#include <cmath>
#include <memory>
#include <vector>

#include "map_view.h"
#include "session/map_image.h"
#include "test_support.h"

using lidarmap::Pose2D;
using lidarmap::session::MapImage;
using lidarmap::widgets::MapView;

namespace {

// A map of `w` x `h` cells at `res`, origin (ox, oy): unknown, with a free rectangle inside and
// an occupied border around it (a room), one occupied cell at (x_mark, y_mark).
std::shared_ptr<MapImage> roomMap(int w, int h, double res, double ox, double oy, uint64_t revision,
                                  int x_mark = -1, int y_mark = -1) {
  auto m = std::make_shared<MapImage>();
  m->width = w;
  m->height = h;
  m->resolution = res;
  m->origin_x = ox;
  m->origin_y = oy;
  m->revision = revision;
  m->cells.assign(static_cast<std::size_t>(w) * h, -1);
  const int x0 = w / 8, x1 = w - w / 8, y0 = h / 8, y1 = h - h / 8;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const bool wall = x == x0 || x == x1 || y == y0 || y == y1;
      m->cells[static_cast<std::size_t>(y) * w + x] = wall ? 100 : 0;
    }
  }
  if (x_mark >= 0) m->cells[static_cast<std::size_t>(y_mark) * w + x_mark] = 100;
  m->known = {x0, y0, x1, y1};
  m->known_cells = static_cast<std::size_t>(x1 - x0 + 1) * (y1 - y0 + 1);
  return m;
}

bool isLight(QRgb c) { return qGray(c) > 215; }
bool isDark(QRgb c) { return qGray(c) < 60; }
bool isMidGrey(QRgb c) {
  return qGray(c) > 110 && qGray(c) < 170 && std::abs(qRed(c) - qBlue(c)) < 30;
}
bool isOrange(QRgb c) {
  return qRed(c) > 200 && qGreen(c) > 100 && qGreen(c) < 180 && qBlue(c) < 90;
}

// Counts paint events of a widget.
class PaintCounter : public QObject {
 public:
  int paints = 0;
  bool eventFilter(QObject*, QEvent* e) override {
    if (e->type() == QEvent::Paint) ++paints;
    return false;
  }
};

}  // namespace

class GuiMapViewTest : public QObject {
  Q_OBJECT

 private slots:
  void worldFrameIsXRightYUp() {
    MapView v;
    v.resize(600, 400);
    const double s = v.pixelsPerMetre();
    const QPointF o = v.toWidget(0, 0);
    QCOMPARE(o, QPointF(300, 200));
    QCOMPARE(v.toWidget(1, 0), o + QPointF(s, 0));   // x right
    QCOMPARE(v.toWidget(0, 1), o + QPointF(0, -s));  // y up
    const QPointF back = v.toWorld(v.toWidget(2.5, -1.25));
    QVERIFY(std::abs(back.x() - 2.5) < 1e-9 && std::abs(back.y() + 1.25) < 1e-9);
  }

  void cellColoursAreLikeMapServer() {
    QVERIFY(isLight(MapView::cellColour(0)));
    QVERIFY(isDark(MapView::cellColour(100)));
    QVERIFY(isMidGrey(MapView::cellColour(-1)));
    // Intermediate occupancy is shaded in between, darker with occupancy.
    QVERIFY(qGray(MapView::cellColour(30)) < qGray(MapView::cellColour(10)));
    QVERIFY(qGray(MapView::cellColour(70)) > qGray(MapView::cellColour(100)));
    QCOMPARE(MapView::cellColour(120), MapView::cellColour(-1));  // out of range: unknown
  }

  void drawsTheMapPoseAndPath() {
    MapView v;
    v.resize(800, 600);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    // 10 m x 8 m at 5 cm, origin (-5, -4): the room spans about -3.75..3.75 x -3..3.
    auto m = roomMap(200, 160, 0.05, -5.0, -4.0, 1, 140, 100);
    v.setMap(m);
    v.setPose(Pose2D{1.0, 0.5, M_PI / 2});
    auto path = std::make_shared<std::vector<Pose2D>>();
    for (int i = 0; i <= 100; ++i) path->push_back(Pose2D{-2.0 + 0.03 * i, 0.5, 0.0});
    v.setTrajectory(path);
    QVERIFY(v.autoFit());
    const QImage img = v.grab().toImage();

    // Inside the room: free (light); its wall: dark; outside it: unknown grey.
    const QPointF free_at = v.toWidget(-1.0, -2.0);
    QVERIFY2(isLight(img.pixel(free_at.toPoint())),
             qPrintable(QString::number(img.pixel(free_at.toPoint()), 16)));
    const QPointF wall_at = v.toWidget(-5.0 + (200 / 8 + 0.5) * 0.05, 0.0);
    QVERIFY(isDark(img.pixel(wall_at.toPoint())));
    const QPointF unknown_at = v.toWidget(-3.9, -0.3);  // just outside the room's west wall
    QVERIFY2(isMidGrey(img.pixel(unknown_at.toPoint())),
             qPrintable(QString::number(img.pixel(unknown_at.toPoint()), 16)));
    // The occupied mark at cell (140, 100): rows from the bottom, so y = -4 + 100.5 * 0.05.
    const QPointF mark = v.toWidget(-5.0 + 140.5 * 0.05, -4.0 + 100.5 * 0.05);
    QVERIFY(isDark(img.pixel(mark.toPoint())));
    QVERIFY(isLight(img.pixel(v.toWidget(-5.0 + 140.5 * 0.05, -4.0 + 98.5 * 0.05).toPoint())));
    // The robot: an orange arrow at its pose, pointing up (theta = 90 deg).
    const QPointF robot = v.toWidget(1.0, 0.5);
    QVERIFY(isOrange(img.pixel((robot + QPointF(0, -6)).toPoint())));
    QVERIFY(!isOrange(img.pixel((robot + QPointF(0, 14)).toPoint())));
    // The path: blue along y = 0.5 from x = -2.
    const QRgb on_path = img.pixel(v.toWidget(-1.0, 0.5).toPoint());
    QVERIFY2(qBlue(on_path) > qRed(on_path) + 80, qPrintable(QString::number(on_path, 16)));
    const QString file = lidarmap::testing::screenshotPath(QStringLiteral("map_view.png"));
    QVERIFY(img.save(file, "PNG"));
  }

  void convertsEachMapRevisionOnce() {
    MapView v;
    v.resize(500, 400);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    auto m = roomMap(300, 300, 0.05, 0.0, 0.0, 1);
    v.setMap(m);
    for (int i = 0; i < 5; ++i) {
      v.repaint();
      v.setPose(Pose2D{7.0 + 0.1 * i, 7.0, 0.0});  // pose and path changes do not rebuild it
      v.repaint();
    }
    QCOMPARE(v.imageBuilds(), uint64_t{1});
    QCOMPARE(v.imageLevels(), 2);  // 300 -> 150: one halved level
    v.setMap(m);                   // the same map again: nothing to do
    v.repaint();
    QCOMPARE(v.imageBuilds(), uint64_t{1});
    v.setMap(roomMap(300, 300, 0.05, 0.0, 0.0, 2));
    v.setMap(roomMap(300, 300, 0.05, 0.0, 0.0, 3));  // two before a paint: one conversion
    v.repaint();
    QCOMPARE(v.imageBuilds(), uint64_t{2});
    QCOMPARE(v.map()->revision, uint64_t{3});
    v.setMap(nullptr);
    v.repaint();
    QVERIFY(!v.map());
    QCOMPARE(v.imageLevels(), 0);
  }

  void wheelZoomsAboutTheCursorAndDragPans() {
    MapView v;
    v.resize(800, 600);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.setMap(roomMap(200, 200, 0.05, -5.0, -5.0, 1));
    QVERIFY(v.autoFit());
    const QPointF cursor(620, 180);
    const QPointF world = v.toWorld(cursor);
    const double scale = v.pixelsPerMetre();
    QWheelEvent wheel(cursor, QPointF(v.mapToGlobal(cursor.toPoint())), QPoint(), QPoint(0, 240),
                      Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(&v, &wheel);
    QVERIFY(std::abs(v.pixelsPerMetre() - scale * 1.44) < 1e-6);
    const QPointF after = v.toWidget(world.x(), world.y());
    QVERIFY2(QLineF(after, cursor).length() < 1e-6,
             qPrintable(QString("%1 %2").arg(after.x()).arg(after.y())));
    QVERIFY(!v.autoFit());  // the user took over: a growing map no longer refits

    const QPointF before = v.toWidget(0, 0);
    QTest::mousePress(&v, Qt::LeftButton, Qt::NoModifier, QPoint(400, 300));
    QTest::mouseMove(&v, QPoint(450, 280));
    QTest::mouseRelease(&v, Qt::LeftButton, Qt::NoModifier, QPoint(450, 280));
    const QPointF moved = v.toWidget(0, 0) - before;
    QVERIFY2(QLineF(moved, QPointF(50, -20)).length() < 1e-6,
             qPrintable(QString("%1 %2").arg(moved.x()).arg(moved.y())));

    v.setMap(roomMap(400, 400, 0.05, -10.0, -10.0, 2));
    QCOMPARE(v.toWidget(0, 0), before + moved);  // stays where the user put it
    v.fit();
    QVERIFY(v.autoFit());
    // The room of the bigger map (15 m plus margin) fills the 600 px height.
    QVERIFY2(v.pixelsPerMetre() < 600.0 / 15.0 && v.pixelsPerMetre() > 0.7 * 600.0 / 15.0,
             qPrintable(QString::number(v.pixelsPerMetre())));
  }

  void followsAGrowingMapUntilTheUserZooms() {
    MapView v;
    v.resize(800, 600);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.setMap(roomMap(200, 200, 0.05, -5.0, -5.0, 1));  // a 7.5 m room
    const double small = v.pixelsPerMetre();
    // The same map with a little more known: no refit (no breathing).
    auto bigger = roomMap(200, 200, 0.05, -5.0, -5.0, 2);
    bigger->known.max_x += 2;
    v.setMap(bigger);
    QCOMPARE(v.pixelsPerMetre(), small);
    // Much more known: the view zooms out to keep it in.
    v.setMap(roomMap(800, 800, 0.05, -20.0, -20.0, 3));
    QVERIFY(v.pixelsPerMetre() < small / 2);
    // The robot leaving the view brings it along too.
    v.setPose(Pose2D{60.0, 0.0, 0.0});
    QVERIFY(v.toWidget(60.0, 0.0).x() < v.width());
  }

  void drawsA4096MapSmoothly() {
    MapView v;
    v.resize(1200, 900);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    auto m = roomMap(4096, 4096, 0.05, -102.4, -102.4, 1);
    // Texture: a checker of free and occupied blocks inside the room.
    for (int y = 600; y < 3500; y += 40)
      for (int x = 600; x < 3500; x += 40) m->cells[static_cast<std::size_t>(y) * 4096 + x] = 100;
    auto path = std::make_shared<std::vector<Pose2D>>();
    for (int i = 0; i < 180000; ++i) {  // an hour at 50 Hz
      const double a = i * 1e-4;
      path->push_back(Pose2D{60.0 * std::cos(a) * std::sin(3 * a), 60.0 * std::sin(a), a});
    }
    QElapsedTimer t;
    t.start();
    v.setMap(m);
    v.setTrajectory(path);
    v.setPose(path->back());
    v.repaint();
    const qint64 first = t.elapsed();
    QCOMPARE(v.imageBuilds(), uint64_t{1});
    // Zooming in and out over the whole range, and panning: every paint draws the cached image.
    PaintCounter counter;
    v.installEventFilter(&counter);
    t.restart();
    const int frames = 40;
    for (int i = 0; i < frames; ++i) {
      if (i < 20) {
        v.zoomIn();
      } else {
        v.zoomOut();
      }
      v.repaint();
    }
    const double per_frame = static_cast<double>(t.elapsed()) / frames;
    QCOMPARE(counter.paints, frames);
    QCOMPARE(v.imageBuilds(), uint64_t{1});
    qInfo("4096x4096 map, 180k poses: first paint (with conversion) %lld ms, then %.1f ms/frame",
          static_cast<long long>(first), per_frame);
    // The times are printed, not asserted (shared machines); tests/bench/bench_gui measures them.
    const QString file = lidarmap::testing::screenshotPath(QStringLiteral("map_view_4096.png"));
    QVERIFY(v.grab().save(file, "PNG"));
  }

  void pathFollowsGrowingAndResetTrajectories() {
    MapView v;
    v.resize(600, 600);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.setMap(roomMap(200, 200, 0.05, -5.0, -5.0, 1));
    // Blue within a pixel of (x, y) (the line is antialiased).
    const auto blue = [&v](double x, double y) {
      const QImage img = v.grab().toImage();
      const QPoint at = v.toWidget(x, y).toPoint();
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const QRgb c = img.pixel(at + QPoint(dx, dy));
          if (qBlue(c) > qRed(c) + 80) return true;
        }
      }
      return false;
    };
    // East along y = -1 in 8 mm steps (0.4 m/s at 50 Hz), then north along x = 2.
    std::vector<Pose2D> poses;
    for (int i = 0; i <= 500; ++i) poses.push_back(Pose2D{-2.0 + 0.008 * i, -1.0, 0.0});
    v.setTrajectory(std::make_shared<const std::vector<Pose2D>>(poses));
    QVERIFY(blue(0.0, -1.0));
    QVERIFY(!blue(2.0, 1.0));
    for (int i = 1; i <= 250; ++i) poses.push_back(Pose2D{2.0, -1.0 + 0.008 * i, M_PI / 2});
    v.setTrajectory(std::make_shared<const std::vector<Pose2D>>(poses));  // grew: appended
    QVERIFY(blue(0.0, -1.0));
    QVERIFY(blue(2.0, 0.5));
    // The corner stays sharp: the simplification keeps the turn within its 1 cm tolerance.
    QVERIFY(blue(1.97, -1.0));
    QVERIFY(blue(2.0, -0.97));
    // A new, shorter trajectory (a reset map) replaces the old path.
    v.setTrajectory(std::make_shared<const std::vector<Pose2D>>(
        std::vector<Pose2D>{{0.0, 2.0, 0.0}, {1.0, 2.0, 0.0}}));
    QVERIFY(blue(0.5, 2.0));
    QVERIFY(!blue(0.0, -1.0));
  }

  void placeholderAndBanner() {
    MapView v;
    v.resize(400, 300);
    v.setPlaceholderText(QStringLiteral("No map yet"));
    v.setBanner(QStringLiteral("Disconnected"));
    QCOMPARE(v.banner(), QStringLiteral("Disconnected"));
    v.setMap(roomMap(50, 50, 0.05, 0, 0, 1));
    v.setPose(Pose2D{1, 1, 0});
    v.clear();
    QVERIFY(!v.map());
    QVERIFY(!v.hasPose());
    QVERIFY(!v.trajectory());
    QVERIFY(v.autoFit());
  }
};

QTEST_MAIN(GuiMapViewTest)
#include "gui_map_view_test.moc"
