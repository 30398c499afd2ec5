#include "mapping_worker.h"

#include <QTimer>
#include <exception>
#include <utility>

namespace lidarmap::app {

namespace {
constexpr qint64 kPublishIntervalMs = (1000 + MappingWorker::kMaxPublishHz - 1) /
                                      MappingWorker::kMaxPublishHz;  // 34 ms: at most 30 Hz
}  // namespace

void MappingWorker::registerMetaTypes() {
  static const int id = qRegisterMetaType<std::shared_ptr<const session::Snapshot>>(
      "std::shared_ptr<const lidarmap::session::Snapshot>");
  (void)id;
}

MappingWorker::MappingWorker(SourceFactory factory, QObject* parent)
    : QObject(parent), factory_(std::move(factory)), timer_(new QTimer(this)) {
  registerMetaTypes();
  if (!factory_) factory_ = [](const session::SourceSpec& s) { return session::makeSource(s); };
  timer_->setInterval(0);
  connect(timer_, &QTimer::timeout, this, &MappingWorker::pump);
}

MappingWorker::~MappingWorker() {
  timer_->stop();
  session_.reset();  // stops the source and joins its threads
}

void MappingWorker::connectToSource(const session::SourceSpec& spec) {
  closeSession();
  std::unique_ptr<session::ScanSource> source;
  try {
    source = factory_(spec);
  } catch (const std::exception& e) {
    emit sourceFailed(QString::fromStdString(e.what()));
    return;
  }
  if (!source) {
    emit sourceFailed(tr("No scan source for \"%1\"").arg(QString::fromStdString(spec.text())));
    return;
  }
  session_ = std::make_unique<session::MappingSession>(std::move(source));
  const Status s = session_->start();
  publish(true);
  if (!s) {
    session_.reset();
    emit sourceFailed(QString::fromStdString(s.error()));
    return;
  }
  emit sourceStarted(QString::fromStdString(session_->snapshot()->source));
  timer_->start();
}

void MappingWorker::disconnectSource() {
  if (!session_) return;
  closeSession();
  emit sourceStopped();
}

void MappingWorker::closeSession() {
  timer_->stop();
  if (!session_) return;
  session_->stop();
  publish(true);  // the final counts, with the source's "disconnected" state
  session_.reset();
}

void MappingWorker::pump() {
  if (!session_) {
    timer_->stop();
    return;
  }
  session_->step(kStepTimeout);
  if (session_->finished()) {
    publish(true);
    timer_->stop();
    session_->stop();
    session_.reset();
    emit sourceStopped();
    return;
  }
  publish(false);
}

void MappingWorker::publish(bool force) {
  if (!session_) return;
  std::shared_ptr<const session::Snapshot> snap = session_->snapshot();
  if (snap == last_published_) return;
  if (!force && since_publish_.isValid() && since_publish_.elapsed() < kPublishIntervalMs) return;
  last_published_ = snap;
  since_publish_.start();
  emit snapshotReady(std::move(snap));
}

}  // namespace lidarmap::app
