// SCIP over a serial line: the driver's client against the emulator on a pseudo-terminal, as a
// USB device (any host rate works) and as an RS-232 device (only its own rate is heard).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include "reflection_classifier/emulator/emulator.h"
#include "reflection_classifier/scip/serial.h"
#include "reflection_classifier/scip/urg_client.h"

namespace rc = reflection_classifier::emulator;
namespace scip = reflection_classifier::scip;

namespace {

std::string linkPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

rc::EmulatorOptions serialOptions(const std::string& link, const std::string& model) {
  rc::EmulatorOptions options;
  options.serial_port = linkPath(link);
  std::string error;
  EXPECT_TRUE(rc::findDeviceProfile(model, options.device, error)) << error;
  return options;
}

std::shared_ptr<rc::ScannerModel> modelOf(const rc::EmulatorOptions& options) {
  return std::make_shared<rc::ScannerModel>(
      rc::loadWorld(std::string(WORLDS_DIR) + "/experiment1.yaml"), 1, options.device.parameters);
}

// Streams `scans` scans of `request` and returns how many arrived intact.
int streamScans(scip::UrgClient& client, scip::DataRequest request, int scans, size_t& steps) {
  std::string error;
  EXPECT_TRUE(client.startStreaming(request, error)) << error;
  int good = 0;
  scip::EchoRecord record;
  for (int i = 0; i < scans; ++i) {
    scip::UrgClient::Clock::time_point received;
    bool fatal = false;
    if (client.readScan(record, received, fatal, error)) {
      ++good;
      steps = record.steps();
    } else if (fatal) {
      break;
    }
  }
  return good;
}

}  // namespace

TEST(Serial, UsbDeviceOnAPtyAnswersAtTheRequestedRate) {
  rc::EmulatorOptions options = serialOptions("ttyUTM", "UTM-30LX-EW");
  rc::ScipEmulator emulator(modelOf(options), options);
  std::string error;
  ASSERT_TRUE(emulator.start(error)) << error;
  struct stat info {};
  ASSERT_EQ(::lstat(options.serial_port.c_str(), &info), 0);
  EXPECT_TRUE(S_ISLNK(info.st_mode));

  scip::UrgClient client;
  ASSERT_TRUE(client.connectSerial(options.serial_port, 115200, 200, error)) << error;
  EXPECT_EQ(client.detectedBaud(), 115200);
  std::map<std::string, std::string> ii;
  ASSERT_TRUE(client.query("II", ii, error)) << error;
  EXPECT_EQ(ii["SBPS"], "USB Full Speed [12Mbps]");
  scip::DataRequest request;
  request.name = "NE";
  size_t steps = 0;
  EXPECT_EQ(streamScans(client, request, 20, steps), 20);
  EXPECT_EQ(steps, 1081u);
  emulator.stop();
  EXPECT_NE(::lstat(options.serial_port.c_str(), &info), 0) << "the link outlives the emulator";
}

TEST(Serial, Rs232DeviceIsFoundAtItsRateAndSwitchedWithSS) {
  rc::EmulatorOptions options = serialOptions("ttyURG", "URG-04LX-UG01");
  options.serial_link = rc::SerialLink::kRs232;
  options.serial_baud = 19200;
  rc::ScipEmulator emulator(modelOf(options), options);
  std::string error;
  ASSERT_TRUE(emulator.start(error)) << error;
  scip::UrgClient client;
  ASSERT_TRUE(client.connectSerial(options.serial_port, 115200, 200, error)) << error;
  EXPECT_EQ(client.detectedBaud(), 19200);
  // The probe at 115200 went unheard; after SS the device speaks 115200.
  EXPECT_GE(emulator.statistics().unheard_lines, 1u);
  std::map<std::string, std::string> ii;
  ASSERT_TRUE(client.query("II", ii, error)) << error;
  EXPECT_EQ(ii["SBPS"], "115200[bps]");
  scip::DataRequest request;
  request.name = "MD";
  request.start = 44;
  request.end = 725;
  size_t steps = 0;
  EXPECT_EQ(streamScans(client, request, 5, steps), 5);
  EXPECT_EQ(steps, 682u);
}

TEST(Serial, ClientReconnectsAfterThePtyClosesAndReopens) {
  rc::EmulatorOptions options = serialOptions("ttyUST", "UST-10LX");
  options.faults.drop_after_scans = 5;
  rc::ScipEmulator emulator(modelOf(options), options);
  std::string error;
  ASSERT_TRUE(emulator.start(error)) << error;
  scip::DataRequest request;
  request.name = "ME";
  for (int session = 0; session < 2; ++session) {
    scip::UrgClient client;
    // The link moves to a new pty when the old one hangs up; retry as the driver does.
    bool connected = false;
    for (int attempt = 0; attempt < 20 && !connected; ++attempt) {
      connected = client.connectSerial(options.serial_port, 115200, 200, error);
      if (!connected) ::usleep(50000);
    }
    ASSERT_TRUE(connected) << error;
    size_t steps = 0;
    // The hang-up drops what the pty still held, as an unplugged device loses its last bytes.
    const int received = streamScans(client, request, 10, steps);
    EXPECT_GE(received, 4) << "session " << session;
    EXPECT_LE(received, 5) << "session " << session;
    EXPECT_EQ(steps, 1081u);
  }
  EXPECT_GE(emulator.statistics().sessions, 2u);
}

TEST(Serial, RefusesToReplaceAFileAndNamesBadPorts) {
  const std::string path = linkPath("not_a_link");
  std::ofstream(path) << "data";
  rc::EmulatorOptions options = serialOptions("unused", "UTM-30LX-EW");
  options.serial_port = path;
  rc::ScipEmulator emulator(modelOf(options), options);
  std::string error;
  EXPECT_FALSE(emulator.start(error));
  EXPECT_NE(error.find("not a symbolic link"), std::string::npos) << error;

  scip::UrgClient client;
  EXPECT_FALSE(client.connectSerial(linkPath("missing"), 115200, 100, error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
  // A regular file is no terminal.
  EXPECT_FALSE(client.connectSerial(path, 115200, 100, error));
  EXPECT_NE(error.find("not a terminal"), std::string::npos) << error;
  EXPECT_FALSE(scip::isScipBaudRate(9600));
  EXPECT_TRUE(scip::isScipBaudRate(750000));
}
