#include "sensor/scan_data_telegram.h"

#include <algorithm>
#include <cmath>

#include "geometry/pose2d.h"
#include "sensor/cola_commands.h"
#include "sensor/cola_tokenizer.h"

namespace lidarmap::sensor::cola {
namespace {

using R = Result<ScanDataTelegram>;

bool validContent(std::string_view c) {
  return c.size() == 5 && (c.substr(0, 4) == "DIST" || c.substr(0, 4) == "RSSI") && c[4] >= '1' &&
         c[4] <= '5';
}

std::string readChannels(Tokenizer& t, std::vector<Channel>& out, uint32_t max_value,
                         const char* kind) {
  auto n = t.integer(kind, 0, 5);
  if (!n) return n.error();
  out.resize(static_cast<std::size_t>(*n));
  for (auto& ch : out) {
    auto content = t.token("channel content");
    if (!content) return content.error();
    if (!validContent(*content)) {
      return std::string("channel content must be DIST1..5 or RSSI1..5, got '") +
             std::string(content->substr(0, 16)) + "'";
    }
    ch.content = std::string(*content);
    auto scale = t.hexFloat("scale factor");
    if (!scale) return scale.error();
    auto offset = t.hexFloat("scale offset");
    if (!offset) return offset.error();
    auto start = t.i32("start angle");
    if (!start) return start.error();
    auto step = t.integer("angular step", 0, 0xFFFF);
    if (!step) return step.error();
    auto count = t.integer("number of values", 0, 0xFFFF);
    if (!count) return count.error();
    if (*count > static_cast<int64_t>(kMaxBeams)) {
      return ch.content + ": " + std::to_string(*count) + " values declared, more than the " +
             std::to_string(kMaxBeams) + " an LMS1xx sends";
    }
    if (!std::isfinite(*scale) || *scale <= 0.0f) return ch.content + ": scale factor is not a positive number";
    if (!std::isfinite(*offset)) return ch.content + ": scale offset is not a number";
    ch.scale_factor = *scale;
    ch.scale_offset = *offset;
    ch.start_angle = *start;
    ch.angular_step = static_cast<uint32_t>(*step);
    ch.values.resize(static_cast<std::size_t>(*count));
    for (std::size_t i = 0; i < ch.values.size(); ++i) {
      auto v = t.token("value");
      if (!v) {
        return ch.content + ": telegram ends after " + std::to_string(i) + " of " +
               std::to_string(ch.values.size()) + " values (truncated)";
      }
      auto num = parseNumber(*v);
      if (!num || *num < 0 || *num > max_value) {
        return ch.content + ": value " + std::to_string(i) + " '" + std::string(v->substr(0, 12)) +
               "' is not a number in 0.." + std::to_string(max_value);
      }
      ch.values[i] = static_cast<uint32_t>(*num);
    }
  }
  return {};
}

void writeChannels(std::string& s, const std::vector<Channel>& chans) {
  s += ' ';
  s += hex(chans.size());
  for (const auto& ch : chans) {
    s += ' ';
    s += ch.content;
    s += ' ';
    s += hexFloat(ch.scale_factor);
    s += ' ';
    s += hexFloat(ch.scale_offset);
    s += ' ';
    s += hexI32(ch.start_angle);
    s += ' ';
    s += hex(ch.angular_step);
    s += ' ';
    s += hex(ch.values.size());
    for (uint32_t v : ch.values) {
      s += ' ';
      s += hex(v);
    }
  }
}

}  // namespace

const Channel* ScanDataTelegram::distance() const {
  for (const auto& c : channels16)
    if (c.content.rfind("DIST", 0) == 0) return &c;
  for (const auto& c : channels8)
    if (c.content.rfind("DIST", 0) == 0) return &c;
  return nullptr;
}

const Channel* ScanDataTelegram::remission() const {
  for (const auto& c : channels16)
    if (c.content.rfind("RSSI", 0) == 0) return &c;
  for (const auto& c : channels8)
    if (c.content.rfind("RSSI", 0) == 0) return &c;
  return nullptr;
}

Result<ScanDataTelegram> decodeScanData(std::string_view payload) {
  Tokenizer t(payload);
  ScanDataTelegram d;
  auto type = t.token("command type");
  if (!type) return R::failure(type.error());
  if (*type == "sFA") return R::failure("device answered an error instead of a scan: " + sopasError(payload));
  if (*type != "sSN" && *type != "sRA") {
    return R::failure("not a scan telegram: command type '" + std::string(type->substr(0, 8)) + "'");
  }
  d.command_type = std::string(*type);
  auto name = t.token("command name");
  if (!name) return R::failure(name.error());
  if (*name != "LMDscandata") {
    return R::failure("not a scan telegram: '" + std::string(name->substr(0, 24)) + "'");
  }
  struct U32Field {
    uint32_t* dst;
    const char* what;
    uint32_t max;
  };
  const U32Field header[] = {
      {&d.version, "version number", 0xFFFF},
      {&d.device_number, "device number", 0xFFFF},
      {&d.serial_number, "serial number", 0xFFFFFFFF},
      {&d.device_status[0], "device status", 0xFF},
      {&d.device_status[1], "device status", 0xFF},
      {&d.telegram_counter, "telegram counter", 0xFFFF},
      {&d.scan_counter, "scan counter", 0xFFFF},
      {&d.time_since_startup_us, "time since start-up", 0xFFFFFFFF},
      {&d.time_of_transmission_us, "time of transmission", 0xFFFFFFFF},
      {&d.input_status[0], "input status", 0xFF},
      {&d.input_status[1], "input status", 0xFF},
      {&d.output_status[0], "output status", 0xFF},
      {&d.output_status[1], "output status", 0xFF},
      {&d.reserved, "reserved byte", 0xFFFF},
      {&d.scan_frequency, "scan frequency", 0xFFFFFFFF},
      {&d.measurement_frequency, "measurement frequency", 0xFFFFFFFF},
  };
  for (const auto& f : header) {
    auto v = t.integer(f.what, 0, f.max);
    if (!v) return R::failure(v.error());
    *f.dst = static_cast<uint32_t>(*v);
  }
  auto encoders = t.integer("number of encoders", 0, 3);
  if (!encoders) return R::failure(encoders.error());
  d.encoders.resize(static_cast<std::size_t>(*encoders));
  for (auto& e : d.encoders) {
    auto p = t.u32("encoder position");
    if (!p) return R::failure(p.error());
    auto s = t.integer("encoder speed", 0, 0xFFFF);
    if (!s) return R::failure(s.error());
    e.position = *p;
    e.speed = static_cast<uint32_t>(*s);
  }
  if (auto e = readChannels(t, d.channels16, 0xFFFF, "number of 16-bit channels"); !e.empty()) {
    return R::failure(e);
  }
  // Truncated telegrams from some loggers end after the 16-bit channels: the remaining blocks are
  // mandatory in the protocol, so their absence is reported.
  if (auto e = readChannels(t, d.channels8, 0xFF, "number of 8-bit channels"); !e.empty()) {
    return R::failure(e);
  }
  auto pos = t.integer("position flag", 0, 1);
  if (!pos) return R::failure(pos.error());
  if (*pos == 1) {
    PositionBlock p;
    float* fields[] = {&p.x, &p.y, &p.z, &p.x_rot, &p.y_rot, &p.z_rot};
    for (float* f : fields) {
      auto v = t.hexFloat("position value");
      if (!v) return R::failure(v.error());
      *f = *v;
    }
    auto rt = t.integer("rotation type", 0, 0xFF);
    if (!rt) return R::failure(rt.error());
    p.rotation_type = static_cast<uint32_t>(*rt);
    d.position = p;
  }
  auto nameflag = t.integer("device name flag", 0, 1);
  if (!nameflag) return R::failure(nameflag.error());
  if (*nameflag == 1) {
    auto s = t.lengthString("device name");
    if (!s) return R::failure(s.error());
    if (s->size() > 16) return R::failure("device name longer than 16 characters");
    d.device_name = *s;
  }
  auto commentflag = t.integer("comment flag", 0, 1);
  if (!commentflag) return R::failure(commentflag.error());
  if (*commentflag == 1) {
    auto s = t.lengthString("comment");
    if (!s) return R::failure(s.error());
    if (s->size() > 128) return R::failure("comment longer than 128 characters");
    d.comment = *s;
  }
  auto timeflag = t.integer("time flag", 0, 1);
  if (!timeflag) return R::failure(timeflag.error());
  if (*timeflag == 1) {
    TimeBlock tb;
    const U32Field fields[] = {{&tb.year, "year", 0xFFFF},     {&tb.month, "month", 12},
                               {&tb.day, "day", 31},           {&tb.hour, "hour", 23},
                               {&tb.minute, "minute", 59},     {&tb.second, "second", 60},
                               {&tb.microsecond, "microseconds", 999999}};
    for (const auto& f : fields) {
      auto v = t.integer(f.what, 0, f.max);
      if (!v) return R::failure(v.error());
      *f.dst = static_cast<uint32_t>(*v);
    }
    d.time = tb;
  }
  // The event flag is sometimes left out by older firmware; accept its absence.
  if (!t.atEnd()) {
    auto eventflag = t.integer("event flag", 0, 1);
    if (!eventflag) return R::failure(eventflag.error());
    if (*eventflag == 1) {
      EventBlock ev;
      auto ty = t.token("event type");
      if (!ty) return R::failure(ty.error());
      ev.type = std::string(*ty);
      auto ep = t.u32("event encoder position");
      if (!ep) return R::failure(ep.error());
      auto et = t.u32("event time");
      if (!et) return R::failure(et.error());
      auto ea = t.i32("event angle");
      if (!ea) return R::failure(ea.error());
      ev.encoder_position = *ep;
      ev.time_us = *et;
      ev.angular_position = *ea;
      d.event = ev;
    }
  }
  if (!t.atEnd()) {
    return R::failure("unexpected data after the last block: '" +
                      std::string(t.rest().substr(0, 24)) + "'");
  }
  return d;
}

std::string validate(const ScanDataTelegram& t, const OutputRange* expected) {
  const Channel* dist = t.distance();
  if (!dist) return "no DIST channel";
  if (dist->values.empty() || dist->values.size() > kMaxBeams) {
    return "DIST count " + std::to_string(dist->values.size()) + " outside 1.." + std::to_string(kMaxBeams);
  }
  if (dist->angular_step == 0) return "angular step is 0";
  if (const Channel* rssi = t.remission(); rssi && rssi->values.size() != dist->values.size()) {
    return "RSSI count " + std::to_string(rssi->values.size()) + " differs from DIST count " +
           std::to_string(dist->values.size());
  }
  if (expected) {
    if (dist->angular_step != expected->resolution) {
      return "angular step " + std::to_string(dist->angular_step) + " differs from the configured " +
             std::to_string(expected->resolution);
    }
    const int64_t span = static_cast<int64_t>(expected->stop_angle) - expected->start_angle;
    // Rounded: real devices report the range a few 1/10000 deg short (-449997 for -450000).
    const int64_t res = expected->resolution;
    const int64_t want = (span + res / 2) / res + 1;
    if (static_cast<int64_t>(dist->values.size()) != want) {
      return "DIST count " + std::to_string(dist->values.size()) + " differs from the " +
             std::to_string(want) + " of the configured range";
    }
  }
  return {};
}

std::string encodeScanData(const ScanDataTelegram& d) {
  std::string s;
  std::size_t n = 0;
  for (const auto& c : d.channels16) n += c.values.size();
  s.reserve(128 + n * 4);
  s += d.command_type;
  s += " LMDscandata";
  const uint32_t header[] = {d.version,          d.device_number,          d.serial_number,
                             d.device_status[0], d.device_status[1],       d.telegram_counter,
                             d.scan_counter,     d.time_since_startup_us,  d.time_of_transmission_us,
                             d.input_status[0],  d.input_status[1],        d.output_status[0],
                             d.output_status[1], d.reserved,               d.scan_frequency,
                             d.measurement_frequency};
  for (uint32_t v : header) {
    s += ' ';
    s += hex(v);
  }
  s += ' ';
  s += hex(d.encoders.size());
  for (const auto& e : d.encoders) {
    s += ' ' + hex(e.position) + ' ' + hex(e.speed);
  }
  writeChannels(s, d.channels16);
  writeChannels(s, d.channels8);
  if (d.position) {
    const auto& p = *d.position;
    s += " 1";
    for (float f : {p.x, p.y, p.z, p.x_rot, p.y_rot, p.z_rot}) s += ' ' + hexFloat(f);
    s += ' ' + hex(p.rotation_type);
  } else {
    s += " 0";
  }
  if (d.device_name) {
    s += " 1 " + lengthString(*d.device_name);
  } else {
    s += " 0";
  }
  if (d.comment) {
    s += " 1 " + lengthString(*d.comment);
  } else {
    s += " 0";
  }
  if (d.time) {
    const auto& t = *d.time;
    s += " 1";
    for (uint32_t v : {t.year, t.month, t.day, t.hour, t.minute, t.second, t.microsecond}) {
      s += ' ' + hex(v);
    }
  } else {
    s += " 0";
  }
  if (d.event) {
    const auto& e = *d.event;
    s += " 1 " + e.type + ' ' + hex(e.encoder_position) + ' ' + hex(e.time_us) + ' ' +
         hexI32(e.angular_position);
  } else {
    s += " 0";
  }
  return s;
}

LaserScan toLaserScan(const ScanDataTelegram& t) {
  LaserScan scan;
  scan.scan_counter = t.scan_counter;
  scan.telegram_counter = t.telegram_counter;
  scan.device_stamp = t.time_since_startup_us * 1e-6;
  scan.scan_time = t.scan_frequency > 0 ? static_cast<float>(100.0 / t.scan_frequency) : 0.0f;
  scan.time_increment =
      t.measurement_frequency > 0 ? static_cast<float>(1.0 / (t.measurement_frequency * 100.0)) : 0.0f;
  const Channel* dist = t.distance();
  if (!dist) return scan;
  scan.angle_min = static_cast<float>(degToRad(dist->start_angle / 10000.0 - 90.0));
  scan.angle_increment = static_cast<float>(degToRad(dist->angular_step / 10000.0));
  scan.ranges.resize(dist->values.size());
  const double k = dist->scale_factor * 0.001;
  const double off = dist->scale_offset * 0.001;
  for (std::size_t i = 0; i < dist->values.size(); ++i) {
    const uint32_t v = dist->values[i];
    scan.ranges[i] = v == 0 ? 0.0f : static_cast<float>(v * k + off);
  }
  if (const Channel* rssi = t.remission(); rssi && rssi->values.size() == dist->values.size()) {
    scan.intensities.resize(rssi->values.size());
    for (std::size_t i = 0; i < rssi->values.size(); ++i) {
      scan.intensities[i] = static_cast<float>(rssi->values[i] * rssi->scale_factor + rssi->scale_offset);
    }
  }
  return scan;
}

ScanDataTelegram telegramFromScan(const LaserScan& scan, uint32_t serial_number, uint32_t telegram_counter,
                                  uint32_t scan_counter, uint32_t device_time_us) {
  ScanDataTelegram t;
  t.serial_number = serial_number;
  t.telegram_counter = telegram_counter & 0xFFFF;
  t.scan_counter = scan_counter & 0xFFFF;
  t.time_since_startup_us = device_time_us;
  const double period = scan.scan_time > 0 ? scan.scan_time : 0.02;
  t.time_of_transmission_us = device_time_us + static_cast<uint32_t>(period * 0.8e6);
  t.output_status[0] = 7;
  t.scan_frequency = static_cast<uint32_t>(std::lround(100.0 / period));
  Channel d;
  d.content = "DIST1";
  d.start_angle = static_cast<int32_t>(std::lround((radToDeg(scan.angle_min) + 90.0) * 10000.0));
  d.angular_step = static_cast<uint32_t>(std::lround(radToDeg(scan.angle_increment) * 10000.0));
  d.values.reserve(scan.size());
  for (float v : scan.ranges) {
    const bool ret = v > 0.0f && std::isfinite(v);
    d.values.push_back(ret ? static_cast<uint32_t>(std::min(std::lround(v * 1000.0), 0xFFFFl)) : 0u);
  }
  t.channels16.push_back(std::move(d));
  if (scan.intensities.size() == scan.size() && !scan.intensities.empty()) {
    Channel r = t.channels16[0];
    r.content = "RSSI1";
    for (std::size_t i = 0; i < r.values.size(); ++i) {
      const float v = scan.intensities[i];
      r.values[i] = std::isfinite(v) ? static_cast<uint32_t>(std::clamp(std::lround(v), 0l, 0xFFFFl)) : 0u;
    }
    t.channels16.push_back(std::move(r));
  }
  t.device_name = std::string("not defined");
  return t;
}

}  // namespace lidarmap::sensor::cola
