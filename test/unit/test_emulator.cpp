// The emulator as a SCIP 2.0 device, talked to by the driver's client over loopback TCP.
#include <gtest/gtest.h>

#include <cmath>

#include "reflection_classifier/emulator/emulator.h"
#include "reflection_classifier/labels.h"
#include "reflection_classifier/scip/codec.h"
#include "reflection_classifier/scip/urg_client.h"

namespace rc = reflection_classifier::emulator;
namespace scip = reflection_classifier::scip;

namespace {

std::shared_ptr<rc::ScannerModel> model() {
  return std::make_shared<rc::ScannerModel>(
      rc::loadWorld(std::string(WORLDS_DIR) + "/experiment1.yaml"), 1);
}

rc::EmulatorOptions ephemeral() {
  rc::EmulatorOptions options;
  options.port = 0;  // any free port
  return options;
}

// "CODE" + checksum + LF: the status line of a reply.
std::string statusLine(const std::string& code) {
  return code + std::string(1, scip::checksum(code)) + "\n";
}

std::shared_ptr<rc::ScannerModel> modelOf(const rc::DeviceProfile& profile) {
  return std::make_shared<rc::ScannerModel>(
      rc::loadWorld(std::string(WORLDS_DIR) + "/experiment1.yaml"), 1, profile.parameters);
}

rc::EmulatorOptions ephemeralAs(const std::string& model) {
  rc::EmulatorOptions options = ephemeral();
  std::string error;
  EXPECT_TRUE(rc::findDeviceProfile(model, options.device, error)) << error;
  return options;
}

scip::DataRequest fullNE() {
  scip::DataRequest request;
  request.name = "NE";
  return request;
}

}  // namespace

TEST(Emulator, RepliesLikeAUtm30lxEw) {
  rc::ScipEmulator emulator(model(), ephemeral());
  EXPECT_EQ(emulator.reply("XX"), "XX\n0E" + std::string(1, scip::checksum("0E")) + "\n\n");
  EXPECT_EQ(emulator.reply("BM"), "BM\n00P\n\n");
  EXPECT_EQ(emulator.reply("BM").substr(0, 6), "BM\n02R");  // already on
  EXPECT_EQ(emulator.reply("GD0000109001").substr(0, 15), "GD0000109001\n04");
  EXPECT_EQ(emulator.reply("GD0500010001").substr(0, 15), "GD0500010001\n05");
  EXPECT_EQ(emulator.reply("MD00001080"),
            "MD00001080\n0C" + std::string(1, scip::checksum("0C")) + "\n\n");
  EXPECT_EQ(emulator.reply("TM1").substr(0, 6), "TM1\n04");
  EXPECT_EQ(emulator.reply("TM0"), "TM0\n00P\n\n");
  EXPECT_EQ(emulator.reply("TM0").substr(0, 6), "TM0\n02");
  EXPECT_EQ(emulator.reply("TM2"), "TM2\n00P\n\n");
  EXPECT_EQ(emulator.reply("QT"), "QT\n00P\n\n");
  EXPECT_EQ(emulator.reply("GD0000108001").substr(0, 15), "GD0000108001\n10");  // laser off
  EXPECT_EQ(emulator.reply("VV;01234567890123456789").substr(0, 27).find("0G"), 24u);

  scip::Reply reply;
  std::string error;
  std::map<std::string, std::string> pp;
  const std::string block = emulator.reply("PP");
  ASSERT_TRUE(scip::splitReply(block, reply, error)) << error;
  ASSERT_TRUE(scip::parseParameters(reply, pp, error)) << error;
  EXPECT_EQ(pp["MODL"], "UTM-30LX-EW");
  EXPECT_EQ(pp["DMIN"], "23");
  EXPECT_EQ(pp["DMAX"], "60000");
  EXPECT_EQ(pp["ARES"], "1440");
  EXPECT_EQ(pp["AMIN"], "0");
  EXPECT_EQ(pp["AMAX"], "1080");
  EXPECT_EQ(pp["AFRT"], "540");
  EXPECT_EQ(pp["SCAN"], "2400");
}

TEST(Emulator, AnswersRebootAndSettingsLikeTheDevice) {
  rc::ScipEmulator emulator(model(), ephemeral());
  // RB reboots on the second request within a second; the first only arms it.
  EXPECT_EQ(emulator.reply("RB"), "RB\n" + statusLine("01") + "\n");
  EXPECT_EQ(emulator.reply("RB"), "RB\n00P\n\n");
  EXPECT_EQ(emulator.reply("RB"), "RB\n" + statusLine("01") + "\n");
  // SS over Ethernet: not compatible; a rate with letters: not numeric.
  EXPECT_EQ(emulator.reply("SS115200"), "SS115200\n" + statusLine("04") + "\n");
  EXPECT_EQ(emulator.reply("SS11520x"), "SS11520x\n" + statusLine("01") + "\n");
  // HS switches the mode, which II reports; the mode it is in answers 02; RS resets it.
  EXPECT_EQ(emulator.reply("HS1"), "HS1\n00P\n\n");
  EXPECT_EQ(emulator.reply("HS1"), "HS1\n" + statusLine("02") + "\n");
  EXPECT_EQ(emulator.reply("HS2"), "HS2\n" + statusLine("01") + "\n");
  EXPECT_NE(emulator.reply("II").find("MESM:Measuring by High Sensitive Mode"), std::string::npos);
  EXPECT_EQ(emulator.reply("RS"), "RS\n00P\n\n");
  EXPECT_EQ(emulator.reply("HS0"), "HS0\n" + statusLine("02") + "\n");
  // The UTM-30LX has no motor speed adjustment.
  EXPECT_EQ(emulator.reply("CR05"), "CR05\n" + statusLine("04") + "\n");
  // Cluster 00 ("no merging") is echoed as sent, in the one-shot and the continuous form.
  EXPECT_EQ(emulator.reply("BM"), "BM\n00P\n\n");
  EXPECT_EQ(emulator.reply("GD0000108000").substr(0, 16), "GD0000108000\n00P");
  EXPECT_EQ(emulator.reply("MD0000108000000"), "MD0000108000000\n00P\n\n");
}

TEST(Emulator, EachProfileReportsItsLimitsAndCommands) {
  rc::EmulatorOptions options = ephemeralAs("URG-04LX-UG01");
  rc::ScipEmulator urg(modelOf(options.device), options);
  scip::Reply reply;
  std::string error;
  std::map<std::string, std::string> pp;
  const std::string block = urg.reply("PP");
  ASSERT_TRUE(scip::splitReply(block, reply, error)) << error;
  ASSERT_TRUE(scip::parseParameters(reply, pp, error)) << error;
  EXPECT_EQ(pp["MODL"], "URG-04LX-UG01");
  EXPECT_EQ(pp["DMAX"], "5600");
  EXPECT_EQ(std::stoi(pp["AMAX"]) - std::stoi(pp["AMIN"]) + 1, 682);
  EXPECT_EQ(pp["SCAN"], "600");
  EXPECT_NE(urg.reply("VV").find("PROD:SOKUIKI Sensor URG-04LX-UG01"), std::string::npos);
  // One echo and no intensities: HD/ND and GE/ME are unknown commands.
  EXPECT_EQ(urg.reply("ND0044072500000"), "ND0044072500000\n" + statusLine("0E") + "\n");
  EXPECT_EQ(urg.reply("ME0044072500000"), "ME0044072500000\n" + statusLine("0E") + "\n");
  EXPECT_EQ(urg.reply("MD0044072501000"), "MD0044072501000\n00P\n\n");
  // CR: ten slower levels, 99 back to the initial speed, the speed it runs at answers 03.
  EXPECT_EQ(urg.reply("CR05"), "CR05\n00P\n\n");
  EXPECT_EQ(urg.reply("CR05"), "CR05\n" + statusLine("03") + "\n");
  EXPECT_EQ(urg.reply("CR11"), "CR11\n" + statusLine("02") + "\n");
  EXPECT_NE(urg.reply("II").find("SCSP:Lower(level 5)"), std::string::npos);
  EXPECT_EQ(urg.reply("CR99"), "CR99\n00P\n\n");
  EXPECT_EQ(urg.reply("HS1"), "HS1\n" + statusLine("04") + "\n");

  options = ephemeralAs("UST-10LX");
  rc::ScipEmulator ust(modelOf(options.device), options);
  EXPECT_EQ(ust.reply("NE0000108000000"), "NE0000108000000\n" + statusLine("0E") + "\n");
  EXPECT_EQ(ust.reply("ME0000108000000"), "ME0000108000000\n00P\n\n");
  std::string unknown;
  EXPECT_FALSE(rc::findDeviceProfile("UTM-31", options.device, unknown));
  EXPECT_NE(unknown.find("URG-04LX-UG01"), std::string::npos) << unknown;
}

TEST(Emulator, StreamsMultiEchoScansAtFortyHertz) {
  rc::ScipEmulator emulator(model(), ephemeral());
  std::string error;
  ASSERT_TRUE(emulator.start(error)) << error;
  scip::UrgClient client;
  ASSERT_TRUE(client.connect("127.0.0.1", emulator.port(), 1000, error)) << error;
  std::map<std::string, std::string> pp;
  ASSERT_TRUE(client.query("PP", pp, error)) << error;
  scip::DeviceParameters device;
  ASSERT_TRUE(scip::toDeviceParameters(pp, device, error)) << error;
  EXPECT_EQ(device.max_step, 1080);
  ASSERT_TRUE(client.startStreaming(fullNE(), error)) << error;

  scip::EchoRecord record;
  std::vector<uint32_t> stamps;
  size_t multi = 0;
  const auto begin = scip::UrgClient::Clock::now();
  for (int i = 0; i < 40; ++i) {
    scip::UrgClient::Clock::time_point received;
    bool fatal = false;
    ASSERT_TRUE(client.readScan(record, received, fatal, error)) << error;
    ASSERT_EQ(record.steps(), 1081u);
    stamps.push_back(record.timestamp_ms);
    for (size_t s = 0; s < record.steps(); ++s)
      multi += record.offsets[s + 1] - record.offsets[s] > 1;
  }
  const double seconds =
      std::chrono::duration<double>(scip::UrgClient::Clock::now() - begin).count();
  for (size_t i = 1; i < stamps.size(); ++i) EXPECT_EQ(stamps[i] - stamps[i - 1], 25u) << i;
  EXPECT_NEAR(39 / seconds, 40.0, 4.0);
  EXPECT_GT(multi, 40u);  // glass and mirror give second echoes
  EXPECT_EQ(emulator.statistics().scans_served, 40u + 0u);
}

TEST(Emulator, FaultsAreSeenByTheClient) {
  rc::EmulatorOptions options = ephemeral();
  options.faults.corrupt_every_lines = 200;
  options.faults.drop_after_scans = 12;
  rc::ScipEmulator emulator(model(), options);
  std::string error;
  ASSERT_TRUE(emulator.start(error)) << error;
  scip::UrgClient client;
  ASSERT_TRUE(client.connect("127.0.0.1", emulator.port(), 1000, error)) << error;
  ASSERT_TRUE(client.startStreaming(fullNE(), error)) << error;
  int good = 0, bad = 0;
  bool fatal = false;
  scip::EchoRecord record;
  while (!fatal) {
    scip::UrgClient::Clock::time_point received;
    if (client.readScan(record, received, fatal, error)) {
      ++good;
    } else if (!fatal) {
      ++bad;
      EXPECT_NE(error.find("checksum"), std::string::npos) << error;
    }
  }
  EXPECT_EQ(good + bad, 12);
  EXPECT_GE(bad, 3);  // about 300 data lines per scan: every 200th is broken
  EXPECT_NE(error.find("closed"), std::string::npos) << error;
}

TEST(Emulator, ServedTruthMatchesTheWire) {
  // Declared before the emulator: its thread calls the observer until the emulator is gone.
  std::vector<rc::SimulatedScan> served;
  std::mutex mutex;
  rc::ScipEmulator emulator(model(), ephemeral());
  emulator.setObserver([&](const rc::SimulatedScan& scan, const scip::DataRequest&) {
    std::lock_guard<std::mutex> lock(mutex);
    served.push_back(scan);
  });
  std::string error;
  ASSERT_TRUE(emulator.start(error)) << error;
  scip::UrgClient client;
  ASSERT_TRUE(client.connect("127.0.0.1", emulator.port(), 1000, error)) << error;
  scip::DataRequest request = fullNE();
  request.start = 100;
  request.end = 900;
  request.cluster = 2;
  ASSERT_TRUE(client.startStreaming(request, error)) << error;
  scip::EchoRecord record;
  scip::UrgClient::Clock::time_point received;
  bool fatal;
  ASSERT_TRUE(client.readScan(record, received, fatal, error)) << error;
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(served.size(), 1u);
  EXPECT_EQ(record.steps(), 401u);
  EXPECT_EQ(served[0].record.distance_mm, record.distance_mm);
  EXPECT_EQ(served[0].labels.size(), record.distance_mm.size());
}

TEST(SensorClock, FilterUnwrapsTheTwentyFourBitClock) {
  scip::SensorClockFilter filter(50);
  // Sensor clock near its wrap, host 1000 s; latency 2 ms, sometimes 10 ms more.
  const uint32_t start = 0xFFFFFF - 500;
  double last = 0.0;
  for (int i = 0; i < 200; ++i) {
    const uint32_t sensor = (start + 25u * i) & 0xFFFFFF;
    const double host = 1000.0 + 0.025 * i + 0.002 + (i % 7 == 0 ? 0.010 : 0.0);
    const double mapped = filter.update(sensor, host);
    // No jump at the wrap (i = 20); the first scan came late, so the estimate drops once at i = 1.
    if (i > 1) EXPECT_NEAR(mapped - last, 0.025, 1e-6) << i;
    last = mapped;
    if (i > 10) EXPECT_NEAR(mapped, 1000.0 + 0.025 * i + 0.002, 1e-6) << i;  // the least latency
  }
}

TEST(SensorClock, TimeAdjustModeMeasuresTheOffset) {
  rc::EmulatorOptions options = ephemeral();
  options.clock_offset_ms = 0xFFFF00;  // wraps after 256 ms
  rc::ScipEmulator emulator(model(), options);
  std::string error;
  ASSERT_TRUE(emulator.start(error)) << error;
  scip::UrgClient client;
  ASSERT_TRUE(client.connect("127.0.0.1", emulator.port(), 1000, error)) << error;
  double offset_ms = 0.0, round_trip_ms = 0.0;
  const auto before = scip::UrgClient::Clock::now();
  ASSERT_TRUE(client.measureClockOffset(10, offset_ms, round_trip_ms, error)) << error;
  // The client's epoch is the moment it entered TM mode: the sensor clock then read the
  // emulator's offset plus its running time.
  const double running_ms =
      emulator.simTime() * 1000.0 -
      std::chrono::duration<double, std::milli>(scip::UrgClient::Clock::now() - before).count();
  const double expected = std::fmod(options.clock_offset_ms + running_ms, 16777216.0);
  std::printf("TM offset %.1f ms, expected about %.1f ms, best round trip %.3f ms\n", offset_ms,
              expected, round_trip_ms);
  EXPECT_LT(round_trip_ms, 20.0);
  EXPECT_NEAR(std::remainder(offset_ms - expected, 16777216.0), 0.0, 5.0);
}
