#include "sensor/cola_commands.h"

#include <cstdio>

#include "sensor/cola_tokenizer.h"

namespace lidarmap::sensor::cola {
namespace {

template <typename T>
Result<T> fail(std::string m) {
  return Result<T>::failure(std::move(m));
}

// Checks "type name" at the start of a reply and returns a tokenizer positioned after them.
// An sFA reply becomes the SOPAS error.
Result<Tokenizer> expectHead(std::string_view reply, std::string_view type, std::string_view name) {
  const std::string err = sopasError(reply);
  if (!err.empty()) return fail<Tokenizer>(err);
  Tokenizer t(reply);
  auto ty = t.token("command type");
  if (!ty) return fail<Tokenizer>(ty.error());
  auto nm = t.token("command name");
  if (!nm) return fail<Tokenizer>(nm.error());
  if (*ty != type || *nm != name) {
    return fail<Tokenizer>("expected '" + std::string(type) + " " + std::string(name) + "', got '" +
                           std::string(*ty) + " " + std::string(*nm) + "'");
  }
  return t;
}

Status trailing(const Tokenizer& t, std::string_view what) {
  if (!t.atEnd()) {
    return Status::failure(std::string(what) + ": unexpected trailing data '" +
                           std::string(t.rest().substr(0, 32)) + "'");
  }
  return Status::success();
}

}  // namespace

Result<CommandHead> commandHead(std::string_view payload) {
  Tokenizer t(payload);
  auto ty = t.token("command type");
  if (!ty) return fail<CommandHead>(ty.error());
  CommandHead h;
  h.type = std::string(*ty);
  if (h.type == "sFA") return h;
  auto nm = t.token("command name");
  if (!nm) return fail<CommandHead>(nm.error());
  h.name = std::string(*nm);
  return h;
}

std::string sopasErrorName(uint32_t code) {
  static const char* const kNames[] = {
      "OK",                          // 0
      "METHODIN_ACCESSDENIED",       // 1
      "METHODIN_UNKNOWNINDEX",       // 2
      "VARIABLE_UNKNOWNINDEX",       // 3
      "LOCALCONDITIONFAILED",        // 4
      "INVALID_DATA",                // 5
      "UNKNOWN_ERROR",               // 6
      "BUFFER_OVERFLOW",             // 7
      "BUFFER_UNDERFLOW",            // 8
      "ERROR_UNKNOWN_TYPE",          // 9
      "VARIABLE_WRITE_ACCESSDENIED", // A
      "UNKNOWN_CMD_FOR_NAMESERVER",  // B
      "UNKNOWN_COLA_COMMAND",        // C
      "METHODIN_SERVER_BUSY",        // D
      "FLEX_OUT_OF_BOUNDS",          // E
      "EVENTREG_UNKNOWNINDEX",       // F
      "COLA_A_VALUE_OVERFLOW",       // 10
      "COLA_A_INVALID_CHARACTER",    // 11
  };
  if (code < sizeof kNames / sizeof kNames[0]) return kNames[code];
  return "UNKNOWN(" + hex(code) + ")";
}

std::string sopasError(std::string_view payload) {
  if (payload.substr(0, 3) != "sFA") return {};
  Tokenizer t(payload);
  (void)t.token("type");
  auto code = t.integer("sFA code", 0, UINT32_MAX);
  if (!code) return "device error (sFA without a valid code: " + std::string(payload.substr(0, 40)) + ")";
  return "device error " + sopasErrorName(static_cast<uint32_t>(*code)) + " (sFA " +
         hex(static_cast<uint64_t>(*code)) + ")";
}

// ---- login ----
std::string encodeSetAccessMode(uint32_t level, uint32_t password) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%02X", level);
  std::string pw = hex(password);
  while (pw.size() < 8) pw.insert(0, "0");
  return std::string("sMN SetAccessMode ") + buf + " " + pw;
}

Result<bool> decodeSetAccessModeReply(std::string_view reply) {
  auto t = expectHead(reply, "sAN", "SetAccessMode");
  if (!t) return fail<bool>(t.error());
  auto v = t.value().integer("access result", 0, 1);
  if (!v) return fail<bool>(v.error());
  if (auto s = trailing(*t, "SetAccessMode"); !s) return fail<bool>(s.error());
  return *v == 1;
}

// ---- scan configuration ----
std::string encodeReadScanConfig() { return "sRN LMPscancfg"; }

namespace {
// freq sectors res start stop
Result<DeviceScanConfig> readScanFields(Tokenizer& t) {
  DeviceScanConfig c;
  auto f = t.u32("scan frequency");
  if (!f) return fail<DeviceScanConfig>(f.error());
  auto sectors = t.integer("number of sectors", 1, 4);
  if (!sectors) return fail<DeviceScanConfig>(sectors.error());
  auto r = t.u32("angular resolution");
  if (!r) return fail<DeviceScanConfig>(r.error());
  auto a = t.i32("start angle");
  if (!a) return fail<DeviceScanConfig>(a.error());
  auto b = t.i32("stop angle");
  if (!b) return fail<DeviceScanConfig>(b.error());
  c.frequency = *f;
  c.resolution = *r;
  c.start_angle = *a;
  c.stop_angle = *b;
  return c;
}
}  // namespace

Result<DeviceScanConfig> decodeScanConfigReply(std::string_view reply) {
  auto t = expectHead(reply, "sRA", "LMPscancfg");
  if (!t) return fail<DeviceScanConfig>(t.error());
  auto c = readScanFields(t.value());
  if (!c) return fail<DeviceScanConfig>("LMPscancfg: " + c.error());
  if (auto s = trailing(*t, "LMPscancfg"); !s) return fail<DeviceScanConfig>(s.error());
  return c;
}

std::string encodeSetScanConfig(const DeviceScanConfig& c) {
  return "sMN mLMPsetscancfg " + signedDecimal(c.frequency) + " +1 " + signedDecimal(c.resolution) +
         " " + signedDecimal(c.start_angle) + " " + signedDecimal(c.stop_angle);
}

Result<SetScanConfigReply> decodeSetScanConfigReply(std::string_view reply) {
  auto t = expectHead(reply, "sAN", "mLMPsetscancfg");
  if (!t) return fail<SetScanConfigReply>(t.error());
  auto e = t.value().integer("error code", 0, 5);
  if (!e) return fail<SetScanConfigReply>("mLMPsetscancfg: " + e.error());
  SetScanConfigReply r;
  r.error = static_cast<SetScanConfigError>(*e);
  auto c = readScanFields(t.value());
  if (!c) return fail<SetScanConfigReply>("mLMPsetscancfg: " + c.error());
  r.config = *c;
  if (auto s = trailing(*t, "mLMPsetscancfg"); !s) return fail<SetScanConfigReply>(s.error());
  return r;
}

// ---- scan data content ----
std::string encodeScanDataContent(const ScanDataContent& c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "sWN LMDscandatacfg %02X 00 %d %d 0 %02X 00 %d %d %d %d +%u",
                c.channel, c.remission ? 1 : 0, c.resolution, c.encoder, c.position ? 1 : 0,
                c.device_name ? 1 : 0, c.comment ? 1 : 0, c.time ? 1 : 0, c.output_interval);
  return buf;
}

Result<ScanDataContent> decodeScanDataContentRequest(std::string_view request) {
  auto t = expectHead(request, "sWN", "LMDscandatacfg");
  if (!t) return fail<ScanDataContent>(t.error());
  auto& k = t.value();
  ScanDataContent c;
  auto ch = k.integer("output channel", 0, 0xFF);
  auto ch2 = k.integer("output channel (2nd byte)", 0, 0xFF);
  auto rem = k.integer("remission", 0, 1);
  auto res = k.integer("remission resolution", 0, 1);
  auto unit = k.integer("unit", 0, 1);
  auto enc = k.integer("encoder", 0, 0xFF);
  auto enc2 = k.integer("encoder (2nd byte)", 0, 0xFF);
  auto pos = k.integer("position", 0, 1);
  auto name = k.integer("device name", 0, 1);
  auto com = k.integer("comment", 0, 1);
  auto tim = k.integer("time", 0, 1);
  auto iv = k.integer("output interval", 1, 50000);
  for (auto* r : {&ch, &ch2, &rem, &res, &unit, &enc, &enc2, &pos, &name, &com, &tim, &iv}) {
    if (!*r) return fail<ScanDataContent>("LMDscandatacfg: " + r->error());
  }
  c.channel = static_cast<uint32_t>(*ch);
  c.remission = *rem == 1;
  c.resolution = static_cast<uint32_t>(*res);
  c.encoder = static_cast<uint32_t>(*enc);
  c.position = *pos == 1;
  c.device_name = *name == 1;
  c.comment = *com == 1;
  c.time = *tim == 1;
  c.output_interval = static_cast<uint32_t>(*iv);
  if (auto s = trailing(k, "LMDscandatacfg"); !s) return fail<ScanDataContent>(s.error());
  return c;
}

Status decodeWriteReply(std::string_view reply, std::string_view variable) {
  auto t = expectHead(reply, "sWA", variable);
  if (!t) return Status::failure(t.error());
  return trailing(*t, std::string(variable));
}

// ---- output range ----
std::string encodeReadOutputRange() { return "sRN LMPoutputRange"; }

namespace {
Result<OutputRange> readRange(Tokenizer& t, const char* what) {
  auto n = t.integer("number of sectors", 1, 4);
  if (!n) return fail<OutputRange>(std::string(what) + ": " + n.error());
  auto r = t.u32("angular resolution");
  auto a = t.i32("start angle");
  auto b = t.i32("stop angle");
  if (!r) return fail<OutputRange>(std::string(what) + ": " + r.error());
  if (!a) return fail<OutputRange>(std::string(what) + ": " + a.error());
  if (!b) return fail<OutputRange>(std::string(what) + ": " + b.error());
  OutputRange o;
  o.resolution = *r;
  o.start_angle = *a;
  o.stop_angle = *b;
  if (auto s = trailing(t, what); !s) return fail<OutputRange>(s.error());
  return o;
}
}  // namespace

Result<OutputRange> decodeOutputRangeReply(std::string_view reply) {
  auto t = expectHead(reply, "sRA", "LMPoutputRange");
  if (!t) return fail<OutputRange>(t.error());
  return readRange(t.value(), "LMPoutputRange");
}

std::string encodeWriteOutputRange(const OutputRange& r) {
  return "sWN LMPoutputRange 1 " + hex(r.resolution) + " " + hexI32(r.start_angle) + " " +
         hexI32(r.stop_angle);
}

Result<OutputRange> decodeWriteOutputRangeRequest(std::string_view request) {
  auto t = expectHead(request, "sWN", "LMPoutputRange");
  if (!t) return fail<OutputRange>(t.error());
  return readRange(t.value(), "LMPoutputRange");
}

// ---- mean filter ----
std::string encodeMeanFilter(const MeanFilterConfig& m) {
  return "sWN LFPmeanfilter " + std::string(m.enabled ? "1" : "0") + " " +
         signedDecimal(m.scans) + " 0";
}

namespace {
Result<MeanFilterConfig> readMean(Tokenizer& t) {
  auto on = t.integer("mean filter on/off", 0, 1);
  if (!on) return fail<MeanFilterConfig>("LFPmeanfilter: " + on.error());
  auto n = t.integer("number of scans", 2, 100);
  if (!n) return fail<MeanFilterConfig>("LFPmeanfilter: " + n.error());
  auto r = t.integer("reserved", 0, 0xFF);
  if (!r) return fail<MeanFilterConfig>("LFPmeanfilter: " + r.error());
  if (auto s = trailing(t, "LFPmeanfilter"); !s) return fail<MeanFilterConfig>(s.error());
  MeanFilterConfig m;
  m.enabled = *on == 1;
  m.scans = static_cast<uint32_t>(*n);
  return m;
}
}  // namespace

Result<MeanFilterConfig> decodeMeanFilterRequest(std::string_view request) {
  auto t = expectHead(request, "sWN", "LFPmeanfilter");
  if (!t) return fail<MeanFilterConfig>(t.error());
  return readMean(t.value());
}

std::string encodeReadMeanFilter() { return "sRN LFPmeanfilter"; }

Result<MeanFilterConfig> decodeMeanFilterReply(std::string_view reply) {
  auto t = expectHead(reply, "sRA", "LFPmeanfilter");
  if (!t) return fail<MeanFilterConfig>(t.error());
  return readMean(t.value());
}

// ---- methods ----
std::string encodeWriteAll() { return "sMN mEEwriteall"; }
std::string encodeRun() { return "sMN Run"; }
std::string encodeStartMeasurement() { return "sMN LMCstartmeas"; }
std::string encodeStopMeasurement() { return "sMN LMCstopmeas"; }

Result<uint32_t> decodeMethodReply(std::string_view reply, std::string_view method) {
  auto t = expectHead(reply, "sAN", method);
  if (!t) return fail<uint32_t>(t.error());
  auto v = t.value().u32("result");
  if (!v) return fail<uint32_t>(std::string(method) + ": " + v.error());
  if (auto s = trailing(*t, method); !s) return fail<uint32_t>(s.error());
  return *v;
}

// ---- status and identity ----
std::string encodeReadStatus() { return "sRN STlms"; }

Result<DeviceStatus> decodeStatusReply(std::string_view reply) {
  auto t = expectHead(reply, "sRA", "STlms");
  if (!t) return fail<DeviceStatus>(t.error());
  auto& k = t.value();
  DeviceStatus s;
  auto st = k.integer("status", 0, 7);
  if (!st) return fail<DeviceStatus>("STlms: " + st.error());
  auto temp = k.integer("temperature flag", 0, 1);
  if (!temp) return fail<DeviceStatus>("STlms: " + temp.error());
  auto time = k.lengthString("time");
  if (!time) return fail<DeviceStatus>("STlms: " + time.error());
  auto date = k.lengthString("date");
  if (!date) return fail<DeviceStatus>("STlms: " + date.error());
  auto l1 = k.u32("LED1");
  auto l2 = k.u32("LED2");
  auto l3 = k.u32("LED3");
  if (!l1 || !l2 || !l3) return fail<DeviceStatus>("STlms: missing LED fields");
  if (auto r = trailing(k, "STlms"); !r) return fail<DeviceStatus>(r.error());
  s.state = static_cast<DeviceState>(*st);
  s.temperature_out_of_range = *temp == 1;
  s.time = *time;
  s.date = *date;
  s.led1 = *l1;
  s.led2 = *l2;
  s.led3 = *l3;
  return s;
}

std::string encodeDeviceIdent() { return "sRN DeviceIdent"; }

Result<DeviceIdent> decodeDeviceIdentReply(std::string_view reply) {
  auto t = expectHead(reply, "sRA", "DeviceIdent");
  if (!t) return fail<DeviceIdent>(t.error());
  auto name = t.value().lengthString("device name");
  if (!name) return fail<DeviceIdent>("DeviceIdent: " + name.error());
  auto ver = t.value().lengthString("firmware version");
  if (!ver) return fail<DeviceIdent>("DeviceIdent: " + ver.error());
  if (auto r = trailing(*t, "DeviceIdent"); !r) return fail<DeviceIdent>(r.error());
  return DeviceIdent{*name, *ver};
}

// ---- streaming ----
std::string encodeScanDataSubscription(bool on) {
  return std::string("sEN LMDscandata ") + (on ? "1" : "0");
}

Result<bool> decodeScanDataSubscriptionReply(std::string_view reply) {
  auto t = expectHead(reply, "sEA", "LMDscandata");
  if (!t) return fail<bool>(t.error());
  auto v = t.value().integer("subscription", 0, 1);
  if (!v) return fail<bool>("LMDscandata subscription: " + v.error());
  if (auto r = trailing(*t, "LMDscandata"); !r) return fail<bool>(r.error());
  return *v == 1;
}

std::string encodePollScan() { return "sRN LMDscandata"; }

// ---- replies (device side) ----
namespace reply {
std::string setAccessMode(bool ok) { return std::string("sAN SetAccessMode ") + (ok ? "1" : "0"); }
std::string scanConfig(const DeviceScanConfig& c) {
  return "sRA LMPscancfg " + hex(c.frequency) + " 1 " + hex(c.resolution) + " " +
         hexI32(c.start_angle) + " " + hexI32(c.stop_angle);
}
std::string setScanConfig(SetScanConfigError e, const DeviceScanConfig& c) {
  return "sAN mLMPsetscancfg " + hex(static_cast<uint32_t>(e)) + " " + hex(c.frequency) + " 1 " +
         hex(c.resolution) + " " + hexI32(c.start_angle) + " " + hexI32(c.stop_angle);
}
std::string writeAck(std::string_view variable) { return "sWA " + std::string(variable); }
std::string outputRange(const OutputRange& r) {
  return "sRA LMPoutputRange 1 " + hex(r.resolution) + " " + hexI32(r.start_angle) + " " +
         hexI32(r.stop_angle);
}
std::string meanFilter(const MeanFilterConfig& m) {
  return std::string("sRA LFPmeanfilter ") + (m.enabled ? "1" : "0") + " " + hex(m.scans) + " 0";
}
std::string method(std::string_view name, uint32_t code) {
  return "sAN " + std::string(name) + " " + hex(code);
}
std::string status(const DeviceStatus& s) {
  return "sRA STlms " + hex(static_cast<uint32_t>(s.state)) + " " +
         (s.temperature_out_of_range ? "1" : "0") + " " + lengthString(s.time) + " " +
         lengthString(s.date) + " " + hex(s.led1) + " " + hex(s.led2) + " " + hex(s.led3);
}
std::string deviceIdent(const DeviceIdent& d) {
  return "sRA DeviceIdent " + lengthString(d.name) + " " + lengthString(d.version);
}
std::string subscription(bool on) { return std::string("sEA LMDscandata ") + (on ? "1" : "0"); }
std::string error(uint32_t code) { return "sFA " + hex(code); }
}  // namespace reply

}  // namespace lidarmap::sensor::cola
