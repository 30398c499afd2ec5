#include "mapping_worker.h"

#include <QDir>
#include <QFileInfo>
#include <QTimer>
#include <exception>
#include <stdexcept>
#include <utility>

#include "io/map_file.h"
#include "session/costmap_export.h"
#include "session/recording_player.h"
#include "session/recording_source.h"

namespace lidarmap::app {

namespace {
constexpr qint64 kPublishIntervalMs = (1000 + MappingWorker::kMaxPublishHz - 1) /
                                      MappingWorker::kMaxPublishHz;  // 34 ms: at most 30 Hz
constexpr double kProgressStep = 0.02;  // report reading progress in steps of 2 %
}  // namespace

void MappingWorker::registerMetaTypes() {
  static const int id = qRegisterMetaType<std::shared_ptr<const session::Snapshot>>(
      "std::shared_ptr<const lidarmap::session::Snapshot>");
  (void)id;
}

MappingWorker::MappingWorker(SourceFactory factory, QObject* parent)
    : QObject(parent), factory_(std::move(factory)), timer_(new QTimer(this)) {
  registerMetaTypes();
  timer_->setInterval(0);
  connect(timer_, &QTimer::timeout, this, &MappingWorker::pump);
}

MappingWorker::~MappingWorker() {
  timer_->stop();
  session_.reset();  // stops the source and joins its threads
}

std::unique_ptr<session::ScanSource> MappingWorker::makeDefaultSource(
    const session::SourceSpec& spec, uint64_t request) {
  if (spec.kind != session::SourceSpec::Kind::kRecording) return session::makeSource(spec);
  const QString path = QString::fromStdString(spec.path);
  session::RecordingSourceOptions o;
  o.speed = spec.speed;
  double reported = -1.0;
  o.progress = [this, request, path, &reported](double fraction) {
    if (stale(request)) return false;
    if (fraction >= reported + kProgressStep || fraction >= 1.0) {
      reported = fraction;
      emit openProgress(path, fraction);
    }
    return true;
  };
  emit openProgress(path, 0.0);
  auto player = session::openRecordingSource(spec.path, o);
  if (!player) throw std::runtime_error(player.error());
  return std::move(player).value();
}

void MappingWorker::connectToSource(const session::SourceSpec& spec, uint64_t request) {
  if (stale(request)) return;  // a newer request is queued behind this one
  closeSession();
  retained_map_.reset();  // the new source starts a new map
  std::unique_ptr<session::ScanSource> source;
  try {
    source = factory_ ? factory_(spec) : makeDefaultSource(spec, request);
  } catch (const std::exception& e) {
    if (stale(request)) return;  // cancelled for a newer request, which will answer
    emit sourceFailed(QString::fromStdString(e.what()));
    return;
  }
  if (!source) {
    emit sourceFailed(tr("No scan source for \"%1\"").arg(QString::fromStdString(spec.text())));
    return;
  }
  session_ = std::make_unique<session::MappingSession>(std::move(source), session_options_);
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
  // Also without a session (e.g. a recording whose reading this request cancelled): the caller
  // learns that nothing is open.
  closeSession();
  emit sourceStopped();
}

void MappingWorker::closeSession() {
  timer_->stop();
  if (!session_) return;
  session_->stop();
  publish(true);  // the final counts and map, with the source's "disconnected" state
  retained_map_ = session_->snapshot()->map;
  session_.reset();
}

void MappingWorker::setReplaySpeed(double speed) {
  if (!session_) return;
  if (session::RecordingPlayer* player = session_->recordingPlayer()) player->setSpeed(speed);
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
  cleared->mapper_stats = slam::HectorStats{};
  last_published_ = cleared;
  since_publish_.start();
  emit snapshotReady(std::move(cleared));
}

void MappingWorker::setInflation(double inflation_radius, double cost_scaling_factor) {
  costmap::InflationOptions o = session_options_.costmap_params.inflation_layer;
  o.inflation_radius = inflation_radius;
  o.cost_scaling_factor = cost_scaling_factor;
  if (!costmap::validate(o)) return;
  session_options_.costmap_params.inflation_layer = o;
  if (session_) session_->setInflation(inflation_radius, cost_scaling_factor);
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
    retained_map_ = session_->snapshot()->map;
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
  for (const std::string& w : loaded->warnings)
    message += QStringLiteral("; ") + QString::fromStdString(w);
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
