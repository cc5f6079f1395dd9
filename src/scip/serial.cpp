#include "reflection_classifier/scip/serial.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

namespace reflection_classifier {
namespace scip {

namespace {

// termios speed constants of the SCIP rates; Linux has no B250000 or B750000, so those need a
// device driver that maps them and are refused here with a clear error.
const std::vector<std::pair<int, speed_t>>& speeds() {
  static const std::vector<std::pair<int, speed_t>> table = {
      {19200, B19200}, {38400, B38400}, {57600, B57600}, {115200, B115200}, {500000, B500000}};
  return table;
}

speed_t speedOf(int baud) {
  for (const auto& entry : speeds())
    if (entry.first == baud) return entry.second;
  return B0;
}

}  // namespace

const std::vector<int>& scipBaudRates() {
  static const std::vector<int> rates = {19200, 38400, 57600, 115200, 250000, 500000, 750000};
  return rates;
}

bool isScipBaudRate(int baud) {
  const std::vector<int>& rates = scipBaudRates();
  return std::find(rates.begin(), rates.end(), baud) != rates.end();
}

bool makeRaw(int fd, std::string& error) {
  termios settings{};
  if (::tcgetattr(fd, &settings) != 0) {
    error = std::string("not a terminal: ") + std::strerror(errno);
    return false;
  }
  ::cfmakeraw(&settings);
  settings.c_cflag |= CLOCAL | CREAD;
  settings.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  settings.c_cc[VMIN] = 0;  // reads are driven by poll() time-outs, never by the line discipline
  settings.c_cc[VTIME] = 0;
  if (::tcsetattr(fd, TCSANOW, &settings) != 0) {
    error = std::string("cannot configure the terminal: ") + std::strerror(errno);
    return false;
  }
  return true;
}

bool setSerialBaud(int fd, int baud, std::string& error) {
  const speed_t speed = speedOf(baud);
  if (speed == B0) {
    error = "the host cannot set " + std::to_string(baud) + " baud";
    return false;
  }
  termios settings{};
  if (::tcgetattr(fd, &settings) != 0 || ::cfsetispeed(&settings, speed) != 0 ||
      ::cfsetospeed(&settings, speed) != 0 || ::tcsetattr(fd, TCSADRAIN, &settings) != 0) {
    error = "cannot set " + std::to_string(baud) + " baud: " + std::strerror(errno);
    return false;
  }
  return true;
}

int serialBaud(int fd) {
  termios settings{};
  if (::tcgetattr(fd, &settings) != 0) return 0;
  const speed_t speed = ::cfgetospeed(&settings);
  for (const auto& entry : speeds())
    if (entry.second == speed) return entry.first;
  return 0;
}

std::unique_ptr<Connection> openSerial(const std::string& path, int baud, std::string& error) {
  // O_NONBLOCK only for the open itself: a port without carrier would block it (CLOCAL is not
  // set yet); I/O afterwards is blocking with poll() time-outs.
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = "cannot open " + path + ": " + std::strerror(errno);
    return nullptr;
  }
  auto connection = std::make_unique<Connection>(fd);
  std::string why;
  if (!makeRaw(fd, why) || !setSerialBaud(fd, baud, why)) {
    error = path + ": " + why;
    return nullptr;
  }
  const int flags = ::fcntl(fd, F_GETFL, 0);
  ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  connection->discardInput();
  return connection;
}

}  // namespace scip
}  // namespace reflection_classifier
