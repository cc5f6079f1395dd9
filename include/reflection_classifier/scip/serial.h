// SCIP over a serial line: RS-232 ports and USB CDC-ACM devices (/dev/ttyACM*), which take
// the same termios settings and ignore the baud rate. Raw 8N1, no flow control. POSIX only.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "reflection_classifier/scip/connection.h"

namespace reflection_classifier {
namespace scip {

// The bit rates SCIP 2.0 defines for SS, slowest first.
const std::vector<int>& scipBaudRates();
bool isScipBaudRate(int baud);

// Opens `path` (a device or a link to one) raw at `baud`; nullptr and `error` on failure.
std::unique_ptr<Connection> openSerial(const std::string& path, int baud, std::string& error);
// Switches an open terminal to `baud`; false with `error` when the host cannot.
bool setSerialBaud(int fd, int baud, std::string& error);
// Makes a terminal raw 8N1 at its current speed (the emulator's pseudo-terminal).
bool makeRaw(int fd, std::string& error);
// The speed a terminal is set to, 0 when unknown.
int serialBaud(int fd);

}  // namespace scip
}  // namespace reflection_classifier
