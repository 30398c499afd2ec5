#include "sensor/scan_data_telegram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sensor/cola_framer.h"
#include "testing/test_data.h"

namespace lidarmap::sensor::cola {
namespace {

std::vector<std::string> realScans() {
  return testing::readLines(testing::testDataPath("sick/lms111_scans_cola_a.txt"));
}

TEST(ScanDataTelegram, DecodesRealLms111Scans) {
  const auto scans = realScans();
  ASSERT_EQ(scans.size(), 5u);
  uint32_t prev_counter = 0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    auto t = decodeScanData(scans[k]);
    ASSERT_TRUE(t.ok()) << t.error();
    EXPECT_EQ(t->command_type, "sSN");
    EXPECT_EQ(t->serial_number, 18090362u);  // 0x114097A
    EXPECT_EQ(t->scan_frequency, 5000u);
    EXPECT_EQ(t->measurement_frequency, 360u);
    ASSERT_EQ(t->channels16.size(), 1u);
    const Channel& d = t->channels16[0];
    EXPECT_EQ(d.content, "DIST1");
    EXPECT_FLOAT_EQ(d.scale_factor, 1.0f);
    EXPECT_EQ(d.start_angle, -450000);
    EXPECT_EQ(d.angular_step, 5000u);
    ASSERT_EQ(d.values.size(), 541u);
    // A short-range indoor capture: every return lies within a few centimetres to 2 m.
    uint32_t lo = 1u << 30, hi = 0;
    for (uint32_t v : d.values)
      if (v) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    EXPECT_GE(lo, 50u);
    EXPECT_LE(hi, 2000u);
    ASSERT_TRUE(t->time.has_value());
    EXPECT_EQ(t->time->year, 1970u);
    EXPECT_FALSE(t->device_name.has_value());
    EXPECT_EQ(validate(*t), "");
    if (k > 0) {
      EXPECT_EQ(t->scan_counter, prev_counter + 1);
    }
    prev_counter = t->scan_counter;
  }
}

TEST(ScanDataTelegram, RealScanReencodesByteIdentically) {
  for (const auto& s : realScans()) {
    auto t = decodeScanData(s);
    ASSERT_TRUE(t.ok());
    EXPECT_EQ(encodeScanData(*t), s);
  }
}

TEST(ScanDataTelegram, ConvertsToRobotFrame) {
  auto t = decodeScanData(realScans()[0]);
  ASSERT_TRUE(t.ok());
  LaserScan scan = toLaserScan(*t);
  ASSERT_EQ(scan.size(), 541u);
  // Device -45 deg is robot -135 deg; device 90 deg (straight ahead) is robot 0.
  EXPECT_NEAR(scan.angle_min, -3.0 * M_PI / 4.0, 1e-6);
  EXPECT_NEAR(scan.angle_increment, M_PI / 360.0, 1e-7);
  EXPECT_NEAR(scan.angle(270), 0.0, 1e-5);
  EXPECT_NEAR(scan.angleMax(), 3.0 * M_PI / 4.0, 1e-5);
  EXPECT_NEAR(scan.scan_time, 0.02, 1e-7);
  EXPECT_NEAR(scan.time_increment, 1.0 / 36000.0, 1e-9);
  EXPECT_FLOAT_EQ(scan.ranges[0], t->channels16[0].values[0] / 1000.0f);
  EXPECT_EQ(scan.scan_counter, t->scan_counter);
  EXPECT_NEAR(scan.device_stamp, t->time_since_startup_us * 1e-6, 1e-9);
}

TEST(ScanDataTelegram, ScaleFactorOffsetAndNoReturn) {
  ScanDataTelegram t;
  Channel d;
  d.content = "DIST1";
  d.scale_factor = 2.0f;
  d.scale_offset = 10.0f;  // mm
  d.start_angle = 900000;  // straight ahead
  d.angular_step = 2500;
  d.values = {1000, 0, 500};
  t.channels16.push_back(d);
  Channel r = d;
  r.content = "RSSI1";
  r.scale_factor = 1.0f;
  r.scale_offset = 0.0f;
  r.values = {200, 0, 100};
  t.channels16.push_back(r);
  LaserScan s = toLaserScan(t);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_FLOAT_EQ(s.ranges[0], 2.010f);
  EXPECT_EQ(s.ranges[1], 0.0f);  // no return stays 0
  EXPECT_FLOAT_EQ(s.ranges[2], 1.010f);
  EXPECT_NEAR(s.angle_min, 0.0, 1e-7);
  ASSERT_EQ(s.intensities.size(), 3u);
  EXPECT_FLOAT_EQ(s.intensities[0], 200.0f);
}

TEST(ScanDataTelegram, EveryBlockRoundTrips) {
  ScanDataTelegram t;
  t.command_type = "sRA";
  t.serial_number = 0x109F5FA;
  t.device_status[1] = 2;  // contamination warning
  t.telegram_counter = 0xB5A0;
  t.scan_counter = 0xA6D9;
  t.time_since_startup_us = 0x69FAC4A1;
  t.time_of_transmission_us = 0x69FB7AD1;
  t.output_status[0] = 7;
  t.scan_frequency = 2500;
  t.encoders.push_back({0x3E8, 2});
  for (int c = 1; c <= 5; ++c) {
    Channel ch;
    ch.content = (c <= 3 ? "DIST" : "RSSI") + std::to_string(c <= 3 ? c : c - 3);
    ch.scale_factor = 1.0f;
    ch.start_angle = 450000;
    ch.angular_step = 2500;
    for (int i = 0; i < 361; ++i) ch.values.push_back(static_cast<uint32_t>((i * 37 + c) % 65536));
    t.channels16.push_back(ch);
  }
  Channel c8;
  c8.content = "RSSI1";
  c8.scale_factor = 1.0f;
  c8.start_angle = 450000;
  c8.angular_step = 2500;
  c8.values.assign(361, 254);
  t.channels8.push_back(c8);
  t.position = PositionBlock{1.5f, -2.0f, 0.3f, 0.0f, 0.0f, 3.1f, 1};
  t.device_name = "lab LMS100";
  t.comment = "a comment with spaces";
  t.time = TimeBlock{2016, 5, 17, 14, 3, 59, 123456};
  t.event = EventBlock{"FDIN", 77, 0x1234, -450000};
  const std::string wire = encodeScanData(t);
  auto d = decodeScanData(wire);
  ASSERT_TRUE(d.ok()) << d.error();
  EXPECT_EQ(encodeScanData(*d), wire);
  EXPECT_EQ(d->command_type, "sRA");
  ASSERT_EQ(d->encoders.size(), 1u);
  EXPECT_EQ(d->encoders[0].position, 0x3E8u);
  ASSERT_EQ(d->channels16.size(), 5u);
  EXPECT_EQ(d->channels16[4].content, "RSSI2");
  EXPECT_EQ(d->channels16[2].values, t.channels16[2].values);
  ASSERT_EQ(d->channels8.size(), 1u);
  EXPECT_EQ(d->channels8[0].values[10], 254u);
  ASSERT_TRUE(d->position);
  EXPECT_FLOAT_EQ(d->position->z_rot, 3.1f);
  EXPECT_EQ(*d->device_name, "lab LMS100");
  EXPECT_EQ(*d->comment, "a comment with spaces");
  EXPECT_EQ(d->time->microsecond, 123456u);
  EXPECT_EQ(d->event->angular_position, -450000);
  EXPECT_EQ(d->device_status[1], 2u);
  EXPECT_EQ(validate(*d), "");
}

TEST(ScanDataTelegram, TruncatedRealTelegramIsRejectedWithReason) {
  // Missing its leading 's' and cut after 359 of 541 values.
  std::string text = testing::readFile(testing::testDataPath("sick/lms1xx_RA_LMDscandata_truncated_serial153D067.txt"));
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  auto bad = decodeScanData(text);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("not a scan telegram"), std::string::npos);
  auto cut = decodeScanData("s" + text);
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.error().find("after 359 of 541 values"), std::string::npos) << cut.error();
}

TEST(ScanDataTelegram, OneTokenPerLineLogIsRejectedAfterFraming) {
  // The MATLAB log has the reply with one token per line: framing finds STX, but the fields are
  // separated by newlines, which is not CoLa-A.
  const std::string text = testing::readFile(testing::testDataPath("sick/GroundProj_lmsLog_LMS111_sRA_truncated.txt"));
  const auto stx = text.find('\x02');
  ASSERT_NE(stx, std::string::npos);
  std::string joined;
  for (char c : text.substr(stx + 1)) joined += (c == '\n' || c == '\r') ? ' ' : c;
  while (!joined.empty() && joined.back() == ' ') joined.pop_back();
  auto t = decodeScanData(joined);
  ASSERT_FALSE(t.ok());
  // 2 channels and 181 (0xB5) values declared, 110 present.
  EXPECT_NE(t.error().find("after 110 of 181 values"), std::string::npos) << t.error();
}

TEST(ScanDataTelegram, ValidationRejectsBadScans) {
  auto t = decodeScanData(realScans()[0]);
  ASSERT_TRUE(t.ok());
  OutputRange ok{5000, -450000, 2250000};
  EXPECT_EQ(validate(*t, &ok), "");
  OutputRange quirk{5000, -449997, 2249997};  // what the real device reports
  EXPECT_EQ(validate(*t, &quirk), "");
  OutputRange quarter{2500, -450000, 2250000};
  EXPECT_NE(validate(*t, &quarter).find("angular step"), std::string::npos);
  OutputRange narrow{5000, 0, 1800000};
  EXPECT_NE(validate(*t, &narrow).find("differs from the 361"), std::string::npos);

  ScanDataTelegram rssi_mismatch = *t;
  Channel r = rssi_mismatch.channels16[0];
  r.content = "RSSI1";
  r.values.resize(100);
  rssi_mismatch.channels16.push_back(r);
  EXPECT_NE(validate(rssi_mismatch).find("RSSI count 100"), std::string::npos);

  ScanDataTelegram empty = *t;
  empty.channels16[0].values.clear();
  EXPECT_NE(validate(empty).find("outside 1..1081"), std::string::npos);

  ScanDataTelegram none = *t;
  none.channels16.clear();
  EXPECT_EQ(validate(none), "no DIST channel");
}

TEST(ScanDataTelegram, StructuralErrorsNameTheField) {
  const std::string good = realScans()[0];
  struct Case {
    std::string payload;
    std::string expect;
  } cases[] = {
      {"sSN LMDscandata 1 1", "serial number"},
      {"sSN LMDscandata 1 1 114097A 1 0 F768 4 74287D59 74288993 0 0 1 0 0 1388 168 0 1 XXXX1", "channel content"},
      {"sSN LMDscandata 1 1 114097A 1 0 F768 4 74287D59 74288993 0 0 1 0 0 1388 168 0 1 DIST1 3F800000 00000000 FFF92230 1388 FFFF", "more than the 1081"},
      {"sSN LMDscandata 1 1 114097A 1 0 F768 4 74287D59 74288993 0 0 1 0 0 1388 168 0 6", "number of 16-bit channels"},
      {"sSN LMDscandata 1 1 114097A 1 0 F768 4 74287D59 74288993 0 0 1 0 0 1388 168 4", "number of encoders"},
      {"sSN LMDscandata 1 1 114097A 1 0 F768 4 74287D59 74288993 0 0 1 0 0 1388 168 0 1 DIST1 3F800000 00000000 FFF92230 1388 2 5 Z", "value 1"},
      {"sSN LMDscandata 1 1 114097A 1 0 F768 4 74287D59 74288993 0 0 1 0 0 1388 168 0 1 DIST1 BF800000 00000000 FFF92230 1388 1 5 0 0 0 0 0 0", "scale factor"},
      {good + " 5", "after the last block"},
      {"sSN LMDscandata 1 1 114097A 1 0 F768 4 74287D59 74288993 0 0 1 0 0 1388 168 0 1 DIST1 3F800000 00000000 FFF92230 1388 1 5", "8-bit channels"},
      {"sFA 5", "INVALID_DATA"},
      {"sAN Run 1", "not a scan telegram"},
      {"", "missing field command type"},
  };
  for (const auto& c : cases) {
    auto t = decodeScanData(c.payload);
    ASSERT_FALSE(t.ok()) << c.payload;
    EXPECT_NE(t.error().find(c.expect), std::string::npos) << "got: " << t.error() << "\nwant: " << c.expect;
  }
}

}  // namespace
}  // namespace lidarmap::sensor::cola
