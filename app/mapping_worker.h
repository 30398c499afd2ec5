#pragma once

#include <QElapsedTimer>
#include <QMetaType>
#include <QObject>
#include <QSize>
#include <QString>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>

#include "io/ros_bag_writer.h"
#include "sensor/lms100_client.h"
#include "session/map_image.h"
#include "session/mapping_session.h"
#include "session/recording_player.h"
#include "session/scan_source.h"
#include "session/snapshot.h"
#include "session/source_spec.h"

class QThreadPool;
class QTimer;

Q_DECLARE_METATYPE(std::shared_ptr<const lidarmap::session::Snapshot>)
Q_DECLARE_METATYPE(std::shared_ptr<const lidarmap::sensor::ClientStatus>)

namespace lidarmap::app {

// The thin QObject over the engine's MappingSession. It lives on its own QThread and is driven
// by queued calls (connectToSource, disconnectSource, saveMap, ...). While a source is open it
// steps the session from a zero-interval timer, each step waiting at most kStepTimeout for a
// scan, so queued commands are served within that time. It publishes the session's snapshots at
// most kMaxPublishHz times a second and only when they changed.
//
// After a source is closed (or a recording ends) the session goes, but its last map stays, so
// that it can still be saved; opening the next source starts a new map.
//
// Ownership: create it without a parent, moveToThread(), connect QThread::finished to
// deleteLater; stop with thread.quit(); thread.wait(). The destructor stops the source.
class MappingWorker : public QObject {
  Q_OBJECT

 public:
  using SourceFactory =
      std::function<std::unique_ptr<session::ScanSource>(const session::SourceSpec&)>;

  static constexpr int kMaxPublishHz = 30;
  static constexpr int kSensorStatusHz = 2;  // sensorStatusReady while an LMS100 source is open
  static constexpr std::chrono::milliseconds kStepTimeout{10};

  // `factory` makes the source a spec names; the default is session::makeSource, except that it
  // reads recordings off the worker's thread with progress reports, can be cancelled (see
  // newRequest) and keeps the current source going until the recording is read. Tests pass
  // their own to drive the window without a device.
  explicit MappingWorker(SourceFactory factory = {}, QObject* parent = nullptr);
  ~MappingWorker() override;

  // For tests: called on the reading thread with every progress report of a recording being
  // opened, before the request is looked at (e.g. to hold the reading part-way until the test
  // has pressed Cancel). Empty: none.
  static void setOpenProgressHook(std::function<void(double fraction)> hook);

  // Registers the types that cross threads in signals. Called by the constructor; idempotent.
  static void registerMetaTypes();

  // Options of the sessions opened from now on. Call before the worker starts, or on its thread.
  void setSessionOptions(const session::SessionOptions& options) { session_options_ = options; }
  const session::SessionOptions& sessionOptions() const { return session_options_; }

  // Any thread: announces a new connect/open/disconnect request and returns its number, to pass
  // to connectToSource. A recording still being read for an older request stops reading, and an
  // older request not yet served is skipped.
  uint64_t newRequest() { return ++latest_request_; }

 public slots:
  // Closes the current source, if any, and opens the one `spec` names. The latest call wins.
  // `request` is the number newRequest() gave for it (0: not cancellable).
  void connectToSource(const lidarmap::session::SourceSpec& spec, uint64_t request = 0);
  void disconnectSource();
  // The speed of the recording being replayed (1 = real time, <= 0 = as fast as possible).
  void setReplaySpeed(double speed);
  // The recording being replayed: pause or play on; one scan while paused; go to scan `index`.
  // A seek restarts the map at the new place (the mapper needs consecutive scans) and, while
  // paused, plays the scan there so that it shows.
  void setReplayPaused(bool paused);
  void stepReplay();
  void seekReplay(quint64 index);
  // Saves the map so far (or that of the source closed last) as a map_server YAML + PGM at
  // `yaml_path`; answers with mapSaved.
  void saveMap(const QString& yaml_path);
  // Forgets the map and the trajectory; the source goes on and mapping starts afresh.
  void resetMap();
  // New inflation_radius (m) and cost_scaling_factor (1/m): the current session applies them at
  // its next costmap update, and the sessions opened later start with them. Invalid values
  // (the inflation layer's validate) change nothing and are answered with optionsRejected.
  void setInflation(double inflation_radius, double cost_scaling_factor);
  // The software range gate and mean filter: the current session applies them from its next
  // scan, later sessions start with them. Invalid options: optionsRejected.
  void setScanFilter(const lidarmap::session::ScanFilterOptions& options);
  // The robot footprint (CostmapOptions' footprint, robot_radius, footprint_padding) for the
  // costmap of the current session (no restart) and of later ones. Invalid values: optionsRejected.
  void setFootprint(const lidarmap::costmap::CostmapOptions& footprint);
  // A mapper and options for every mapper (e.g. map_resolution, particles): the current session
  // restarts mapping with them (a new map from the next scan; the source goes on), later
  // sessions start with them. Invalid settings (session::validate): optionsRejected.
  void restartMapping(const lidarmap::session::MapperSettings& settings);
  // Loads the map_server map at `yaml_path` and makes it the costmap's static layer, for the
  // current session and the ones opened later (instead of the live map). Without a session the
  // costmap of the map alone is published, so it can be inspected without a sensor. Answers
  // with staticMapImported.
  void importStaticMap(const QString& yaml_path);
  // New map edits for the session (and every session after it); null: none.
  void setEdits(std::shared_ptr<const lidarmap::edit::MapEdits> edits);
  // Sends new device settings to the LMS100 source (live or emulated) without waiting: the
  // client applies them on its streaming thread and the answer comes as sensorApplied. Refused
  // (with sensorApplied false) without such a source, while another change is being applied,
  // or for a scan configuration the LMS100 does not accept.
  void applySensorSettings(const lidarmap::sensor::DeviceSettings& settings);
  // Records the scans of the open live source (LMS100 or emulator) as a ROS 1 bag at `path`
  // (written as PATH.active, renamed at the end), until stopRecording, the source closing or
  // the worker's end. Answers with recordingStarted, or recordingStopped with ok false.
  void startRecording(const QString& path);
  void stopRecording();

 signals:
  void snapshotReady(std::shared_ptr<const lidarmap::session::Snapshot> snapshot);
  void sourceStarted(QString description);
  void sourceFailed(QString message);  // start() failed; the source is closed again
  // Reading the recording at `path` failed while another source is open: that one goes on as
  // before (no sourceFailed then; without an open source the answer is sourceFailed).
  void openFailed(QString path, QString message);
  // Something the user should know about the source that opened (a recording cut short, records
  // skipped); it plays all the same.
  void sourceWarning(QString message);
  // A change of options was refused (invalid values): nothing changed; `message` says why.
  void optionsRejected(QString message);
  // A map imported as the static layer loaded, but with something to know (the loader's
  // warnings, e.g. free_thresh reading map_saver's unknown grey as free); one signal each,
  // before staticMapImported.
  void staticMapWarning(QString yaml_path, QString message);
  void sourceStopped();                // disconnected, or the source finished
  // Reading a recording: `fraction` 0..1 of `path`.
  void openProgress(QString path, double fraction);
  // The answer to saveMap: `message` says what was written, or why nothing was. `cells` and
  // `resolution` (m) describe the saved grid.
  void mapSaved(QString yaml_path, bool ok, QString message, QSize cells, double resolution);
  // The answer to importStaticMap.
  void staticMapImported(QString yaml_path, bool ok, QString message);
  // The LMS100 client's status, at most kSensorStatusHz times a second while the source is a
  // configurable LMS100; null when the source is not one (or closed).
  void sensorStatusReady(std::shared_ptr<const lidarmap::sensor::ClientStatus> status);
  // The answer to applySensorSettings; `saved` when the settings were also written to EEPROM.
  void sensorApplied(bool ok, QString message, bool saved);
  void recordingStarted(QString path);
  // Scans written so far and dropped (the disk could not keep up), about twice a second.
  void recordingProgress(quint64 scans, quint64 dropped);
  // The recording ended: `message` says what was written (or why it failed).
  void recordingStopped(QString path, bool ok, QString message);

 private slots:
  void pump();

 private:
  // Reads a recording on open_pool_ while the current source goes on; finishOpen takes over on
  // the worker's thread.
  void openRecordingAsync(const session::SourceSpec& spec, uint64_t request);
  void finishOpen(const QString& path, uint64_t request,
                  Result<std::unique_ptr<session::RecordingPlayer>> player);
  // Opens a session on `source` (closing the current one) and answers sourceStarted/Failed.
  void startSession(std::unique_ptr<session::ScanSource> source);
  void reportRecordingIssues();
  // Emits optionsRejected for a failed validate(); true when `s` is fine.
  bool acceptOptions(const char* what, const Status& s);
  bool stale(uint64_t request) const { return request != 0 && request != latest_request_; }
  void publish(bool force);
  void closeSession();
  // Sends the sensor status when due (or `force`d) and answers a finished apply.
  void serveSensor(bool force);

  SourceFactory factory_;  // empty: session::makeSource, recordings via openRecordingAsync
  session::SessionOptions session_options_;
  std::unique_ptr<session::MappingSession> session_;
  // The map of the session closed last (saved on request until a new source opens).
  std::shared_ptr<const session::MapImage> retained_map_;
  // The finished session's last snapshot (what map edits apply to until a new source starts).
  std::shared_ptr<const session::Snapshot> retained_snapshot_;
  QTimer* timer_ = nullptr;  // child: moves to the worker's thread with it
  QElapsedTimer since_publish_;
  // Held so that its address cannot be reused by a newer snapshot: compared by identity.
  std::shared_ptr<const session::Snapshot> last_published_;
  std::atomic<uint64_t> latest_request_{0};
  QThreadPool* open_pool_ = nullptr;  // child (moves with the worker): reads recordings
  // An applySensorSettings under way (valid() while it is).
  std::future<Status> sensor_apply_;
  bool sensor_apply_saves_ = false;
  QElapsedTimer since_sensor_status_;
  bool sensor_published_ = false;  // the last sensorStatusReady was non-null
  std::unique_ptr<io::RecordingWriter> recorder_;  // while recording
  QString recording_path_;
  QElapsedTimer since_recording_progress_;
};

}  // namespace lidarmap::app
