#include "sensor/cola_commands.h"

#include <gtest/gtest.h>

#include "testing/test_data.h"

namespace lidarmap::sensor::cola {
namespace {

TEST(ColaCommands, LoginRequestAndReplies) {
  EXPECT_EQ(encodeSetAccessMode(), "sMN SetAccessMode 03 F4724744");
  EXPECT_EQ(encodeSetAccessMode(4, kPasswordService), "sMN SetAccessMode 04 81BE23AA");
  EXPECT_TRUE(*decodeSetAccessModeReply("sAN SetAccessMode 1"));
  EXPECT_FALSE(*decodeSetAccessModeReply("sAN SetAccessMode 0"));
  EXPECT_FALSE(decodeSetAccessModeReply("sAN SetAccessMode 2").ok());
  EXPECT_FALSE(decodeSetAccessModeReply("sAN Run 1").ok());
}

TEST(ColaCommands, RealReplies) {
  // Replies of a real LMS111 (SICK's capture, converted to CoLa-A; see tests/data/README.md).
  const auto lines = testing::readLines(testing::testDataPath("sick/lms111_replies_cola_a.txt"));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_TRUE(*decodeSetAccessModeReply(lines[0]));
  auto range = decodeOutputRangeReply(lines[2]);
  ASSERT_TRUE(range.ok()) << range.error();
  EXPECT_EQ(range->resolution, 5000u);
  EXPECT_EQ(range->start_angle, -449997);  // the device's quirk: not exactly -450000
  EXPECT_EQ(range->stop_angle, 2249997);
}

TEST(ColaCommands, ScanConfigReadDecodesDocumentedReplies) {
  auto c = decodeScanConfigReply("sRA LMPscancfg 1388 1 1388 FFF92230 225510");
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_EQ(c->frequency, 5000u);
  EXPECT_EQ(c->resolution, 5000u);
  EXPECT_EQ(c->start_angle, -450000);
  EXPECT_EQ(c->stop_angle, 2250000);
  EXPECT_EQ(c->beamCount(), 541);
  auto d = decodeScanConfigReply("sRA LMPscancfg 9C4 1 9C4 FFF92230 225510");
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->beamCount(), 1081);
  // The LMS500 manual's example: 50 Hz, 0.5 deg, -5..185 deg.
  auto e = decodeScanConfigReply("sRA LMPscancfg 1388 1 1388 FFFF3CB0 1C3A90");
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->start_angle, -50000);
  EXPECT_EQ(e->stop_angle, 1850000);
  EXPECT_FALSE(decodeScanConfigReply("sRA LMPscancfg 1388 1 1388 FFF92230").ok());
  EXPECT_FALSE(decodeScanConfigReply("sRA LMPscancfg 1388 1 1388 FFF92230 225510 7").ok());
}

TEST(ColaCommands, SetScanConfigUsesSignedDecimalAndDecodesEveryErrorCode) {
  DeviceScanConfig c;
  c.frequency = 2500;
  c.resolution = 2500;
  EXPECT_EQ(encodeSetScanConfig(c), "sMN mLMPsetscancfg +2500 +1 +2500 -450000 +2250000");
  auto ok = decodeSetScanConfigReply("sAN mLMPsetscancfg 0 1388 1 1388 FFF92230 225510");
  ASSERT_TRUE(ok.ok()) << ok.error();
  EXPECT_EQ(ok->error, SetScanConfigError::kOk);
  EXPECT_EQ(ok->config.frequency, 5000u);
  const char* expected[] = {"no error",
                            "invalid scan frequency",
                            "invalid angular resolution",
                            "invalid combination of scan frequency and angular resolution",
                            "invalid scan area (start/stop angle)",
                            "other error"};
  for (int code = 0; code <= 5; ++code) {
    auto r = decodeSetScanConfigReply("sAN mLMPsetscancfg " + std::to_string(code) +
                                      " 9C4 1 9C4 FFF92230 225510");
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(static_cast<int>(r->error), code);
    EXPECT_EQ(describe(r->error), expected[code]);
  }
  EXPECT_FALSE(decodeSetScanConfigReply("sAN mLMPsetscancfg 6 9C4 1 9C4 FFF92230 225510").ok());
}

TEST(ColaCommands, ValidateScanConfigMatchesTheLms100) {
  DeviceScanConfig c;
  EXPECT_EQ(validateScanConfig(c), SetScanConfigError::kOk);  // 50 Hz, 0.5 deg
  c.frequency = 2500;
  c.resolution = 2500;
  EXPECT_EQ(validateScanConfig(c), SetScanConfigError::kOk);  // 25 Hz, 0.25 deg
  c.resolution = 5000;
  EXPECT_EQ(validateScanConfig(c), SetScanConfigError::kOk);  // 25 Hz, 0.5 deg
  c.frequency = 5000;
  c.resolution = 2500;
  EXPECT_EQ(validateScanConfig(c), SetScanConfigError::kInvalidFrequencyAndResolution);
  c.frequency = 3000;
  c.resolution = 5000;
  EXPECT_EQ(validateScanConfig(c), SetScanConfigError::kInvalidFrequency);
  c.frequency = 5000;
  c.resolution = 1000;
  EXPECT_EQ(validateScanConfig(c), SetScanConfigError::kInvalidResolution);
  c.resolution = 5000;
  c.start_angle = -500000;
  EXPECT_EQ(validateScanConfig(c), SetScanConfigError::kInvalidScanArea);
}

TEST(ColaCommands, ScanDataContentRoundTrip) {
  ScanDataContent c;
  EXPECT_EQ(encodeScanDataContent(c), "sWN LMDscandatacfg 01 00 0 1 0 00 00 0 0 0 0 +1");
  c.remission = true;
  EXPECT_EQ(encodeScanDataContent(c), "sWN LMDscandatacfg 01 00 1 1 0 00 00 0 0 0 0 +1");
  auto d = decodeScanDataContentRequest(encodeScanDataContent(c));
  ASSERT_TRUE(d.ok()) << d.error();
  EXPECT_TRUE(d->remission);
  EXPECT_EQ(d->output_interval, 1u);
  EXPECT_TRUE(decodeWriteReply("sWA LMDscandatacfg", "LMDscandatacfg"));
  EXPECT_FALSE(decodeWriteReply("sWA LMPoutputRange", "LMDscandatacfg"));
}

TEST(ColaCommands, OutputRangeRoundTrip) {
  OutputRange r{2500, -450000, 2250000};
  EXPECT_EQ(encodeWriteOutputRange(r), "sWN LMPoutputRange 1 9C4 FFF92230 225510");
  EXPECT_EQ(*decodeWriteOutputRangeRequest(encodeWriteOutputRange(r)), r);
  EXPECT_EQ(*decodeOutputRangeReply(reply::outputRange(r)), r);
  EXPECT_EQ(*decodeOutputRangeReply("sRA LMPoutputRange 1 1388 FFF92230 225510"),
            (OutputRange{5000, -450000, 2250000}));
}

TEST(ColaCommands, MeanFilter) {
  EXPECT_EQ(encodeMeanFilter({true, 10}), "sWN LFPmeanfilter 1 +10 0");
  EXPECT_EQ(encodeMeanFilter({false, 20}), "sWN LFPmeanfilter 0 +20 0");
  auto m = decodeMeanFilterRequest("sWN LFPmeanfilter 1 +10 0");
  ASSERT_TRUE(m.ok());
  EXPECT_TRUE(m->enabled);
  EXPECT_EQ(m->scans, 10u);
  EXPECT_FALSE(decodeMeanFilterRequest("sWN LFPmeanfilter 1 +1 0").ok());    // below 2
  EXPECT_FALSE(decodeMeanFilterRequest("sWN LFPmeanfilter 1 +101 0").ok());  // above 100
  EXPECT_EQ(*decodeMeanFilterReply(reply::meanFilter({true, 64})), (MeanFilterConfig{true, 64}));
}

TEST(ColaCommands, Methods) {
  EXPECT_EQ(encodeWriteAll(), "sMN mEEwriteall");
  EXPECT_EQ(*decodeMethodReply("sAN mEEwriteall 1", "mEEwriteall"), 1u);
  EXPECT_EQ(*decodeMethodReply("sAN Run 1", "Run"), 1u);
  EXPECT_EQ(*decodeMethodReply("sAN LMCstartmeas 0", "LMCstartmeas"), 0u);
  EXPECT_EQ(*decodeMethodReply("sAN LMCstopmeas 0", "LMCstopmeas"), 0u);
  EXPECT_FALSE(decodeMethodReply("sAN LMCstopmeas", "LMCstopmeas").ok());
}

TEST(ColaCommands, StatusAllStates) {
  auto s = decodeStatusReply("sRA STlms 7 0 8 00:00:00 8 01.01.06 0 0 0");
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(s->state, DeviceState::kMeasurement);
  EXPECT_FALSE(s->temperature_out_of_range);
  EXPECT_EQ(s->time, "00:00:00");
  EXPECT_EQ(s->date, "01.01.06");
  const char* names[] = {"undefined", "initialisation", "configuration", "idle",
                         "rotating",  "in preparation", "ready",         "measurement"};
  for (int st = 0; st <= 7; ++st) {
    DeviceStatus d;
    d.state = static_cast<DeviceState>(st);
    d.temperature_out_of_range = st == 3;
    d.time = "12:34:56";
    d.date = "01.02.16";
    auto r = decodeStatusReply(reply::status(d));
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(static_cast<int>(r->state), st);
    EXPECT_EQ(r->temperature_out_of_range, st == 3);
    EXPECT_EQ(describe(r->state), names[st]);
  }
  EXPECT_FALSE(decodeStatusReply("sRA STlms 8 0 8 00:00:00 8 01.01.06 0 0 0").ok());
}

TEST(ColaCommands, DeviceIdentWithLengthPrefixedStrings) {
  auto d = decodeDeviceIdentReply("sRA DeviceIdent 10 LMS10x_FieldEval 10 V1.36-21.10.2010");
  ASSERT_TRUE(d.ok()) << d.error();
  EXPECT_EQ(d->name, "LMS10x_FieldEval");
  EXPECT_EQ(d->version, "V1.36-21.10.2010");
  // A name with spaces survives the round trip.
  auto e = decodeDeviceIdentReply(reply::deviceIdent({"LMS 100 lab unit", "V 1.0"}));
  ASSERT_TRUE(e.ok()) << e.error();
  EXPECT_EQ(e->name, "LMS 100 lab unit");
  EXPECT_EQ(e->version, "V 1.0");
}

TEST(ColaCommands, Subscription) {
  EXPECT_EQ(encodeScanDataSubscription(true), "sEN LMDscandata 1");
  EXPECT_TRUE(*decodeScanDataSubscriptionReply("sEA LMDscandata 1"));
  EXPECT_FALSE(*decodeScanDataSubscriptionReply("sEA LMDscandata 0"));
}

TEST(ColaCommands, SfaRepliesDecodeToSopasErrorNames) {
  EXPECT_EQ(sopasErrorName(1), "METHODIN_ACCESSDENIED");
  EXPECT_EQ(sopasErrorName(5), "INVALID_DATA");
  EXPECT_EQ(sopasErrorName(0xA), "VARIABLE_WRITE_ACCESSDENIED");
  EXPECT_EQ(sopasErrorName(0x11), "COLA_A_INVALID_CHARACTER");
  EXPECT_EQ(sopasErrorName(0x99), "UNKNOWN(99)");
  auto r = decodeScanConfigReply("sFA 5");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "device error INVALID_DATA (sFA 5)");
  auto l = decodeSetAccessModeReply("sFA 1");
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.error().find("METHODIN_ACCESSDENIED"), std::string::npos);
  EXPECT_EQ(sopasError("sAN Run 1"), "");
}

TEST(ColaCommands, ReplyBuildersDecodeBack) {
  DeviceScanConfig c{2500, 2500, -450000, 2250000};
  EXPECT_EQ(*decodeScanConfigReply(reply::scanConfig(c)), c);
  auto s = decodeSetScanConfigReply(reply::setScanConfig(SetScanConfigError::kInvalidScanArea, c));
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->error, SetScanConfigError::kInvalidScanArea);
  EXPECT_EQ(s->config, c);
  EXPECT_EQ(reply::scanConfig({5000, 5000, -450000, 2250000}), "sRA LMPscancfg 1388 1 1388 FFF92230 225510");
}

TEST(ColaCommands, CommandHead) {
  auto h = commandHead("sAN SetAccessMode 1");
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h->type, "sAN");
  EXPECT_EQ(h->name, "SetAccessMode");
  EXPECT_EQ(commandHead("sFA 3")->type, "sFA");
  EXPECT_FALSE(commandHead("").ok());
}

}  // namespace
}  // namespace lidarmap::sensor::cola
