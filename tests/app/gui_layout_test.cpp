// The default dock layout on the screen the test runs on (ctest runs it at 1600x1000 and at
// 1440x900): the window fits the available screen and the Live scan view gets a fair share.

#include <QApplication>
#include <QDockWidget>
#include <QScreen>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include "main_window.h"
#include "scan_view.h"
#include "test_support.h"
#include "theme.h"

using lidarmap::app::MainWindow;
using lidarmap::app::MainWindowOptions;

namespace {
QString rect(const QRect& r) {
  return QStringLiteral("%1x%2+%3+%4").arg(r.width()).arg(r.height()).arg(r.x()).arg(r.y());
}
}  // namespace

class GuiLayoutTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    // No stored layout may leak in: MainWindowOptions::settings_file is empty by default (so the
    // window reads none), and anything that asks QSettings for the user's files gets a fresh,
    // empty configuration directory instead.
    QVERIFY(config_.isValid());
    qputenv("XDG_CONFIG_HOME", config_.path().toLocal8Bit());
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("lidarmap-layout-test"));
    QCoreApplication::setApplicationName(QStringLiteral("gui_layout_test"));
    lidarmap::app::applyDarkTheme(*qApp);
  }

  void defaultLayoutFitsTheScreen() {
    MainWindowOptions options;
    QVERIFY(options.settings_file.isEmpty());
    MainWindow w(options);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // Let the emulator's first scans arrive and the layout settle.
    QTRY_VERIFY_WITH_TIMEOUT(w.scanView()->hasScan(), 15000);
    QTest::qWait(300);

    const QRect avail = w.screen()->availableGeometry();
    const QRect frame = w.frameGeometry();
    const int scan_h = w.scanView()->height();
    qInfo("screen %s, window frame %s, minimum size %dx%d, live scan view %dx%d",
          qPrintable(rect(avail)), qPrintable(rect(frame)), w.minimumSizeHint().width(),
          w.minimumSizeHint().height(), w.scanView()->width(), scan_h);
    for (QDockWidget* d : w.findChildren<QDockWidget*>()) {
      qInfo("  dock %-10s minimum %4dx%-4d now %4dx%-4d%s", qPrintable(d->windowTitle()),
            d->minimumSizeHint().width(), d->minimumSizeHint().height(), d->width(), d->height(),
            d->isVisible() ? "" : " (hidden)");
    }
    const QString shot = lidarmap::testing::screenshotPath(
        QStringLiteral("layout_%1x%2.png").arg(avail.width()).arg(avail.height()));
    QVERIFY2(w.grab().save(shot, "PNG"), qPrintable(shot));
    qInfo("screenshot: %s", qPrintable(shot));

    QVERIFY2(avail.contains(frame), qPrintable(rect(frame) + " outside " + rect(avail)));
    QVERIFY2(w.minimumSizeHint().height() <= avail.height(),
             qPrintable(QString::number(w.minimumSizeHint().height())));
    QVERIFY2(scan_h >= 280, qPrintable(QString::number(scan_h)));
    QVERIFY2(w.scanView()->width() >= 300, qPrintable(QString::number(w.scanView()->width())));

    // Each tab of the stack below the live scan, raised in turn, keeps the window on the screen
    // and is given room of its own.
    const QList<QDockWidget*> tabs = w.tabifiedDockWidgets(w.costmapDock());
    QVERIFY2(tabs.size() >= 5, qPrintable(QString::number(tabs.size())));
    for (QDockWidget* dock : tabs + QList<QDockWidget*>{w.costmapDock()}) {
      dock->raise();
      QTest::qWait(50);
      QVERIFY2(avail.contains(w.frameGeometry()),
               qPrintable(dock->windowTitle() + ": " + rect(w.frameGeometry())));
      QVERIFY2(dock->widget()->height() >= 200,
               qPrintable(dock->windowTitle() +
                          QStringLiteral(": %1 px").arg(dock->widget()->height())));
      QVERIFY2(w.scanView()->height() == scan_h, qPrintable(dock->windowTitle()));
      const QString tab =
          lidarmap::testing::screenshotPath(QStringLiteral("layout_%1x%2_tab_%3.png")
                                                .arg(avail.width())
                                                .arg(avail.height())
                                                .arg(dock->objectName()));
      QVERIFY2(dock->grab().save(tab, "PNG"), qPrintable(tab));
    }
    w.costmapDock()->raise();

    // The Messages dock under the map neither: it takes its height from the map.
    w.messagesDock()->show();
    QTest::qWait(100);
    QVERIFY2(avail.contains(w.frameGeometry()), qPrintable(rect(w.frameGeometry())));
    QVERIFY2(w.scanView()->height() >= 280, qPrintable(QString::number(w.scanView()->height())));
    const QString shot2 = lidarmap::testing::screenshotPath(
        QStringLiteral("layout_%1x%2_messages.png").arg(avail.width()).arg(avail.height()));
    QVERIFY2(w.grab().save(shot2, "PNG"), qPrintable(shot2));
  }

 private:
  QTemporaryDir config_;
};

QTEST_MAIN(GuiLayoutTest)
#include "gui_layout_test.moc"
