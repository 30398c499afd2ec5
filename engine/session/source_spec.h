#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/result.h"
#include "session/scan_source.h"

namespace lidarmap::session {

// Which scan source to open, as a user names it: "built-in emulator" (also "emulator", or empty)
// or "HOST[:PORT]" of an LMS100 (port 2111 when omitted; IPv6 hosts in brackets, "[::1]:2111").
struct SourceSpec {
  enum class Kind { kEmulator, kLms100 };
  Kind kind = Kind::kEmulator;
  std::string host;           // kLms100 only
  uint16_t port = 2111;       // kLms100 only
  std::string world = "lab";  // kEmulator only: built-in world name or map yaml
  double speed = 1.0;         // kEmulator only

  // The text parseSourceSpec() reads back: "built-in emulator" or "host:port".
  std::string text() const;
};

inline constexpr const char* kBuiltinEmulatorName = "built-in emulator";
inline constexpr uint16_t kLms100DefaultPort = 2111;

// Parses what the user typed; the error says what was expected.
Result<SourceSpec> parseSourceSpec(const std::string& text);

// Creates (does not start) the source a spec names.
std::unique_ptr<ScanSource> makeSource(const SourceSpec& spec);

}  // namespace lidarmap::session
