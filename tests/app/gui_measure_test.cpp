// Measuring in the real main window: a simulated recording of the plain 8 m x 6 m room is
// mapped, then the Distance tool measures the room's width by clicking near its two side walls
// (the points snap to the wall cells) and the Angle tool one of its corners; both must equal the
// true geometry within the uncertainty the dock states. Undo / redo, Esc, editing the points in
// the table and the CSV export are driven the way a user does.

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>
#include <cmath>

#include "io/recording_io.h"
#include "main_window.h"
#include "map_view.h"
#include "measure/measurement_csv.h"
#include "measure/wall_snap.h"
#include "measure_overlay.h"
#include "measure_panel.h"
#include "sim/simulated_scanner.h"
#include "test_support.h"
#include "testing/sim_recording.h"
#include "theme.h"

using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;
using lidarmap::app::MeasurePanel;
using lidarmap::measure::MapPoint;
using lidarmap::measure::MeasurementKind;

namespace {

bool writeRoomBag(const QString& path, double seconds, lidarmap::Pose2D* first) {
  auto rec = lidarmap::testing::simulatedRecording("room", seconds, {true, true, 1.7e9, {}});
  *first = *rec->scans.front().truth;
  return lidarmap::io::writeRosBag(*rec, path.toStdString()).ok();
}

constexpr double kPi = 3.14159265358979323846;

// Writes `seconds` of the room loop (50 Hz, the datasheet noise) as a ROS bag; `first` gets the
// laser's true pose at the first scan (the map frame's origin).

QAction* findAction(QWidget& w, const QString& text) {
  for (QAction* a : w.findChildren<QAction*>()) {
    if (a->text() == text) return a;
  }
  return nullptr;
}

}  // namespace

class GuiMeasureTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    lidarmap::app::applyDarkTheme(*qApp);
    QVERIFY(dir_.isValid());
    bag_ = dir_.filePath(QStringLiteral("room.bag"));
    QVERIFY(writeRoomBag(bag_, 30.0, &first_));
  }

  void measuresTheRoomWithinTheStatedUncertainty() {
    MainWindowOptions o;
    o.connect_at_start = false;
    MainWindow w(o);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));  // the Edit menu's shortcuts need it
    w.setReplaySpeed(0.0);
    QVERIFY(w.openRecording(bag_));
    QTRY_VERIFY_WITH_TIMEOUT(
        !w.sourceOpen() && w.lastSnapshot() && w.lastSnapshot()->source_status.finished, 30000);
    QTRY_VERIFY(w.mapView()->map() != nullptr);
    w.mapView()->fit();
    QTest::qWait(100);
    const auto map = w.mapView()->map();
    MeasurePanel* panel = w.measurePanel();
    QVERIFY(panel);
    QCOMPARE(panel->count(), 0);
    lidarmap::widgets::MeasureOverlay* overlay = w.mapView()->measureOverlay();

    // Distance: near the side walls x = -4 and x = +4 (world), 12 cm inside, at y = 0.4.
    QAction* distance = findAction(w, QStringLiteral("Distance"));
    QVERIFY(distance);
    distance->trigger();
    QCOMPARE(overlay->tool(), lidarmap::widgets::MeasureTool::kDistance);
    QVERIFY(overlay->snapToWalls());
    clickWorld(w, 3.88, 0.4);
    QCOMPARE(overlay->pendingPoints().size(), std::size_t{1});
    clickWorld(w, -3.88, 0.4);
    QTRY_COMPARE(panel->count(), 1);
    QVERIFY(overlay->pendingPoints().empty());
    const auto width = panel->value(0);
    QVERIFY2(width.ok(), width.error().c_str());
    const double width_error = width->value - 8.0;
    qInfo("room width: measured %.4f m, true 8.0000 m, error %+.4f m, U (k=2) %.4f m", width->value,
          width_error, width->expanded);
    QVERIFY2(
        std::abs(width_error) <= width->expanded,
        qPrintable(QStringLiteral("%1 m vs 8 m, U %2 m").arg(width->value).arg(width->expanded)));
    // Both points snapped onto occupied cells (cell centres).
    for (const MapPoint& p : panel->item(0).measurement.points) {
      const int cx = static_cast<int>(std::floor((p.x - map->origin_x) / map->resolution));
      const int cy = static_cast<int>(std::floor((p.y - map->origin_y) / map->resolution));
      QVERIFY(cx >= 0 && cy >= 0 && cx < map->width && cy < map->height);
      QVERIFY2(map->at(cx, cy) >= 65, qPrintable(QString::number(map->at(cx, cy))));
    }
    QCOMPARE(overlay->measurements().size(), std::size_t{1});
    QVERIFY(overlay->measurements()[0].label.contains(QStringLiteral(" m \u00b1 ")));
    const QString table_value = panel->table()->item(0, MeasurePanel::kValueColumn)->text();
    QCOMPARE(table_value, QString::number(width->value, 'f', 3) + QStringLiteral(" m"));

    // Angle at the room's corner (4, 3): a point on each wall, the vertex clicked on the corner.
    QAction* angle = findAction(w, QStringLiteral("Angle"));
    QVERIFY(angle);
    angle->trigger();
    QCOMPARE(overlay->tool(), lidarmap::widgets::MeasureTool::kAngle);
    QVERIFY(!distance->isChecked());
    clickWorld(w, 3.9, 1.2);
    clickWorld(w, 3.98, 2.98);
    clickWorld(w, 2.2, 2.9);
    QTRY_COMPARE(panel->count(), 2);
    const auto corner = panel->value(1);
    QVERIFY2(corner.ok(), corner.error().c_str());
    qInfo("corner angle: measured %.2f deg, true 90 deg, U (k=2) %.2f deg",
          corner->value * 180 / kPi, corner->expanded * 180 / kPi);
    QVERIFY(std::abs(corner->value - kPi / 2) <= corner->expanded);
    QVERIFY(lidarmap::testing::saveScreenshot(w, QStringLiteral("measure_room.png")));

    // Esc drops a measurement being made, a second Esc leaves the tool.
    clickWorld(w, 3.9, -1.0);
    QCOMPARE(overlay->pendingPoints().size(), std::size_t{1});
    QTest::keyClick(w.mapView(), Qt::Key_Escape);
    QVERIFY(overlay->pendingPoints().empty());
    QCOMPARE(overlay->tool(), lidarmap::widgets::MeasureTool::kAngle);
    QTest::keyClick(w.mapView(), Qt::Key_Escape);
    QCOMPARE(overlay->tool(), lidarmap::widgets::MeasureTool::kNone);
    QVERIFY(!angle->isChecked());
    QCOMPARE(panel->count(), 2);

    // Undo (Ctrl+Z) removes the angle, then the width; redo (Ctrl+Shift+Z) brings them back.
    QUndoStack* undo = panel->undoStack();
    QCOMPARE(undo->count(), 2);
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(panel->count(), 1);
    QCOMPARE(overlay->measurements().size(), std::size_t{1});
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(panel->count(), 0);
    QVERIFY(overlay->measurements().empty());
    QAction* redo = w.findChild<QAction*>(QStringLiteral("redoAction"));
    QVERIFY(redo);
    QCOMPARE(redo->shortcut(), QKeySequence(QStringLiteral("Ctrl+Shift+Z")));
    QTest::keySequence(&w, QKeySequence(QStringLiteral("Ctrl+Shift+Z")));
    QCOMPARE(panel->count(), 1);
    QCOMPARE(panel->value(0)->value, width->value);
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QCOMPARE(panel->count(), 2);
    QCOMPARE(panel->item(1).measurement.kind, MeasurementKind::kAngle);

    // Points edited in the table (as typing into the cell does), undone again.
    QTableWidgetItem* points = panel->table()->item(0, MeasurePanel::kPointsColumn);
    const auto before = panel->item(0).measurement.points;
    points->setText(QStringLiteral("0 0; 3 4"));
    QCOMPARE(panel->value(0)->value, 5.0);
    QTRY_VERIFY(overlay->measurements()[0].label.startsWith(QStringLiteral("5.000 m")));
    points = panel->table()->item(0, MeasurePanel::kPointsColumn);
    points->setText(QStringLiteral("0 0; nonsense"));
    QCOMPARE(panel->value(0)->value, 5.0);  // refused, with a message
    QVERIFY(panel->message().contains(QStringLiteral("not changed")));
    QTest::keyClick(&w, Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(panel->item(0).measurement.points.size(), before.size());
    QCOMPARE(panel->item(0).measurement.points[0].x, before[0].x);
    QCOMPARE(panel->value(0)->value, width->value);

    // Remove (the button), undo it.
    panel->table()->selectRow(1);
    panel->removeSelected();
    QCOMPARE(panel->count(), 1);
    undo->undo();
    QCOMPARE(panel->count(), 2);

    // Export CSV and read it back.
    const QString csv = dir_.filePath(QStringLiteral("out/measurements.csv"));
    QVERIFY(QDir().mkpath(QFileInfo(csv).absolutePath()));
    QString error;
    QVERIFY2(panel->exportCsv(csv, &error), qPrintable(error));
    const auto back = lidarmap::measure::readMeasurementsCsv(csv.toStdString());
    QVERIFY2(back.ok(), back.error().c_str());
    QCOMPARE(back->size(), std::size_t{2});
    for (int i = 0; i < 2; ++i) {
      QCOMPARE((*back)[i].id, panel->item(i).id);
      QCOMPARE((*back)[i].measurement.kind, panel->item(i).measurement.kind);
      for (std::size_t k = 0; k < (*back)[i].measurement.points.size(); ++k) {
        QVERIFY(std::abs((*back)[i].measurement.points[k].x -
                         panel->item(i).measurement.points[k].x) < 1e-6);
        QVERIFY(std::abs((*back)[i].measurement.points[k].y -
                         panel->item(i).measurement.points[k].y) < 1e-6);
      }
    }
    // A path that cannot be written says so and leaves the list alone.
    QVERIFY(!panel->exportCsv(QStringLiteral("/nonexistent-dir/m.csv"), &error));
    QVERIFY(!error.isEmpty());
    QCOMPARE(panel->count(), 2);
    // Polylines with snapping off: the points are where the clicks are (to a pixel). One ends
    // with Enter, one with a double click on its last point.
    QAction* snap = findAction(w, QStringLiteral("Snap to Walls"));
    QVERIFY(snap);
    snap->trigger();
    QVERIFY(!overlay->snapToWalls());
    QAction* polyline = findAction(w, QStringLiteral("Polyline"));
    QVERIFY(polyline);
    polyline->trigger();
    QCOMPARE(overlay->tool(), lidarmap::widgets::MeasureTool::kPolyline);
    const double pixel = 1.0 / w.mapView()->pixelsPerMetre();
    clickWorld(w, -2.0, -1.0);
    clickWorld(w, 0.0, -1.0);
    clickWorld(w, 0.0, 1.0);
    QCOMPARE(overlay->pendingPoints().size(), std::size_t{3});
    QCOMPARE(panel->count(), 2);  // a polyline goes on until it is ended
    QTest::keyClick(w.mapView(), Qt::Key_Return);
    QTRY_COMPARE(panel->count(), 3);
    QCOMPARE(panel->item(2).measurement.kind, MeasurementKind::kPolyline);
    QVERIFY2(std::abs(panel->value(2)->value - 4.0) < 4 * pixel,
             qPrintable(QString::number(panel->value(2)->value)));
    clickWorld(w, 1.0, -1.0);
    clickWorld(w, 2.0, -1.0);
    const lidarmap::Pose2D last = first_.inverse().compose({2.0, 0.0, 0.0});
    const QPoint at = w.mapView()->toWidget(last.x, last.y).toPoint();
    QTest::mouseClick(w.mapView(), Qt::LeftButton, Qt::NoModifier, at);
    QTest::mouseDClick(w.mapView(), Qt::LeftButton, Qt::NoModifier, at);
    QTRY_COMPARE(panel->count(), 4);
    QCOMPARE(panel->item(3).measurement.points.size(), std::size_t{3});
    QVERIFY(std::abs(panel->value(3)->value - 2.0) < 4 * pixel);
    QVERIFY(overlay->pendingPoints().empty());
    undo->undo();
    QCOMPARE(panel->count(), 3);
    QTest::keyClick(w.mapView(), Qt::Key_Escape);
    QCOMPARE(overlay->tool(), lidarmap::widgets::MeasureTool::kNone);
    snap->trigger();

    w.measureDock()->raise();
    panel->table()->selectRow(0);
    QTest::qWait(50);
    QVERIFY(lidarmap::testing::saveScreenshot(w, QStringLiteral("measure_dock.png")));
  }

 private:
  // Clicks at world point (x, y) (the simulator's frame), through the map frame and the view.
  void clickWorld(MainWindow& w, double x, double y) {
    const lidarmap::Pose2D m = first_.inverse().compose({x, y, 0.0});
    const QPointF at = w.mapView()->toWidget(m.x, m.y);
    QTest::mouseClick(w.mapView(), Qt::LeftButton, Qt::NoModifier, at.toPoint());
    QTest::qWait(20);
  }

  QTemporaryDir dir_;
  QString bag_;
  lidarmap::Pose2D first_;
};

QTEST_MAIN(GuiMeasureTest)
#include "gui_measure_test.moc"
