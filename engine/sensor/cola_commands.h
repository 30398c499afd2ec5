#pragma once

#include <string>
#include <string_view>

#include "common/result.h"
#include "sensor/lms100_types.h"

// Encoders and decoders for the CoLa-A commands LidarMap uses. Requests are payloads without
// STX/ETX (wrap them with cola::frame). Decoders take a reply payload and return a typed value or
// a message naming what was wrong; an "sFA <code>" reply decodes to the SOPAS error name.
namespace lidarmap::sensor::cola {

// The method or variable a payload addresses: "sAN SetAccessMode 1" -> type "sAN", name
// "SetAccessMode".
struct CommandHead {
  std::string type;  // sRN sRA sWN sWA sMN sAN sEN sEA sSN sFA
  std::string name;
};
Result<CommandHead> commandHead(std::string_view payload);

// The SOPAS error name for an sFA code (1 -> "METHODIN_ACCESSDENIED"), "UNKNOWN(<hex>)" else.
std::string sopasErrorName(uint32_t code);
// "sFA 5" -> "device error INVALID_DATA (sFA 5)"; empty when the payload is not sFA.
std::string sopasError(std::string_view payload);

// Login: access level 3 ("authorised client", password F4724744) or 4 (service, 81BE23AA).
inline constexpr uint32_t kPasswordAuthorisedClient = 0xF4724744;
inline constexpr uint32_t kPasswordService = 0x81BE23AA;
std::string encodeSetAccessMode(uint32_t level = 3, uint32_t password = kPasswordAuthorisedClient);
Result<bool> decodeSetAccessModeReply(std::string_view reply);  // true = accepted

// Scan configuration.
std::string encodeReadScanConfig();  // sRN LMPscancfg
Result<DeviceScanConfig> decodeScanConfigReply(std::string_view reply);
std::string encodeSetScanConfig(const DeviceScanConfig& c);  // sMN mLMPsetscancfg (signed decimal)
struct SetScanConfigReply {
  SetScanConfigError error = SetScanConfigError::kOk;
  DeviceScanConfig config;  // what the device reports afterwards
};
Result<SetScanConfigReply> decodeSetScanConfigReply(std::string_view reply);

// Scan data content (RSSI on/off etc.).
std::string encodeScanDataContent(const ScanDataContent& c);  // sWN LMDscandatacfg
Result<ScanDataContent> decodeScanDataContentRequest(std::string_view request);
Status decodeWriteReply(std::string_view reply, std::string_view variable);  // sWA <variable>

// Output range.
std::string encodeReadOutputRange();
Result<OutputRange> decodeOutputRangeReply(std::string_view reply);
std::string encodeWriteOutputRange(const OutputRange& r);
Result<OutputRange> decodeWriteOutputRangeRequest(std::string_view request);

// Device mean filter: sWN LFPmeanfilter <0|1> +<2..100> 0.
std::string encodeMeanFilter(const MeanFilterConfig& m);
Result<MeanFilterConfig> decodeMeanFilterRequest(std::string_view request);
std::string encodeReadMeanFilter();  // sRN LFPmeanfilter
Result<MeanFilterConfig> decodeMeanFilterReply(std::string_view reply);

// Methods answered "sAN <name> <code>".
std::string encodeWriteAll();          // sMN mEEwriteall -> sAN mEEwriteall 1
std::string encodeRun();               // sMN Run -> sAN Run 1
std::string encodeStartMeasurement();  // sMN LMCstartmeas -> sAN LMCstartmeas 0
std::string encodeStopMeasurement();   // sMN LMCstopmeas -> sAN LMCstopmeas 0
// The numeric result of an "sAN <method> <n>" reply.
Result<uint32_t> decodeMethodReply(std::string_view reply, std::string_view method);

// Status and identity.
std::string encodeReadStatus();  // sRN STlms
Result<DeviceStatus> decodeStatusReply(std::string_view reply);
std::string encodeDeviceIdent();  // sRN DeviceIdent
Result<DeviceIdent> decodeDeviceIdentReply(std::string_view reply);

// Streaming subscription: sEN LMDscandata 1|0 -> sEA LMDscandata 1|0.
std::string encodeScanDataSubscription(bool on);
Result<bool> decodeScanDataSubscriptionReply(std::string_view reply);
std::string encodePollScan();  // sRN LMDscandata

// Reply builders the emulator uses (the device's side of each exchange).
namespace reply {
std::string setAccessMode(bool ok);
std::string scanConfig(const DeviceScanConfig& c);
std::string setScanConfig(SetScanConfigError e, const DeviceScanConfig& c);
std::string writeAck(std::string_view variable);  // sWA <variable>
std::string outputRange(const OutputRange& r);
std::string meanFilter(const MeanFilterConfig& m);
std::string method(std::string_view name, uint32_t code);
std::string status(const DeviceStatus& s);
std::string deviceIdent(const DeviceIdent& d);
std::string subscription(bool on);
std::string error(uint32_t code);  // sFA <hex code>
}  // namespace reply

}  // namespace lidarmap::sensor::cola
