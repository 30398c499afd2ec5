#pragma once

#include <QElapsedTimer>
#include <QMetaType>
#include <QObject>
#include <QString>
#include <chrono>
#include <functional>
#include <memory>

#include "session/mapping_session.h"
#include "session/scan_source.h"
#include "session/snapshot.h"
#include "session/source_spec.h"

class QTimer;

Q_DECLARE_METATYPE(std::shared_ptr<const lidarmap::session::Snapshot>)

namespace lidarmap::app {

// The thin QObject over the engine's MappingSession. It lives on its own QThread and is driven
// by queued calls (connectToSource, disconnectSource). While a source is open it steps the
// session from a zero-interval timer, each step waiting at most kStepTimeout for a scan, so
// queued commands are served within that time. It publishes the session's snapshots at most
// kMaxPublishHz times a second and only when they changed.
//
// Ownership: create it without a parent, moveToThread(), connect QThread::finished to
// deleteLater; stop with thread.quit(); thread.wait(). The destructor stops the source.
class MappingWorker : public QObject {
  Q_OBJECT

 public:
  using SourceFactory =
      std::function<std::unique_ptr<session::ScanSource>(const session::SourceSpec&)>;

  static constexpr int kMaxPublishHz = 30;
  static constexpr std::chrono::milliseconds kStepTimeout{10};

  // `factory` makes the source a spec names; the default is session::makeSource. Tests pass
  // their own to drive the window without a device.
  explicit MappingWorker(SourceFactory factory = {}, QObject* parent = nullptr);
  ~MappingWorker() override;

  // Registers the types that cross threads in signals. Called by the constructor; idempotent.
  static void registerMetaTypes();

 public slots:
  // Closes the current source, if any, and opens the one `spec` names. The latest call wins.
  void connectToSource(const lidarmap::session::SourceSpec& spec);
  void disconnectSource();

 signals:
  void snapshotReady(std::shared_ptr<const lidarmap::session::Snapshot> snapshot);
  void sourceStarted(QString description);
  void sourceFailed(QString message);  // start() failed; the source is closed again
  void sourceStopped();                // disconnected, or the source finished

 private slots:
  void pump();

 private:
  void publish(bool force);
  void closeSession();

  SourceFactory factory_;
  std::unique_ptr<session::MappingSession> session_;
  QTimer* timer_ = nullptr;  // child: moves to the worker's thread with it
  QElapsedTimer since_publish_;
  // Held so that its address cannot be reused by a newer snapshot: compared by identity.
  std::shared_ptr<const session::Snapshot> last_published_;
};

}  // namespace lidarmap::app
