#include "mapping_worker.h"

#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QThreadPool>
#include <QTimer>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "io/map_file.h"
#include "session/costmap_export.h"
#include "session/edited_snapshot.h"
#include "session/recording_player.h"
#include "session/recording_source.h"
#include "session/sensor_control.h"

namespace lidarmap::app {

namespace {
constexpr qint64 kPublishIntervalMs = (1000 + MappingWorker::kMaxPublishHz - 1) /
                                      MappingWorker::kMaxPublishHz;  // 34 ms: at most 30 Hz
constexpr double kProgressStep = 0.02;  // report reading progress in steps of 2 %

std::mutex open_hook_mutex;
std::function<void(double)>& openHook() {
  static std::function<void(double)> hook;
  return hook;
}
}  // namespace

void MappingWorker::setOpenProgressHook(std::function<void(double fraction)> hook) {
  std::lock_guard<std::mutex> lock(open_hook_mutex);
  openHook() = std::move(hook);
}

void MappingWorker::registerMetaTypes() {
  static const int id = qRegisterMetaType<std::shared_ptr<const session::Snapshot>>(
      "std::shared_ptr<const lidarmap::session::Snapshot>");
  static const int sensor_id = qRegisterMetaType<std::shared_ptr<const sensor::ClientStatus>>(
      "std::shared_ptr<const lidarmap::sensor::ClientStatus>");
  (void)id;
  (void)sensor_id;
}

MappingWorker::MappingWorker(SourceFactory factory, QObject* parent)
    : QObject(parent),
      factory_(std::move(factory)),
      timer_(new QTimer(this)),
      open_pool_(new QThreadPool(this)) {
  open_pool_->setMaxThreadCount(1);
  registerMetaTypes();
  timer_->setInterval(0);
  connect(timer_, &QTimer::timeout, this, &MappingWorker::pump);
}

MappingWorker::~MappingWorker() {
  ++latest_request_;  // a recording being read stops reading
  open_pool_->waitForDone();
  timer_->stop();
  stopRecording();  // a recording in progress is closed and renamed into place
  session_.reset();  // stops the source and joins its threads
}

void MappingWorker::openRecordingAsync(const session::SourceSpec& spec, uint64_t request) {
  const QString path = QString::fromStdString(spec.path);
  emit openProgress(path, 0.0);
  const std::string file = spec.path;
  const double speed = spec.speed;
  std::function<void(double)> hook;
  {
    std::lock_guard<std::mutex> lock(open_hook_mutex);
    hook = openHook();
  }
  open_pool_->start([this, path, file, speed, request, hook] {
    session::RecordingSourceOptions o;
    o.speed = speed;
    double reported = -1.0;
    o.progress = [this, request, path, &reported, &hook](double fraction) {
      if (hook) hook(fraction);
      if (stale(request)) return false;
      if (fraction >= reported + kProgressStep || fraction >= 1.0) {
        reported = fraction;
        emit openProgress(path, fraction);  // queued to the window
      }
      return true;
    };
    auto player = std::make_shared<Result<std::unique_ptr<session::RecordingPlayer>>>(
        session::openRecordingSource(file, o));
    QMetaObject::invokeMethod(
        this, [this, path, request, player] { finishOpen(path, request, std::move(*player)); },
        Qt::QueuedConnection);
  });
}

void MappingWorker::finishOpen(const QString& path, uint64_t request,
                               Result<std::unique_ptr<session::RecordingPlayer>> player) {
  if (stale(request)) return;  // cancelled, or a newer request answers
  if (!player) {
    const QString message = QString::fromStdString(player.error());
    if (session_) {
      emit openFailed(path, message);  // the source that was open goes on
    } else {
      emit sourceFailed(message);
    }
    return;
  }
  startSession(std::move(player).value());
}

void MappingWorker::connectToSource(const session::SourceSpec& spec, uint64_t request) {
  if (stale(request)) return;  // a newer request is queued behind this one
  if (!factory_ && spec.kind == session::SourceSpec::Kind::kRecording) {
    openRecordingAsync(spec, request);
    return;
  }
  closeSession();  // its map is kept (retained_map_) until a new source has started
  std::unique_ptr<session::ScanSource> source;
  try {
    source = factory_ ? factory_(spec) : session::makeSource(spec);
  } catch (const std::exception& e) {
    if (stale(request)) return;  // cancelled for a newer request, which will answer
    emit sourceFailed(QString::fromStdString(e.what()));
    return;
  }
  if (!source) {
    emit sourceFailed(tr("No scan source for \"%1\"").arg(QString::fromStdString(spec.text())));
    return;
  }
  startSession(std::move(source));
}

void MappingWorker::startSession(std::unique_ptr<session::ScanSource> source) {
  closeSession();
  session_ = std::make_unique<session::MappingSession>(std::move(source), session_options_);
  const Status s = session_->start();
  publish(true);
  if (!s) {
    session_.reset();  // the map of the source before can still be saved
    emit sourceFailed(QString::fromStdString(s.error()));
    return;
  }
  retained_map_.reset();
  retained_snapshot_.reset();  // the new source makes a new map
  emit sourceStarted(QString::fromStdString(session_->snapshot()->source));
  reportRecordingIssues();
  serveSensor(true);
  timer_->start();
}

void MappingWorker::reportRecordingIssues() {
  session::RecordingPlayer* player = session_ ? session_->recordingPlayer() : nullptr;
  if (!player) return;
  const io::Recording& rec = player->recording();
  if (!rec.truncated && rec.skipped == 0) return;
  const QString name = QFileInfo(QString::fromStdString(rec.path)).fileName();
  QString text = rec.truncated ? tr("%1 is cut short: ").arg(name) : name + QStringLiteral(": ");
  text += tr("the %1 scans up to %2 s are loaded").arg(rec.scans.size()).arg(rec.duration(), 0,
                                                                            'f', 1);
  if (rec.skipped > 0) {
    text += tr("; %1 records could not be read and were skipped").arg(rec.skipped);
    if (!rec.issues.empty())
      text += tr(" (first, record or line %1: %2)")
                  .arg(rec.issues.front().line_or_record)
                  .arg(QString::fromStdString(rec.issues.front().message));
  }
  emit sourceWarning(text + QLatin1Char('.'));
}

bool MappingWorker::acceptOptions(const char* what, const Status& s) {
  if (s) return true;
  emit optionsRejected(
      tr("%1 not applied: %2").arg(QLatin1String(what), QString::fromStdString(s.error())));
  return false;
}

void MappingWorker::disconnectSource() {
  // Also without a session (e.g. a recording whose reading this request cancelled): the caller
  // learns that nothing is open.
  closeSession();
  emit sourceStopped();
}

void MappingWorker::closeSession() {
  timer_->stop();
  if (sensor_apply_.valid()) {
    sensor_apply_ = {};
    emit sensorApplied(false, tr("The source was closed before the device answered."), false);
  }
  if (sensor_published_) {
    sensor_published_ = false;
    emit sensorStatusReady(nullptr);
  }
  stopRecording();
  if (!session_) return;
  session_->stop();
  publish(true);  // the final counts and map, with the source's "disconnected" state
  retained_snapshot_ = session_->snapshot();
  retained_map_ = retained_snapshot_->map;
  session_.reset();
}

void MappingWorker::applySensorSettings(const sensor::DeviceSettings& settings) {
  session::SensorControl* sensor = session_ ? session_->sensorControl() : nullptr;
  if (!sensor) {
    emit sensorApplied(false, tr("The source is not an LMS100: there is no device to configure."),
                       settings.save_to_eeprom);
    return;
  }
  if (sensor_apply_.valid()) {
    emit sensorApplied(false, tr("The previous change is still being applied; try again when it "
                                 "is done."),
                       settings.save_to_eeprom);
    return;
  }
  if (settings.scan) {
    const sensor::SetScanConfigError e = sensor::validateScanConfig(*settings.scan);
    if (e != sensor::SetScanConfigError::kOk) {
      emit sensorApplied(false,
                         tr("Not sent: the LMS100 does not accept %1 (%2).")
                             .arg(QString::fromStdString(settings.scan->describe()),
                                  QString::fromStdString(sensor::describe(e))),
                         settings.save_to_eeprom);
      return;
    }
  }
  if (settings.mean_filter && settings.mean_filter->enabled &&
      (settings.mean_filter->scans < 2 || settings.mean_filter->scans > 100)) {
    emit sensorApplied(false, tr("Not sent: the device mean filter averages 2 to 100 scans."),
                       settings.save_to_eeprom);
    return;
  }
  sensor_apply_saves_ = settings.save_to_eeprom;
  sensor_apply_ = sensor->applySettings(settings);
}

void MappingWorker::startRecording(const QString& path) {
  if (recorder_) {
    emit recordingStopped(path, false, tr("Already recording to %1.").arg(recording_path_));
    return;
  }
  if (!session_) {
    emit recordingStopped(path, false, tr("Nothing to record: connect a source first."));
    return;
  }
  if (session_->recordingPlayer()) {
    emit recordingStopped(path, false,
                          tr("The source is a recording already; record a live source."));
    return;
  }
  // The format by the name: .mcap (File > Record's default) or .bag.
  auto writer = io::RecordingWriter::open(path.toStdString());
  if (!writer) {
    emit recordingStopped(path, false, QString::fromStdString(writer.error()));
    return;
  }
  recorder_ = std::move(writer).value();
  recording_path_ = path;
  // The device's configuration as the client read it, as lidarmap-cli record writes it.
  if (session::SensorControl* sensor = session_->sensorControl()) {
    const sensor::ClientStatus c = sensor->clientStatus();
    std::string text = c.config.describe() + ", mean filter " +
                       (c.mean_filter.enabled ? std::to_string(c.mean_filter.scans) + " scans"
                                              : std::string("off"));
    if (c.ident) text = c.ident->name + " " + c.ident->version + ": " + text;
    (void)recorder_->writeDeviceConfig(
        static_cast<double>(QDateTime::currentMSecsSinceEpoch()) / 1000.0, text);
  }
  io::RecordingWriter* rec = recorder_.get();
  session_->setScanTap([rec](const io::RecordedScan& r) {
    (void)rec->write(r);  // queued for the writer's thread; a full queue is counted, never waited for
  });
  since_recording_progress_.start();
  emit recordingStarted(path);
}

void MappingWorker::stopRecording() {
  if (!recorder_) return;
  if (session_) session_->setScanTap({});
  const Status closed = recorder_->close();
  const io::BagWriterStats st = recorder_->stats();
  recorder_.reset();
  const QString path = recording_path_;
  recording_path_.clear();
  if (!closed) {
    emit recordingStopped(path, false, QString::fromStdString(closed.error()));
    return;
  }
  QString message = tr("Recorded %1 scans to %2").arg(st.scans_written).arg(
      QDir::toNativeSeparators(path));
  if (st.scans_dropped > 0)
    message += tr(" (%1 scans dropped: the disk was too slow)").arg(st.scans_dropped);
  emit recordingStopped(path, true, message);
}

void MappingWorker::serveSensor(bool force) {
  if (recorder_ && since_recording_progress_.elapsed() >= 500) {
    since_recording_progress_.start();
    const io::BagWriterStats st = recorder_->stats();
    emit recordingProgress(st.scans_written, st.scans_dropped);
  }
  session::SensorControl* sensor = session_ ? session_->sensorControl() : nullptr;
  if (sensor_apply_.valid() &&
      sensor_apply_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    const Status s = sensor_apply_.get();
    sensor_apply_ = {};
    force = true;  // show the configuration read back at once
    if (s) {
      emit sensorApplied(true,
                         sensor_apply_saves_
                             ? tr("Applied and saved to the device: it starts with this "
                                  "configuration after a power-up.")
                             : tr("Applied (until the device is powered off; Save to device "
                                  "keeps it)."),
                         sensor_apply_saves_);
    } else {
      emit sensorApplied(false, QString::fromStdString(s.error()), sensor_apply_saves_);
    }
  }
  if (!sensor) {
    if (sensor_published_ || force) {
      sensor_published_ = false;
      emit sensorStatusReady(nullptr);
    }
    return;
  }
  if (!force && since_sensor_status_.isValid() &&
      since_sensor_status_.elapsed() < 1000 / kSensorStatusHz)
    return;
  since_sensor_status_.start();
  sensor_published_ = true;
  emit sensorStatusReady(std::make_shared<const sensor::ClientStatus>(sensor->clientStatus()));
}

void MappingWorker::setReplaySpeed(double speed) {
  if (!session_) return;
  if (session::RecordingPlayer* player = session_->recordingPlayer()) player->setSpeed(speed);
}

void MappingWorker::setReplayPaused(bool paused) {
  session::RecordingPlayer* player = session_ ? session_->recordingPlayer() : nullptr;
  if (!player) return;
  if (paused) {
    player->pause();
  } else {
    player->resume();
  }
}

void MappingWorker::stepReplay() {
  session::RecordingPlayer* player = session_ ? session_->recordingPlayer() : nullptr;
  if (!player) return;
  if (!player->paused()) player->pause();
  player->step();
}

void MappingWorker::seekReplay(quint64 index) {
  session::RecordingPlayer* player = session_ ? session_->recordingPlayer() : nullptr;
  if (!player) return;
  player->seekIndex(static_cast<std::size_t>(index));
  session_->resetMap();
  if (player->paused()) player->step();
  publish(true);
}

void MappingWorker::saveMap(const QString& yaml_path) {
  const QString shown = QDir::toNativeSeparators(yaml_path);
  Result<io::OccupancyMap> map = Result<io::OccupancyMap>::failure("");
  if (session_) {
    map = session_->currentMap();
  } else if (retained_map_) {
    map = session::cropToKnown(*retained_map_, session::kSavedMapMargin);
  } else {
    map = Result<io::OccupancyMap>::failure("nothing has been mapped yet");
  }
  if (!map) {
    emit mapSaved(yaml_path, false,
                  tr("There is no map to save: %1.").arg(QString::fromStdString(map.error())),
                  QSize(), 0.0);
    return;
  }
  const Status s = io::saveMap(*map, yaml_path.toStdString());
  const QSize cells(map->width, map->height);
  if (!s) {
    emit mapSaved(yaml_path, false, QString::fromStdString(s.error()), cells, map->resolution);
    return;
  }
  const QFileInfo info(yaml_path);
  emit mapSaved(yaml_path, true,
                tr("Saved the map (%1 \u00d7 %2 cells, %3 \u00d7 %4 m at %5 cm) to %6 and %7.pgm")
                    .arg(map->width)
                    .arg(map->height)
                    .arg(map->width * map->resolution, 0, 'f', 1)
                    .arg(map->height * map->resolution, 0, 'f', 1)
                    .arg(map->resolution * 100.0, 0, 'g', 3)
                    .arg(shown, info.completeBaseName()),
                cells, map->resolution);
}

void MappingWorker::resetMap() {
  retained_map_.reset();
  retained_snapshot_.reset();
  if (session_) {
    session_->resetMap();
    publish(true);
    return;
  }
  if (!last_published_ || (!last_published_->map && last_published_->trajectory->empty())) return;
  // No session: tell the viewers that the last map is gone.
  auto cleared = std::make_shared<session::Snapshot>(*last_published_);
  cleared->version = last_published_->version + 1;
  cleared->map = nullptr;
  cleared->has_pose = false;
  cleared->trajectory = session::emptyTrajectory();
  cleared->cloud = nullptr;
  cleared->mapper_counters = nullptr;
  cleared->particles = nullptr;
  cleared->best_particle = -1;
  last_published_ = cleared;
  since_publish_.start();
  emit snapshotReady(std::move(cleared));
}

void MappingWorker::setInflation(double inflation_radius, double cost_scaling_factor) {
  costmap::InflationOptions o = session_options_.costmap_params.inflation_layer;
  o.inflation_radius = inflation_radius;
  o.cost_scaling_factor = cost_scaling_factor;
  if (!acceptOptions("Inflation", costmap::validate(o))) return;
  session_options_.costmap_params.inflation_layer = o;
  if (session_) session_->setInflation(inflation_radius, cost_scaling_factor);
}

void MappingWorker::setScanFilter(const session::ScanFilterOptions& options) {
  if (!acceptOptions("Scan filter", session::validate(options))) return;
  session_options_.scan_filter = options;
  if (session_) {
    session_->setScanFilter(options);
    publish(true);
  }
}

void MappingWorker::setFootprint(const costmap::CostmapOptions& footprint) {
  costmap::CostmapOptions o = session_options_.costmap_params.costmap;
  o.footprint = footprint.footprint;
  o.robot_radius = footprint.robot_radius;
  o.footprint_padding = footprint.footprint_padding;
  if (!acceptOptions("Footprint", costmap::validate(o))) return;
  session_options_.costmap_params.costmap = o;
  if (session_) session_->setFootprint(o);
}

void MappingWorker::restartMapping(const session::MapperSettings& settings) {
  if (!acceptOptions("Mapper options", session::validate(settings))) return;
  session_options_.mappers = session::normalized(settings);
  retained_map_.reset();
  retained_snapshot_.reset();
  if (session_) {
    session_->restartMapping(session_options_.mappers);
    publish(true);
  }
}

void MappingWorker::pump() {
  if (!session_) {
    timer_->stop();
    return;
  }
  session_->step(kStepTimeout);
  serveSensor(false);
  if (session_->finished()) {
    publish(true);
    timer_->stop();
    session_->stop();
    retained_snapshot_ = session_->snapshot();
    retained_map_ = retained_snapshot_->map;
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

void MappingWorker::setEdits(std::shared_ptr<const edit::MapEdits> edits) {
  session_options_.edits = edits;
  if (session_) {
    session_->setEdits(std::move(edits));
    publish(true);
  } else if (retained_snapshot_) {
    // The source has finished: edit what it left (the costmap then is the edited map's alone).
    auto next = session::reeditSnapshot(*retained_snapshot_, std::move(edits),
                                        session_options_.costmap_params);
    if (!next) return;
    retained_snapshot_ = std::move(next).value();
    retained_map_ = retained_snapshot_->map;
    emit snapshotReady(retained_snapshot_);
  }
}

void MappingWorker::importStaticMap(const QString& yaml_path) {
  const auto loaded = io::loadMap(yaml_path.toStdString());
  if (!loaded) {
    emit staticMapImported(yaml_path, false, QString::fromStdString(loaded.error()));
    return;
  }
  auto map = std::make_shared<const io::OccupancyMap>(loaded->map);
  std::shared_ptr<const session::CostmapImages> preview;
  if (session_) {
    if (const Status s = session_->setStaticMap(map); !s) {
      emit staticMapImported(yaml_path, false, QString::fromStdString(s.error()));
      return;
    }
  } else {
    const auto c = session::costmapForStaticMap(session_options_.costmap_params, *map);
    if (!c) {
      emit staticMapImported(yaml_path, false, QString::fromStdString(c.error()));
      return;
    }
    preview = *c;
  }
  session_options_.static_map = map;
  QString message = tr("%1 (%2 \u00d7 %3 cells of %4 cm) is the static layer")
                        .arg(QFileInfo(yaml_path).fileName())
                        .arg(map->width)
                        .arg(map->height)
                        .arg(map->resolution * 100.0, 0, 'g', 3);
  for (const std::string& w : loaded->warnings) {
    message += QStringLiteral("; ") + QString::fromStdString(w);
    emit staticMapWarning(yaml_path, QString::fromStdString(w));
  }
  if (preview) {  // no session: publish the costmap of the map alone
    auto next = last_published_ ? std::make_shared<session::Snapshot>(*last_published_)
                                : std::make_shared<session::Snapshot>();
    if (!next->trajectory) next->trajectory = session::emptyTrajectory();
    next->version = (last_published_ ? last_published_->version : 0) + 1;
    next->costmap = preview;
    next->running = false;  // no source: the last scan stays a stale one
    next->source_status.connected = false;
    last_published_ = next;
    since_publish_.start();
    emit snapshotReady(std::move(next));
  }
  emit staticMapImported(yaml_path, true, message);
}

}  // namespace lidarmap::app
