#include "session/source_spec.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "session/emulated_lms100_source.h"
#include "session/lms100_source.h"
#include "session/recording_source.h"

namespace lidarmap::session {

namespace {

std::string trimmed(const std::string& s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  const auto b = std::find_if(s.begin(), s.end(), not_space);
  const auto e = std::find_if(s.rbegin(), s.rend(), not_space).base();
  return b < e ? std::string(b, e) : std::string();
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool parsePort(const std::string& text, uint16_t& port) {
  if (text.empty() || text.size() > 5) return false;
  if (!std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); }))
    return false;
  const unsigned long v = std::stoul(text);
  if (v == 0 || v > 65535) return false;
  port = static_cast<uint16_t>(v);
  return true;
}

}  // namespace

std::string SourceSpec::text() const {
  if (kind == Kind::kEmulator) return kBuiltinEmulatorName;
  if (kind == Kind::kRecording) return kRecordingPrefix + path;
  const bool v6 = host.find(':') != std::string::npos;
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

Result<SourceSpec> parseSourceSpec(const std::string& input) {
  const std::string text = trimmed(input);
  const std::string l = lower(text);
  SourceSpec spec;
  if (l.empty() || l == kBuiltinEmulatorName || l == "emulator" || l == "builtin" ||
      l == "built-in") {
    spec.kind = SourceSpec::Kind::kEmulator;
    return spec;
  }
  const std::string prefix = kRecordingPrefix;
  if (l.compare(0, prefix.size(), prefix) == 0) {
    std::string path = text.substr(prefix.size());
    if (path.compare(0, 2, "//") == 0) path.erase(0, 2);  // file:///data/run.bag
    path = trimmed(path);
    if (path.empty())
      return Result<SourceSpec>::failure("\"" + text +
                                         "\": name the recording after file:, e.g. "
                                         "file:/data/run1.bag");
    return recordingSpec(path);
  }

  spec.kind = SourceSpec::Kind::kLms100;
  std::string host = text;
  std::string port_text;
  if (text.front() == '[') {  // [v6]:port or [v6]
    const std::size_t close = text.find(']');
    if (close == std::string::npos)
      return Result<SourceSpec>::failure("\"" + text + "\": missing ']' after the IPv6 address");
    host = text.substr(1, close - 1);
    const std::string rest = text.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':')
        return Result<SourceSpec>::failure("\"" + text + "\": expected ':PORT' after ']'");
      port_text = rest.substr(1);
      if (port_text.empty())
        return Result<SourceSpec>::failure("\"" + text + "\": the port after ':' is missing");
    }
  } else {
    const std::size_t colon = text.rfind(':');
    if (colon != std::string::npos) {
      if (text.find(':') != colon)
        return Result<SourceSpec>::failure(
            "\"" + text + "\": write an IPv6 address in brackets, e.g. [::1]:2111");
      host = text.substr(0, colon);
      port_text = text.substr(colon + 1);
      if (port_text.empty())
        return Result<SourceSpec>::failure("\"" + text + "\": the port after ':' is missing");
    }
  }
  if (host.empty())
    return Result<SourceSpec>::failure("\"" + text +
                                       "\": the host is missing (expected HOST:PORT)");
  if (std::any_of(host.begin(), host.end(), [](unsigned char c) { return std::isspace(c); }))
    return Result<SourceSpec>::failure("\"" + text + "\": a host name cannot contain spaces");
  spec.host = host;
  spec.port = kLms100DefaultPort;
  if (!port_text.empty() && !parsePort(port_text, spec.port))
    return Result<SourceSpec>::failure("\"" + text + "\": \"" + port_text +
                                       "\" is not a port (1..65535; the LMS100 uses 2111)");
  return spec;
}

SourceSpec recordingSpec(const std::string& path, double speed) {
  SourceSpec spec;
  spec.kind = SourceSpec::Kind::kRecording;
  spec.path = path;
  spec.speed = speed;
  return spec;
}

std::unique_ptr<ScanSource> makeSource(const SourceSpec& spec) {
  if (spec.kind == SourceSpec::Kind::kRecording) {
    RecordingSourceOptions o;
    o.speed = spec.speed;
    auto player = openRecordingSource(spec.path, o);
    if (!player) throw std::runtime_error(player.error());
    return std::move(player).value();
  }
  if (spec.kind == SourceSpec::Kind::kEmulator) {
    EmulatedSourceOptions o;
    o.world = spec.world;
    o.speed = spec.speed;
    return std::make_unique<EmulatedLms100Source>(std::move(o));
  }
  return std::make_unique<Lms100Source>(spec.host, spec.port);
}

}  // namespace lidarmap::session
