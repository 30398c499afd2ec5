#include "session/recording_source.h"

#include "io/recording_io.h"

namespace lidarmap::session {

Result<std::unique_ptr<RecordingPlayer>> openRecordingSource(
    const std::string& path, const RecordingSourceOptions& options) {
  using R = Result<std::unique_ptr<RecordingPlayer>>;
  io::OpenOptions open;
  open.scan_topic = options.scan_topic;
  bool cancelled = false;
  if (options.progress) {
    open.progress = [&](double fraction) {
      cancelled = !options.progress(fraction);
      return !cancelled;
    };
  }
  Result<io::Recording> rec = io::openRecording(path, open);
  if (cancelled) return R::failure("opening " + path + " was cancelled");
  if (!rec) return R::failure(rec.error());
  if (rec->scans.empty()) {
    std::string why = path + ": the recording has no laser scans";
    if (rec->skipped > 0)
      why += " (" + std::to_string(rec->skipped) + " records could not be read" +
             (rec->issues.empty() ? std::string() : ", first: " + rec->issues.front().message) +
             ")";
    return R::failure(why);
  }
  if (rec->path.empty()) rec->path = path;
  auto shared = std::make_shared<const io::Recording>(std::move(rec).value());
  auto player = std::make_unique<RecordingPlayer>(std::move(shared), options.speed);
  player->setLoop(options.loop);
  return R(std::move(player));
}

}  // namespace lidarmap::session
