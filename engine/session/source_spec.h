#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/result.h"
#include "session/scan_source.h"

namespace lidarmap::session {

// Which scan source to open, as a user names it: "built-in emulator" (also "emulator", or empty),
// "HOST[:PORT]" of an LMS100 (port 2111 when omitted; IPv6 hosts in brackets, "[::1]:2111"), or
// "file:PATH" of a recording to replay (a ROS 1 bag or a CARMEN log; "file://PATH" too).
struct SourceSpec {
  enum class Kind { kEmulator, kLms100, kRecording };
  Kind kind = Kind::kEmulator;
  std::string host;           // kLms100 only
  uint16_t port = 2111;       // kLms100 only
  std::string world = "lab";  // kEmulator only: built-in world name or map yaml
  std::string path;           // kRecording only
  // kEmulator and kRecording: 1 = real time, 0 = as fast as possible (a recording clamps other
  // values to 0.1..1000).
  double speed = 1.0;

  // The text parseSourceSpec() reads back: "built-in emulator", "host:port" or "file:PATH".
  std::string text() const;
};

inline constexpr const char* kBuiltinEmulatorName = "built-in emulator";
inline constexpr uint16_t kLms100DefaultPort = 2111;
inline constexpr const char* kRecordingPrefix = "file:";

// Parses what the user typed; the error says what was expected.
Result<SourceSpec> parseSourceSpec(const std::string& text);

// A spec that replays the recording at `path`.
SourceSpec recordingSpec(const std::string& path, double speed = 1.0);

// Creates (does not start) the source a spec names. A recording is read here (see
// openRecordingSource); when it cannot be, this throws std::runtime_error with the reason.
std::unique_ptr<ScanSource> makeSource(const SourceSpec& spec);

}  // namespace lidarmap::session
