// The pan and zoom shared by MapView and ScanView, without a widget.

#include "view_transform.h"

#include <QtTest>
#include <cmath>

using lidarmap::widgets::ViewTransform;

namespace {
bool near(const QPointF& a, const QPointF& b, double tol = 1e-9) {
  return std::abs(a.x() - b.x()) <= tol && std::abs(a.y() - b.y()) <= tol;
}
QString str(const QPointF& p) {
  return QStringLiteral("(%1, %2)").arg(p.x(), 0, 'g', 12).arg(p.y(), 0, 'g', 12);
}
}  // namespace

class ViewTransformTest : public QObject {
  Q_OBJECT

 private slots:
  void mapsPlaneToWidgetWithVUp() {
    ViewTransform t(1.0, 100.0, 10.0);
    t.setView(10.0, QPointF(2.0, 3.0));
    const QSizeF vp(400, 300);
    // The centre point is at the widget's centre; +u goes right, +v goes up (screen y down).
    QVERIFY(near(t.toWidget(QPointF(2.0, 3.0), vp), QPointF(200, 150)));
    QVERIFY(near(t.toWidget(QPointF(3.0, 3.0), vp), QPointF(210, 150)));
    QVERIFY(near(t.toWidget(QPointF(2.0, 4.0), vp), QPointF(200, 140)));
    // toPlane is its inverse.
    const QPointF w(37.5, 281.25);
    QVERIFY(near(t.toWidget(t.toPlane(w, vp), vp), w, 1e-9));
  }

  void zoomAboutKeepsThePointUnderTheCursor() {
    const QSizeF vp(640, 480);
    for (const QPointF& cursor : {QPointF(0, 0), QPointF(123.4, 456.7), QPointF(640, 10)}) {
      for (double factor : {1.2, 1.0 / 1.44, 7.0}) {
        ViewTransform t(0.5, 1000.0, 20.0);
        t.setView(20.0, QPointF(-4.0, 11.0));
        const QPointF before = t.toPlane(cursor, vp);
        QVERIFY(t.zoomAbout(cursor, factor, vp));
        QCOMPARE(t.scale(), 20.0 * factor);
        const QPointF after = t.toPlane(cursor, vp);
        QVERIFY2(near(before, after, 1e-9), qPrintable(str(before) + " -> " + str(after)));
        QVERIFY2(near(t.toWidget(before, vp), cursor, 1e-7),
                 qPrintable(str(t.toWidget(before, vp))));
        QVERIFY(!t.autoFit());  // the user took over
      }
    }
  }

  void scaleIsClamped() {
    const QSizeF vp(200, 200);
    ViewTransform t(2.0, 50.0, 20.0);
    QVERIFY(t.zoomAbout(QPointF(10, 10), 100.0, vp));
    QCOMPARE(t.scale(), 50.0);
    // At the limit a further zoom in changes nothing and is reported as such.
    t.setAutoFit(true);
    const QPointF centre = t.centre();
    QVERIFY(!t.zoomAbout(QPointF(10, 10), 1.2, vp));
    QCOMPARE(t.scale(), 50.0);
    QCOMPARE(t.centre(), centre);
    QVERIFY(t.autoFit());
    QVERIFY(t.zoomAbout(QPointF(190, 30), 1e-6, vp));
    QCOMPARE(t.scale(), 2.0);
    t.setView(1e9, QPointF());
    QCOMPARE(t.scale(), 50.0);
    t.setView(-3.0, QPointF());
    QCOMPARE(t.scale(), 2.0);
    QCOMPARE(ViewTransform(2.0, 50.0, 0.0).scale(), 2.0);
  }

  void fitScaleFillsTheTighterDirection() {
    ViewTransform t(0.1, 1000.0);
    // 40 m x 10 m into 800 x 400 px: the width limits (20 px/m; the height would allow 40).
    QCOMPARE(t.fitScale(QSizeF(40, 10), QSizeF(800, 400)), 20.0);
    QCOMPARE(t.fitScale(QSizeF(10, 40), QSizeF(800, 400)), 10.0);
    // And the result is clamped.
    QCOMPARE(t.fitScale(QSizeF(0.001, 0.001), QSizeF(800, 400)), 1000.0);
    QCOMPARE(t.fitScale(QSizeF(1e6, 1e6), QSizeF(800, 400)), 0.1);
    // After a fit the box's corners are inside the viewport.
    const QSizeF vp(800, 400);
    const QRectF box(-5, 2, 40, 10);
    t.setView(t.fitScale(box.size(), vp), box.center());
    for (const QPointF& c : {box.topLeft(), box.bottomRight()}) {
      const QPointF w = t.toWidget(c, vp);
      QVERIFY2(w.x() >= -1e-9 && w.x() <= 800 + 1e-9 && w.y() >= -1e-9 && w.y() <= 400 + 1e-9,
               qPrintable(str(w)));
    }
  }

  void dragPansWithTheCursor() {
    const QSizeF vp(300, 300);
    ViewTransform t(1.0, 100.0, 10.0);
    QVERIFY(!t.dragTo(QPointF(5, 5)));  // no drag in progress: nothing moves
    QVERIFY(t.autoFit());
    const QPointF grabbed = t.toPlane(QPointF(100, 100), vp);
    t.beginDrag(QPointF(100, 100));
    QVERIFY(t.dragging());
    QVERIFY(!t.dragTo(QPointF(100, 100)));  // no move
    QVERIFY(t.dragTo(QPointF(130, 80)));
    QVERIFY(t.dragTo(QPointF(160, 90)));
    // The grabbed point follows the cursor.
    QVERIFY(near(t.toWidget(grabbed, vp), QPointF(160, 90), 1e-9));
    QVERIFY(!t.autoFit());
    QVERIFY(t.endDrag());
    QVERIFY(!t.dragging());
    QVERIFY(!t.endDrag());
    QVERIFY(ViewTransform::isPanButton(Qt::LeftButton));
    QVERIFY(ViewTransform::isPanButton(Qt::MiddleButton));
    QVERIFY(!ViewTransform::isPanButton(Qt::RightButton));
  }

  void wheelAndNiceSteps() {
    QCOMPARE(ViewTransform::wheelFactor(0), 1.0);
    QVERIFY(std::abs(ViewTransform::wheelFactor(120) - 1.2) < 1e-12);
    QVERIFY(std::abs(ViewTransform::wheelFactor(-240) - 1.0 / 1.44) < 1e-12);
    QCOMPARE(ViewTransform::niceStep(0.7), 1.0);
    QCOMPARE(ViewTransform::niceStep(1.0), 1.0);
    QCOMPARE(ViewTransform::niceStep(1.3), 2.0);
    QCOMPARE(ViewTransform::niceStep(3.0), 5.0);
    QCOMPARE(ViewTransform::niceStep(6.0), 10.0);
    QVERIFY(std::abs(ViewTransform::niceStep(0.03) - 0.05) < 1e-12);
    ViewTransform t(1.0, 100.0, 20.0);
    QCOMPARE(t.niceLength(90.0), 5.0);  // 90 px at 20 px/m is 4.5 m
  }
};

QTEST_APPLESS_MAIN(ViewTransformTest)
#include "view_transform_test.moc"
