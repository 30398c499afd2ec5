// The costmap in the real main window against the built-in emulator (world "lab"): the Costmap
// dock's inflation controls change the inflation layer while mapping goes on, the layer toggles
// change what the map view draws, the footprint is drawn at the robot's pose and the table legs
// are outlined with their size.

#include <QApplication>
#include <QCheckBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QImage>
#include <QLabel>
#include <QSlider>
#include <QtTest>
#include <cmath>

#include "costmap_panel.h"
#include "inflation_profile_view.h"
#include "main_window.h"
#include "map_view.h"
#include "test_support.h"
#include "theme.h"

using lidarmap::app::MainWindow;
using lidarmap::session::CostLayer;

namespace {

std::size_t inflatedCells(const lidarmap::session::Snapshot& s) {
  return s.costmap->layer(CostLayer::kInflation)->count(1, 252);
}

bool hasCostmap(const MainWindow& w) {
  const auto s = w.lastSnapshot();
  return s && s->costmap && s->costmap->layer(CostLayer::kInflation) &&
         s->costmap->layer(CostLayer::kMaster) && s->footprint;
}

// Pixels that are (nearly) the lethal magenta.
int magentaPixels(const QImage& image) {
  int n = 0;
  const QImage img = image.convertToFormat(QImage::Format_RGB32);
  for (int y = 0; y < img.height(); ++y) {
    const auto* row = reinterpret_cast<const QRgb*>(img.constScanLine(y));
    for (int x = 0; x < img.width(); ++x) {
      if (qRed(row[x]) > 200 && qGreen(row[x]) < 80 && qBlue(row[x]) > 200) ++n;
    }
  }
  return n;
}

}  // namespace

class GuiCostmapTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { lidarmap::app::applyDarkTheme(*qApp); }

  void inflationRadiusChangesTheInflationLayer() {
    MainWindow w;  // the built-in emulator, world "lab"
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.costmapDock() && w.costmapDock()->isVisible());
    QTRY_VERIFY_WITH_TIMEOUT(hasCostmap(w), 20000);
    auto before = w.lastSnapshot();
    // The lab robot: inflation_radius 0.2 m = the inscribed radius, so no band of 1..252 yet.
    QCOMPARE(before->costmap->inflation_radius, 0.2);
    const std::size_t band0 = inflatedCells(*before);

    auto* spin = w.findChild<QDoubleSpinBox*>(QStringLiteral("inflationRadiusSpin"));
    auto* slider = w.findChild<QSlider*>(QStringLiteral("inflationRadiusSlider"));
    QVERIFY(spin && slider);
    QCOMPARE(spin->value(), 0.2);
    QCOMPARE(slider->value(), 20);
    spin->setValue(0.6);  // what typing a value does: valueChanged -> MainWindow::setInflation
    QCOMPARE(slider->value(), 60);
    QCOMPARE(w.costmapPanel()->profileView()->inflationRadius(), 0.6);
    QVERIFY(w.costmapPanel()->profileView()->costAt(0.3) > 0);
    QCOMPARE(w.costmapPanel()->profileView()->costAt(0.7), 0);
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(w.lastSnapshot()->costmap->inflation_radius - 0.6) < 1e-9,
                             5000);
    const auto wide = w.lastSnapshot();
    const std::size_t band1 = inflatedCells(*wide);
    QVERIFY2(band1 > band0 + 1000, qPrintable(QStringLiteral("%1 -> %2").arg(band0).arg(band1)));
    // The same session went on mapping: no restart.
    QVERIFY(wide->scan_index > before->scan_index);
    QCOMPARE(wide->source, before->source);

    // The slider path, and a wider radius still: the band grows again.
    slider->setValue(100);
    QCOMPARE(spin->value(), 1.0);
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(w.lastSnapshot()->costmap->inflation_radius - 1.0) < 1e-9,
                             5000);
    const std::size_t band2 = inflatedCells(*w.lastSnapshot());
    QVERIFY2(band2 > band1, qPrintable(QStringLiteral("%1 -> %2").arg(band1).arg(band2)));

    // cost_scaling_factor goes through the same way.
    auto* scaling = w.findChild<QDoubleSpinBox*>(QStringLiteral("costScalingSpin"));
    QVERIFY(scaling);
    scaling->setValue(3.0);
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(w.lastSnapshot()->costmap->cost_scaling_factor - 3.0) < 1e-9,
                             5000);
    QCOMPARE(w.costmapPanel()->profileView()->costScalingFactor(), 3.0);
    QTest::qWait(300);  // the view shows the new costmap
    const QString shot = lidarmap::testing::screenshotPath(QStringLiteral("costmap_inflation.png"));
    QVERIFY2(w.grab().save(shot, "PNG"), qPrintable(shot));
    qInfo("inflated cells %zu -> %zu -> %zu; screenshot %s", band0, band1, band2, qPrintable(shot));
  }

  void layerTogglesChangeWhatIsDrawn() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTRY_VERIFY_WITH_TIMEOUT(hasCostmap(w), 20000);
    lidarmap::widgets::MapView* view = w.mapView();
    const char* names[] = {"costLayerStatic", "costLayerObstacle", "costLayerInflation",
                           "costLayerMaster"};
    QCheckBox* boxes[4];
    for (int k = 0; k < 4; ++k) {
      boxes[k] = w.findChild<QCheckBox*>(QString::fromLatin1(names[k]));
      QVERIFY2(boxes[k], names[k]);
      QCOMPARE(boxes[k]->isChecked(), view->costLayerVisible(static_cast<CostLayer>(k)));
      boxes[k]->setChecked(false);
      QVERIFY(!view->costLayerVisible(static_cast<CostLayer>(k)));
    }
    const QImage none = view->grab().toImage();
    for (int k = 0; k < 4; ++k) QVERIFY(!view->costLayerDrawn(static_cast<CostLayer>(k)));
    const int magenta_none = magentaPixels(none);

    // Master on: the lethal walls appear in magenta.
    boxes[3]->setChecked(true);
    QVERIFY(view->costLayerVisible(CostLayer::kMaster));
    const uint64_t builds = view->costImageBuilds();
    const QImage master = view->grab().toImage();
    QVERIFY(view->costLayerDrawn(CostLayer::kMaster));
    QVERIFY(!view->costLayerDrawn(CostLayer::kStatic));
    QVERIFY(view->costImageBuilds() > builds);
    const int magenta_master = magentaPixels(master);
    QVERIFY2(magenta_master > magenta_none + 200,
             qPrintable(QStringLiteral("%1 vs %2").arg(magenta_master).arg(magenta_none)));
    // A repaint of the same costmap builds no image.
    const uint64_t after_first = view->costImageBuilds();
    if (view->costmap() == w.lastSnapshot()->costmap) {
      view->grab();
      QCOMPARE(view->costImageBuilds(), after_first);
    }
    const QString shot = lidarmap::testing::screenshotPath(QStringLiteral("costmap_master.png"));
    QVERIFY2(w.grab().save(shot, "PNG"), qPrintable(shot));

    // Static on as well, master off: the static layer alone is drawn, walls still magenta.
    boxes[0]->setChecked(true);
    boxes[3]->setChecked(false);
    const QImage stat = view->grab().toImage();
    QVERIFY(view->costLayerDrawn(CostLayer::kStatic));
    QVERIFY(!view->costLayerDrawn(CostLayer::kMaster));
    QVERIFY(magentaPixels(stat) > magenta_none + 200);
    boxes[0]->setChecked(false);
    view->grab();
    QVERIFY(!view->costLayerDrawn(CostLayer::kStatic));
  }

  void footprintAndObjectsAreDrawnAtTheirPlaces() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTRY_VERIFY_WITH_TIMEOUT(hasCostmap(w), 20000);
    lidarmap::widgets::MapView* view = w.mapView();
    // Table legs (40 mm) in the lab are tracked and handed to the view.
    QTRY_VERIFY_WITH_TIMEOUT(
        view->objects() &&
            std::any_of(view->objects()->begin(), view->objects()->end(),
                        [](const auto& o) { return std::abs(o.diameter - 0.04) < 0.015; }),
        10000);
    QVERIFY(w.costmapPanel()->minDetectableText().contains(QStringLiteral("37.5 mm")));

    // Only the footprint on top of the map: no cost layers, no objects, no path.
    for (int k = 0; k < 4; ++k) view->setCostLayerVisible(static_cast<CostLayer>(k), false);
    view->setShowObjects(false);
    view->setShowPath(false);
    const auto footprint = view->footprint();
    QVERIFY(footprint && footprint->size() == 4);
    double cx = 0, cy = 0;
    for (const auto& p : *footprint) {
      cx += p.x / 4;
      cy += p.y / 4;
    }
    QVERIFY(view->hasPose());
    QVERIFY2(std::hypot(cx - view->pose().x, cy - view->pose().y) < 1e-6,
             qPrintable(QStringLiteral("footprint centre %1, %2 vs pose %3, %4")
                            .arg(cx)
                            .arg(cy)
                            .arg(view->pose().x)
                            .arg(view->pose().y)));
    const QImage image = view->grab().toImage().convertToFormat(QImage::Format_RGB32);
    // The footprint's green outline at the middle of its rear edge (vertices 2 and 3: behind the
    // robot, away from the pose arrow).
    const auto green_near = [&](const QPointF& at) {
      for (int dy = -3; dy <= 3; ++dy) {
        for (int dx = -3; dx <= 3; ++dx) {
          const QPoint q = at.toPoint() + QPoint(dx, dy);
          if (!image.rect().contains(q)) continue;
          const QRgb c = image.pixel(q);
          if (qGreen(c) > 200 && qRed(c) < 120 && qBlue(c) < 180) return true;
        }
      }
      return false;
    };
    const auto& f = *footprint;
    const QPointF rear = view->toWidget((f[2].x + f[3].x) / 2, (f[2].y + f[3].y) / 2);
    QVERIFY2(green_near(rear),
             qPrintable(QStringLiteral("no outline at %1, %2").arg(rear.x()).arg(rear.y())));
    view->setShowFootprint(false);
    const QImage without = view->grab().toImage().convertToFormat(QImage::Format_RGB32);
    bool green = false;
    for (int dy = -3; dy <= 3 && !green; ++dy) {
      for (int dx = -3; dx <= 3 && !green; ++dx) {
        const QPoint q = rear.toPoint() + QPoint(dx, dy);
        const QRgb c = without.pixel(q);
        green = qGreen(c) > 200 && qRed(c) < 120 && qBlue(c) < 180;
      }
    }
    QVERIFY(!green);
    view->setShowFootprint(true);
    view->setShowObjects(true);
    view->setCostLayerVisible(CostLayer::kInflation, true);
    const QString shot = lidarmap::testing::screenshotPath(QStringLiteral("costmap_objects.png"));
    QVERIFY2(w.grab().save(shot, "PNG"), qPrintable(shot));
  }
};

QTEST_MAIN(GuiCostmapTest)
#include "gui_costmap_test.moc"
