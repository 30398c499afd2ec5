// Client <-> emulator over loopback: the integration tests of the sensor link.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "sensor/lms100_client.h"
#include "sensor/lms100_emulator.h"
#include "sensor/tcp_socket.h"

namespace lidarmap::sensor {
namespace {

using std::chrono::milliseconds;

EmulatorOptions fastEmulator(const std::string& world = "lab") {
  EmulatorOptions o;
  o.port = 0;
  o.world = world;
  o.speed = 0;  // as fast as possible
  return o;
}

ClientOptions clientFor(const Lms100Emulator& emu) {
  ClientOptions c;
  c.host = "127.0.0.1";
  c.port = emu.port();
  c.reply_timeout = milliseconds(2000);
  c.silence_timeout = milliseconds(500);
  c.startup_timeout = milliseconds(3000);
  c.reconnect_backoff_min = milliseconds(20);
  c.reconnect_backoff_max = milliseconds(200);
  return c;
}

std::vector<ReceivedScan> collect(Lms100Client& c, std::size_t n, milliseconds budget = milliseconds(20000)) {
  std::vector<ReceivedScan> out;
  const auto end = std::chrono::steady_clock::now() + budget;
  while (out.size() < n && std::chrono::steady_clock::now() < end) {
    if (auto s = c.nextScan(milliseconds(100))) out.push_back(std::move(*s));
  }
  return out;
}

// An IPv4 address of this machine other than the loopback's, or empty.
std::string nonLoopbackAddress() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return {};
  std::string found;
  for (ifaddrs* i = list; i && found.empty(); i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
    const in_addr a = reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr;
    if ((ntohl(a.s_addr) >> 24) == 127) continue;
    char text[INET_ADDRSTRLEN] = {};
    if (inet_ntop(AF_INET, &a, text, sizeof text)) found = text;
  }
  freeifaddrs(list);
  return found;
}

// The emulator serves the loopback interface only, unless told another address: a simulated
// scanner must not appear on the robot's network by accident.
TEST(Lms100Emulator, ListensOnLoopbackUnlessToldOtherwise) {
  EXPECT_EQ(EmulatorOptions{}.host, "127.0.0.1");
  Lms100Emulator emu(fastEmulator());
  ASSERT_TRUE(emu.start());
  EXPECT_EQ(emu.address(), "127.0.0.1");
  TcpSocket local;
  EXPECT_TRUE(local.connect("127.0.0.1", emu.port(), milliseconds(1000)));
  const std::string other = nonLoopbackAddress();
  if (other.empty()) {
    std::printf("no IPv4 address but the loopback's here: the refusal from outside is not checked\n");
  } else {
    TcpSocket outside;
    EXPECT_FALSE(outside.connect(other, emu.port(), milliseconds(1000))) << other;
  }
  // Told every interface, it listens on every one.
  EmulatorOptions all = fastEmulator();
  all.host = "0.0.0.0";
  Lms100Emulator wide(all);
  ASSERT_TRUE(wide.start());
  EXPECT_EQ(wide.address(), "0.0.0.0");
  if (!other.empty()) {
    TcpSocket outside;
    EXPECT_TRUE(outside.connect(other, wide.port(), milliseconds(1000))) << other;
  }
  // An address that is not IPv4 is refused with a message.
  EmulatorOptions bad = fastEmulator();
  bad.host = "not-an-address";
  Lms100Emulator nowhere(bad);
  const Status s = nowhere.start();
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("IPv4"), std::string::npos) << s.error();
}

TEST(Lms100ClientEmulator, LoginIdentityAndConfiguration) {
  Lms100Emulator emu(fastEmulator());
  ASSERT_TRUE(emu.start());
  ASSERT_NE(emu.port(), 0);
  Lms100Client c(clientFor(emu));
  ASSERT_TRUE(c.connect());
  auto id = c.deviceIdent();
  ASSERT_TRUE(id.ok()) << id.error();
  EXPECT_EQ(id->name, "LMS10x_FieldEval");
  ASSERT_TRUE(c.login());
  EXPECT_TRUE(emu.stats().logged_in);
  auto cfg = c.readScanConfig();
  ASSERT_TRUE(cfg.ok()) << cfg.error();
  EXPECT_EQ(cfg->frequency, 5000u);
  EXPECT_EQ(cfg->beamCount(), 541);
  auto st = c.readStatus();
  ASSERT_TRUE(st.ok()) << st.error();
  EXPECT_EQ(st->state, DeviceState::kMeasurement);
  auto range = c.readOutputRange();
  ASSERT_TRUE(range.ok());
  EXPECT_EQ(range->start_angle, -450000);
}

TEST(Lms100ClientEmulator, ConfigurationNeedsLoginAndSfaIsSurfaced) {
  Lms100Emulator emu(fastEmulator());
  ASSERT_TRUE(emu.start());
  Lms100Client c(clientFor(emu));
  ASSERT_TRUE(c.connect());
  DeviceScanConfig cfg{2500, 2500, -450000, 2250000};
  auto r = c.setScanConfig(cfg);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("METHODIN_ACCESSDENIED"), std::string::npos) << r.error();
  auto m = c.setMeanFilter({true, 10});
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().find("VARIABLE_WRITE_ACCESSDENIED"), std::string::npos) << m.error();
  auto unknown = c.request("sRN NoSuchVariable", "NoSuchVariable");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().find("VARIABLE_UNKNOWNINDEX"), std::string::npos);
}

TEST(Lms100ClientEmulator, RejectedCombinationGivesTheDeviceErrorCode) {
  Lms100Emulator emu(fastEmulator());
  ASSERT_TRUE(emu.start());
  Lms100Client c(clientFor(emu));
  ASSERT_TRUE(c.connect());
  ASSERT_TRUE(c.login());
  auto r = c.setScanConfig({5000, 2500, -450000, 2250000});  // 50 Hz at 0.25 deg
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("invalid combination of scan frequency and angular resolution"), std::string::npos) << r.error();
  auto area = c.setScanConfig({5000, 5000, -600000, 2250000});
  ASSERT_FALSE(area.ok());
  EXPECT_NE(area.error().find("invalid scan area"), std::string::npos);
  EXPECT_EQ(emu.stats().config.frequency, 5000u);  // unchanged
}

TEST(Lms100ClientEmulator, ChangeTo25HzQuarterDegreeYields1081BeamScans) {
  Lms100Emulator emu(fastEmulator());
  ASSERT_TRUE(emu.start());
  ClientOptions o = clientFor(emu);
  o.settings.scan = DeviceScanConfig{2500, 2500, -450000, 2250000};
  Lms100Client c(o);
  c.start();
  auto scans = collect(c, 20);
  c.stop();
  ASSERT_EQ(scans.size(), 20u);
  for (const auto& s : scans) {
    ASSERT_EQ(s.scan.size(), 1081u);
    EXPECT_NEAR(s.scan.angle_increment, M_PI / 720.0, 1e-7);
    EXPECT_NEAR(s.scan.scan_time, 0.04, 1e-6);
    EXPECT_GT(s.scan.validCount(), 500u);
  }
  EXPECT_EQ(emu.stats().config.frequency, 2500u);
  EXPECT_EQ(c.status().config.beamCount(), 1081);
  // Device time advances by the 25 Hz period.
  EXPECT_NEAR(scans[1].scan.device_stamp - scans[0].scan.device_stamp, 0.04, 1e-5);
}

TEST(Lms100ClientEmulator, DeviceMeanFilterDividesTheRate) {
  Lms100Emulator emu(fastEmulator("wall"));
  ASSERT_TRUE(emu.start());
  ClientOptions o = clientFor(emu);
  o.settings.mean_filter = MeanFilterConfig{true, 10};
  Lms100Client c(o);
  c.start();
  auto scans = collect(c, 12);
  c.stop();
  ASSERT_EQ(scans.size(), 12u);
  EXPECT_TRUE(emu.stats().mean_filter.enabled);
  EXPECT_EQ(c.status().mean_filter.scans, 10u);
  for (std::size_t i = 1; i < scans.size(); ++i) {
    // One telegram per 10 measured scans: 5 Hz out of 50 Hz, in device time and counters.
    EXPECT_EQ((scans[i].scan.scan_counter - scans[i - 1].scan.scan_counter) & 0xFFFF, 10u);
    EXPECT_EQ((scans[i].scan.telegram_counter - scans[i - 1].scan.telegram_counter) & 0xFFFF, 1u);
    EXPECT_NEAR(scans[i].scan.device_stamp - scans[i - 1].scan.device_stamp, 0.2, 1e-5);
  }
  // Averaging 10 scans shrinks the spread of the straight-ahead beam (a wall at 1 m).
  double sum = 0, sum2 = 0;
  for (const auto& s : scans) {
    const double r = s.scan.ranges[270];
    sum += r;
    sum2 += r * r;
  }
  const double mean = sum / scans.size();
  const double sd = std::sqrt(std::max(0.0, sum2 / scans.size() - mean * mean));
  EXPECT_NEAR(mean, 1.0, 0.035);  // systematic error within 30 mm + mm quantisation
  EXPECT_LT(sd, 0.008);           // 12 mm / sqrt(10) = 3.8 mm
}

TEST(Lms100ClientEmulator, ThousandScansWithContiguousCounters) {
  Lms100Emulator emu(fastEmulator());
  ASSERT_TRUE(emu.start());
  Lms100Client c(clientFor(emu));
  c.start();
  auto scans = collect(c, 1000, milliseconds(60000));
  c.stop();
  ASSERT_EQ(scans.size(), 1000u);
  for (std::size_t i = 1; i < scans.size(); ++i) {
    ASSERT_EQ((scans[i].scan.telegram_counter - scans[i - 1].scan.telegram_counter) & 0xFFFF, 1u) << i;
    ASSERT_EQ((scans[i].scan.scan_counter - scans[i - 1].scan.scan_counter) & 0xFFFF, 1u) << i;
    ASSERT_GT(scans[i].scan.device_stamp, scans[i - 1].scan.device_stamp);
    ASSERT_EQ(scans[i].scan.size(), 541u);
  }
  const ClientStatus st = c.status();
  EXPECT_EQ(st.dropped, 0u);
  EXPECT_EQ(st.rejected, 0u);
  EXPECT_EQ(st.queue_overflows, 0u);
  EXPECT_GE(st.scans, 1000u);
  EXPECT_FALSE(scans[0].raw.empty());
}

TEST(Lms100ClientEmulator, ReconnectsAfterTheEmulatorDropsTheLink) {
  EmulatorOptions eo = fastEmulator();
  eo.faults.drop_link_after_scans = 50;
  Lms100Emulator emu(eo);
  ASSERT_TRUE(emu.start());
  ClientOptions o = clientFor(emu);
  o.settings.scan = DeviceScanConfig{2500, 5000, -450000, 2250000};
  Lms100Client c(o);
  std::vector<ClientState> states;
  std::mutex m;
  c.setStateCallback([&](const ClientStatus& s) {
    std::lock_guard<std::mutex> l(m);
    states.push_back(s.state);
  });
  c.start();
  auto scans = collect(c, 150);
  const ClientStatus st = c.status();
  c.stop();
  ASSERT_EQ(scans.size(), 150u);
  EXPECT_GE(st.reconnects, 1u);
  EXPECT_EQ(st.state, ClientState::kStreaming);
  EXPECT_GE(emu.stats().connections, 2u);
  // The configuration was applied again after the reconnect.
  EXPECT_EQ(scans.back().scan.scan_time, 0.04f);
  std::lock_guard<std::mutex> l(m);
  EXPECT_NE(std::find(states.begin(), states.end(), ClientState::kReconnecting), states.end());
}

TEST(Lms100ClientEmulator, SilenceTriggersReconnect) {
  EmulatorOptions eo = fastEmulator();
  eo.speed = 1.0;
  eo.faults.stall_after_scans = 10;
  eo.faults.stall_seconds = 1.5;
  Lms100Emulator emu(eo);
  ASSERT_TRUE(emu.start());
  ClientOptions o = clientFor(emu);
  o.silence_timeout = milliseconds(300);
  Lms100Client c(o);
  c.start();
  auto scans = collect(c, 30);
  const ClientStatus st = c.status();
  c.stop();
  ASSERT_EQ(scans.size(), 30u);
  EXPECT_GE(st.reconnects, 1u);
}

TEST(Lms100ClientEmulator, GarbageAndSplitFramesDoNotLoseScans) {
  EmulatorOptions eo = fastEmulator();
  eo.faults.garbage_every = 3;
  eo.faults.split_frames = true;
  Lms100Emulator emu(eo);
  ASSERT_TRUE(emu.start());
  Lms100Client c(clientFor(emu));
  c.start();
  auto scans = collect(c, 60);
  const ClientStatus st = c.status();
  c.stop();
  ASSERT_EQ(scans.size(), 60u);
  EXPECT_GT(st.garbage_bytes, 0u);
  EXPECT_EQ(st.rejected, 0u);
  EXPECT_EQ(st.dropped, 0u);
}

// Each way of spoiling a telegram fails where it should: the syntactic ones in decodeScanData, the
// semantic ones in validate() against the configured range; the counters survive the latter.
TEST(Lms100Emulator, MalformedScanKindsFailDecodeOrValidate) {
  for (const bool with_rssi : {false, true}) {
    cola::ScanDataTelegram t;
    t.serial_number = 0x0A037B9;
    t.telegram_counter = 0x2A;
    t.scan_counter = 0x2B;
    cola::Channel dist;
    dist.content = "DIST1";
    dist.start_angle = -450000;
    dist.angular_step = 5000;
    for (uint32_t i = 0; i < 541; ++i) dist.values.push_back(i % 7 == 0 ? 0 : 500 + i);
    dist.values.back() = 0;  // no return on the last beam: kFieldCount must still fail
    t.channels16.push_back(dist);
    if (with_rssi) {
      cola::Channel r = dist;
      r.content = "RSSI1";
      t.channels16.push_back(r);
    }
    t.device_name = std::string("not defined");
    const std::string good = cola::encodeScanData(t);
    const OutputRange range{5000, -450000, 2250000};
    auto ok = cola::decodeScanData(good);
    ASSERT_TRUE(ok) << ok.error();
    ASSERT_EQ(cola::validate(*ok, &range), "");

    struct Case {
      MalformedScan kind;
      bool decodes;
      std::string reason;  // a part of the decoder's or validate()'s message
    };
    const Case cases[] = {
        {MalformedScan::kFieldCount, false, with_rssi ? "channel content" : "8-bit channels"},
        {MalformedScan::kNonHexToken, false, "'Z7' is not a number"},
        {MalformedScan::kRssiCount, true, "RSSI count 540 differs from DIST count 541"},
        {MalformedScan::kStepMismatch, true, "angular step 10000 differs"},
        {MalformedScan::kBeamCount, true, "DIST count 540 differs from the 541"},
    };
    static_assert(sizeof(cases) / sizeof(cases[0]) == kMalformedScanKinds);
    for (const Case& c : cases) {
      SCOPED_TRACE(testing::Message() << "kind " << static_cast<int>(c.kind) << " rssi "
                                      << with_rssi);
      const std::string bad = malformScanTelegram(good, c.kind);
      ASSERT_NE(bad, good);
      auto d = cola::decodeScanData(bad);
      ASSERT_EQ(static_cast<bool>(d), c.decodes) << (d ? cola::validate(*d, &range) : d.error());
      const std::string why = d ? cola::validate(*d, &range) : d.error();
      EXPECT_NE(why.find(c.reason), std::string::npos) << why;
      if (d) {
        EXPECT_EQ(d->telegram_counter, 0x2Au);
        EXPECT_EQ(d->scan_counter, 0x2Bu);
      }
    }
  }
  // What does not decode in the first place is left alone.
  EXPECT_EQ(malformScanTelegram("sSN LMDscandata 1", MalformedScan::kBeamCount),
            "sSN LMDscandata 1");
}

// Every 7th scan telegram is well framed but spoiled (the five kinds in turn): the client keeps
// its link and streams the good ones; it counts exactly the spoiled ones as rejected and does not
// count their numbers again as dropped.
TEST(Lms100ClientEmulator, MalformedScansAreRejectedOnceAndStreamingGoesOn) {
  EmulatorOptions eo = fastEmulator();
  eo.faults.malformed_scan_every = 7;
  Lms100Emulator emu(eo);
  ASSERT_TRUE(emu.start());
  ClientOptions o = clientFor(emu);
  o.settings.rssi = true;  // kRssiCount shortens the real RSSI channel
  o.silence_timeout = milliseconds(5000);  // the pause below is not a dead link
  Lms100Client c(o);
  c.start();
  auto scans = collect(c, 300);
  ASSERT_EQ(scans.size(), 300u);
  // Pause the device so that the counts can settle: the client has then read all it was sent.
  EmulatorFaults pause = eo.faults;
  pause.stall_after_scans = 0;
  pause.stall_seconds = 30;
  emu.setFaults(pause);
  ClientStatus st;
  EmulatorStats es;
  const auto end = std::chrono::steady_clock::now() + milliseconds(4000);
  for (;;) {
    std::this_thread::sleep_for(milliseconds(100));
    st = c.status();
    es = emu.stats();
    if (st.scans + st.rejected == es.scans_sent || std::chrono::steady_clock::now() > end) break;
  }
  c.stop();
  ASSERT_EQ(st.scans + st.rejected, es.scans_sent);
  EXPECT_EQ(es.malformed_sent, es.scans_sent / 7);
  EXPECT_GE(es.malformed_sent, 300u / 7);
  EXPECT_EQ(st.rejected, es.malformed_sent);
  EXPECT_EQ(st.dropped, 0u);
  EXPECT_EQ(st.reconnects, 0u);
  EXPECT_EQ(st.state, ClientState::kStreaming);
  EXPECT_NE(st.message.find("rejected scan telegram"), std::string::npos) << st.message;
  // The good scans are all there: their counters skip exactly the spoiled telegrams' numbers
  // (the 7th, 14th, ... telegram of the stream), one at a time.
  std::size_t skipped = 0;
  for (std::size_t i = 1; i < scans.size(); ++i) {
    const uint32_t prev = scans[i - 1].scan.telegram_counter;
    const uint32_t step = (scans[i].scan.telegram_counter - prev) & 0xFFFF;
    if (step == 2) {
      ++skipped;
      ASSERT_EQ((prev + 1) % 7, 0u) << i;
    } else {
      ASSERT_EQ(step, 1u) << i;
      ASSERT_NE(scans[i].scan.telegram_counter % 7, 0u) << i;
    }
    ASSERT_EQ(scans[i].scan.size(), 541u);
    ASSERT_EQ(scans[i].scan.intensities.size(), 541u);
  }
  EXPECT_GE(skipped, 40u);
}

TEST(Lms100ClientEmulator, ApplySettingsWhileStreamingAndSaveToDevice) {
  Lms100Emulator emu(fastEmulator());
  ASSERT_TRUE(emu.start());
  Lms100Client c(clientFor(emu));
  c.start();
  ASSERT_EQ(collect(c, 5).size(), 5u);
  DeviceSettings s;
  s.scan = DeviceScanConfig{2500, 2500, -450000, 2250000};
  s.rssi = true;
  s.save_to_eeprom = true;
  auto fut = c.applySettings(s);
  ASSERT_EQ(fut.wait_for(std::chrono::seconds(10)), std::future_status::ready);
  Status applied = fut.get();
  ASSERT_TRUE(applied) << applied.error();
  // Scans queued before the change may still be 541 beams; the new ones have 1081 and RSSI.
  std::vector<ReceivedScan> after;
  for (int i = 0; i < 2000 && after.size() < 5; ++i) {
    auto sc = c.nextScan(milliseconds(100));
    if (sc && sc->scan.size() == 1081) after.push_back(std::move(*sc));
  }
  const ClientStatus st = c.status();
  c.stop();
  ASSERT_EQ(after.size(), 5u);
  EXPECT_EQ(after[0].scan.intensities.size(), 1081u);
  EXPECT_EQ(emu.stats().eeprom_writes, 1u);
  EXPECT_TRUE(emu.stats().rssi);
  // Telegrams the device made while unsubscribed for the change are not counted as dropped.
  EXPECT_EQ(st.dropped, 0u);
  // What the telegrams tell about the device: its serial number, a clean status, RSSI on.
  ASSERT_TRUE(st.serial_number.has_value());
  EXPECT_EQ(*st.serial_number, EmulatorOptions{}.serial_number);
  EXPECT_EQ(st.telegram_status, 0u);
  EXPECT_TRUE(st.rssi);
}

TEST(Lms100ClientEmulator, RefusedLoginIsAnErrorState) {
  EmulatorOptions eo = fastEmulator();
  eo.faults.reject_login = true;
  Lms100Emulator emu(eo);
  ASSERT_TRUE(emu.start());
  ClientOptions o = clientFor(emu);
  o.settings.scan = DeviceScanConfig{};
  Lms100Client c(o);
  c.start();
  for (int i = 0; i < 100 && c.status().state != ClientState::kError; ++i) {
    std::this_thread::sleep_for(milliseconds(20));
  }
  const ClientStatus st = c.status();
  c.stop();
  EXPECT_EQ(st.state, ClientState::kError);
  EXPECT_NE(st.message.find("login refused"), std::string::npos) << st.message;
}

TEST(Lms100ClientEmulator, NothingListeningIsAClearError) {
  ClientOptions o;
  o.port = 1;  // nothing listens on port 1
  o.connect_timeout = milliseconds(500);
  Lms100Client c(o);
  auto s = c.connect();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("cannot connect to 127.0.0.1:1"), std::string::npos) << s.error();
}

TEST(Lms100ClientEmulator, RealTimeStreamingMapsDeviceTimeToHostTime) {
  EmulatorOptions eo = fastEmulator();
  eo.speed = 1.0;
  Lms100Emulator emu(eo);
  ASSERT_TRUE(emu.start());
  Lms100Client c(clientFor(emu));
  c.start();
  auto scans = collect(c, 25);
  c.stop();
  ASSERT_EQ(scans.size(), 25u);
  // Stamps follow the device clock (20 ms apart at 50 Hz), not the arrival jitter: between two
  // scans they differ from the device's spacing only when a faster-arriving scan lowers the
  // offset, which happens a few times while the estimate settles. They never lie after receipt.
  int on_device_clock = 0;
  for (std::size_t i = 1; i < scans.size(); ++i) {
    const double d = scans[i].scan.stamp - scans[i - 1].scan.stamp;
    if (std::abs(d - 0.02) < 1e-5) ++on_device_clock;
    EXPECT_NEAR(d, 0.02, 0.015);
    EXPECT_LE(scans[i].scan.stamp, scans[i].host_receive + 1e-6);
  }
  EXPECT_GE(on_device_clock, 16);
}

}  // namespace
}  // namespace lidarmap::sensor
