#include "message_hints.h"

#include <QCoreApplication>
#include <QRegularExpression>
#include <QStringList>

namespace lidarmap::app {

namespace {

// A rule: the problem is `kind` when the lower-case text contains one of `any` (and, when `all`
// is set, also that), and the source is `source` (empty: any source). The first rule that
// matches wins, so the specific ones come first.
struct Rule {
  ProblemKind kind;
  const char* source;
  std::initializer_list<const char*> any;
  const char* all = nullptr;
};

const Rule kRules[] = {
    {ProblemKind::kCancelled, "", {"was cancelled", "cancelled"}},
    // Operating-system causes, whatever the source.
    {ProblemKind::kPermissionDenied, "", {"permission denied", "operation not permitted"}},
    {ProblemKind::kDiskFull, "", {"no space left", "disk quota"}},
    {ProblemKind::kReadOnlyFileSystem, "", {"read-only file system"}},
    // The sensor link (lms100_client, tcp_socket).
    {ProblemKind::kConnectionRefused, "", {"connection refused"}},
    {ProblemKind::kConnectionTimedOut, "", {"timed out"}, "connect"},
    {ProblemKind::kHostNotFound, "", {"cannot resolve"}},
    {ProblemKind::kNetworkUnreachable, "", {"no route to host", "network is unreachable"}},
    {ProblemKind::kLoginRefused, "", {"login refused", "login:"}},
    {ProblemKind::kMalformedTelegrams,
     "",
     {"rejected scan", "could not be decoded", "malformed telegram"}},
    {ProblemKind::kScannerSilent,
     "",
     {"stopped answering", "no scan for", "no reply to", "no scan within"}},
    {ProblemKind::kLinkLost,
     "",
     {"link lost", "connection reset", "broken pipe", "connection lost"}},
    {ProblemKind::kConfigurationRejected,
     "Sensor",
     {"does not accept", "set scan configuration", "not sent"}},
    // Recordings (io/recording_io, ros_bag_reader, carmen_log_reader, recording_source).
    {ProblemKind::kRecordingNotLive, "Recording", {"is a recording already", "nothing to record"}},
    {ProblemKind::kRecordingTruncated, "Recording", {"cut short", "truncated"}},
    {ProblemKind::kRecordingSkippedRecords, "Recording", {"could not be read", "skipped"}},
    {ProblemKind::kRecordingSeveralTopics, "Recording", {"several laserscan topics"}},
    {ProblemKind::kRecordingNoScans,
     "Recording",
     {"no laser scans", "no sensor_msgs/laserscan", "no readable laserscan", "empty file"}},
    {ProblemKind::kFolderMissing, "Export", {"no such file", "does not exist", "cannot create"}},
    {ProblemKind::kFileMissing, "", {"no such file", "file not found", "cannot open"}},
    {ProblemKind::kFolderMissing, "", {"does not exist", "cannot create"}},
    {ProblemKind::kRecordingUnreadable,
     "Recording",
     {"cannot read", "not a", "unsupported", "malformed", "invalid", "do not decode"}},
    // Map files (io/map_file).
    {ProblemKind::kMapYamlInvalid, "", {"key '", "malformed yaml", "yaml at line"}},
    {ProblemKind::kMapImageInvalid, "", {"image"}, "map"},
    {ProblemKind::kNothingToExport,
     "",
     {"no map yet", "no costmap", "no point cloud", "nothing has been mapped", "no map to save"}},
    {ProblemKind::kInvalidOptions, "Mapping", {""}},
};

QString tr(const char* text) { return QCoreApplication::translate("MessageHints", text); }

// The first 'quoted' name in `text` (the YAML key the map loader names), or "".
QString quotedName(const QString& text) {
  static const QRegularExpression quoted(QStringLiteral("key '([^']+)'"));
  const auto m = quoted.match(text);
  return m.hasMatch() ? m.captured(1) : QString();
}

}  // namespace

ProblemKind classifyProblem(const QString& source, const QString& text) {
  const QString t = text.toLower();
  for (const Rule& r : kRules) {
    if (*r.source && source != QLatin1String(r.source)) continue;
    if (r.all && !t.contains(QLatin1String(r.all))) continue;
    for (const char* needle : r.any) {
      if (t.contains(QLatin1String(needle))) return r.kind;
    }
  }
  return ProblemKind::kUnknown;
}

QString problemHint(ProblemKind kind, const QString& text) {
  switch (kind) {
    case ProblemKind::kUnknown:
      return {};
    case ProblemKind::kCancelled:
      return tr("Nothing was changed.");
    case ProblemKind::kConnectionRefused:
      return tr(
          "Nothing listens there: check the scanner's IP address and that port 2111 is "
          "reachable (the LMS100's factory default is 192.168.0.1:2111), and that the "
          "scanner has finished starting up.");
    case ProblemKind::kConnectionTimedOut:
      return tr(
          "No answer from that address: check the Ethernet cable and that this computer "
          "is on the scanner's subnet (192.168.0.x for the factory default), and that no "
          "firewall blocks TCP port 2111.");
    case ProblemKind::kHostNotFound:
      return tr(
          "The host name is unknown: enter the scanner's IP address as HOST:PORT, e.g. "
          "192.168.0.1:2111.");
    case ProblemKind::kNetworkUnreachable:
      return tr(
          "This computer has no route to that address: give its network interface an "
          "address on the scanner's subnet (e.g. 192.168.0.10/24 for a scanner at "
          "192.168.0.1).");
    case ProblemKind::kLinkLost:
      return tr(
          "The connection to the scanner dropped; LidarMap reconnects by itself. If it "
          "keeps happening, check the cable, the switch and the scanner's power.");
    case ProblemKind::kScannerSilent:
      return tr(
          "The scanner is connected but sends nothing: after a configuration change it "
          "needs up to 30 s to settle; otherwise check its status LEDs (red: device "
          "error) and that no other program has stopped its measurement.");
    case ProblemKind::kLoginRefused:
      return tr(
          "The scanner refused the authorised-client login: another tool (SOPAS ET) may "
          "have changed its password; reset it there or use the factory password.");
    case ProblemKind::kMalformedTelegrams:
      return tr(
          "Telegrams that did not decode were skipped and counted (the status bar's "
          "dropped figure shows scans lost). Many of them point to a bad link or another "
          "program sending commands to the scanner on port 2111.");
    case ProblemKind::kConfigurationRejected:
      return tr(
          "Choose a combination the LMS100 accepts (25 Hz with 0.25\u00b0 or 0.5\u00b0, "
          "50 Hz with 0.5\u00b0; angles within \u221245\u00b0\u2026225\u00b0) and apply "
          "again.");
    case ProblemKind::kFileMissing:
      return tr(
          "Check the path: the file may have been moved, renamed or be on a drive that "
          "is not mounted.");
    case ProblemKind::kPermissionDenied:
      return tr(
          "You may not write or read there: choose a folder you own (e.g. in your home "
          "folder) or change the folder's permissions.");
    case ProblemKind::kDiskFull:
      return tr(
          "The disk is full: free some space or choose a folder on another drive. "
          "Nothing half-written was left behind.");
    case ProblemKind::kReadOnlyFileSystem:
      return tr("That drive is mounted read-only: choose a folder on a writable drive.");
    case ProblemKind::kFolderMissing:
      return tr("The folder does not exist or cannot be created: choose another one.");
    case ProblemKind::kRecordingTruncated:
      return tr(
          "The recording was cut short (the recorder stopped or crashed): the scans up to "
          "where it ends are loaded; the rest is lost.");
    case ProblemKind::kRecordingSkippedRecords:
      return tr(
          "The records that could not be read were skipped; the others are replayed. "
          "`lidarmap-cli info FILE` lists what was skipped and why.");
    case ProblemKind::kRecordingSeveralTopics:
      return tr(
          "The bag has several LaserScan topics: choose one with "
          "`lidarmap-cli replay --topic` or record one topic only.");
    case ProblemKind::kRecordingNoScans:
      return tr(
          "The file holds no laser scans LidarMap can use (sensor_msgs/LaserScan in a ROS "
          "2 or ROS 1 bag, or FLASER/ROBOTLASER1/RAWLASER lines in a CARMEN log); "
          "`lidarmap-cli info FILE` shows what it contains.");
    case ProblemKind::kRecordingUnreadable:
      return tr(
          "The file is neither a ROS 2 bag (MCAP, SQLite), a ROS 1 bag nor a CARMEN log, or it is damaged; "
          "`lidarmap-cli info FILE` says what it finds.");
    case ProblemKind::kRecordingNotLive:
      return tr(
          "Only a live source (an LMS100 or the built-in emulator) can be recorded: "
          "connect one first.");
    case ProblemKind::kMapYamlInvalid: {
      const QString key = quotedName(text);
      if (!key.isEmpty()) {
        return tr("Fix the key '%1' in the map's YAML file (map_server keys: image, resolution, "
                  "origin, negate, occupied_thresh, free_thresh, mode).")
            .arg(key);
      }
      return tr(
          "Fix the map's YAML file at the place named above (map_server keys: image, "
          "resolution, origin, negate, occupied_thresh, free_thresh, mode).");
    }
    case ProblemKind::kMapImageInvalid:
      return tr(
          "The image the YAML names must be a PGM or PNG next to it (or at the path the "
          "`image` key gives); check that it exists and opens in an image viewer.");
    case ProblemKind::kNothingToExport:
      return tr("There is nothing to write yet: connect a source or open a recording first.");
    case ProblemKind::kInvalidOptions:
      return tr(
          "The change was not applied: mapping goes on with the previous options. Use a "
          "value within the range named above.");
  }
  return {};
}

QString hintFor(const QString& source, const QString& text) {
  return problemHint(classifyProblem(source, text), text);
}

}  // namespace lidarmap::app
