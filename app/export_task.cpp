#include "export_task.h"

#include <QCoreApplication>
#include <QFutureWatcher>
#include <QMutex>
#include <QPointer>
#include <QProgressDialog>
#include <QWidget>
#include <QtConcurrent>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>

namespace lidarmap::app {

namespace {

QMutex hook_mutex;
ExportTask::ProgressHook& hook() {
  static ExportTask::ProgressHook h;
  return h;
}

constexpr int kSteps = 1000;  // the dialog's range

struct Outcome {
  QString error;
  bool cancelled = false;
};

}  // namespace

void ExportTask::setProgressHook(ProgressHook h) {
  QMutexLocker lock(&hook_mutex);
  hook() = std::move(h);
}

void ExportTask::run(QWidget* parent, const QString& what, Work work, Done done) {
  auto* dialog = new QProgressDialog(QObject::tr("Exporting the %1\u2026").arg(what),
                                     QObject::tr("Cancel"), 0, kSteps, parent);
  dialog->setObjectName(QStringLiteral("exportProgress"));
  dialog->setWindowTitle(QObject::tr("Export"));
  dialog->setMinimumDuration(500);
  dialog->setWindowModality(Qt::WindowModal);
  dialog->setAutoClose(false);
  dialog->setAutoReset(false);
  dialog->setValue(0);
  // Set by the dialog's Cancel (GUI thread), read by the work (pool thread).
  auto stop = std::make_shared<std::atomic<bool>>(false);
  QObject::connect(dialog, &QProgressDialog::canceled, dialog, [stop, dialog] {
    stop->store(true);
    dialog->setLabelText(QObject::tr("Cancelling\u2026"));
  });
  // A window closed while its export runs stops the export (no file is left either).
  QObject::connect(dialog, &QObject::destroyed, [stop] { stop->store(true); });
  QPointer<QProgressDialog> shown(dialog);  // read on the GUI thread only
  ProgressHook test_hook;
  {
    QMutexLocker lock(&hook_mutex);
    test_hook = hook();
  }
  auto last = std::make_shared<std::atomic<int>>(-1);
  const ProgressCallback progress = [stop, shown, last, test_hook, what](double fraction) {
    if (test_hook) test_hook(what, fraction);
    const int step = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * kSteps));
    if (last->exchange(step) != step) {
      QMetaObject::invokeMethod(
          qApp,
          [shown, step] {
            if (shown && !shown->wasCanceled()) shown->setValue(step);
          },
          Qt::QueuedConnection);
    }
    return !stop->load();
  };
  auto* watcher = new QFutureWatcher<Outcome>(dialog);
  QObject::connect(watcher, &QFutureWatcher<Outcome>::finished, dialog, [watcher, dialog, done] {
    const Outcome o = watcher->result();
    dialog->hide();
    dialog->deleteLater();
    done(o.error, o.cancelled);
  });
  watcher->setFuture(QtConcurrent::run([work = std::move(work), progress]() -> Outcome {
    const Status s = work(progress);
    if (s) return {};
    return {QString::fromStdString(s.error()), cancelled(s)};
  }));
}

}  // namespace lidarmap::app
