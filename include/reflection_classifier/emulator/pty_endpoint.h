// The emulator's serial port: a pseudo-terminal whose slave side is linked at a path of the
// user's choice (as udev links /dev/ttyACM0 to a stable name). Each session gets a new pty:
// when the client closes the port, or the emulator hangs up, the link moves to a fresh one,
// which is what a client sees when a USB device is unplugged and plugged in again. Linux only.
#pragma once

#include <memory>
#include <string>

#include "reflection_classifier/scip/connection.h"

namespace reflection_classifier {
namespace emulator {

class PtyEndpoint {
 public:
  PtyEndpoint() = default;
  ~PtyEndpoint();
  PtyEndpoint(const PtyEndpoint&) = delete;
  PtyEndpoint& operator=(const PtyEndpoint&) = delete;

  // Creates the first pty and links `link_path` to it. Refuses to replace anything at
  // `link_path` that is not a symbolic link.
  bool open(const std::string& link_path, std::string& error);
  // The master side of a new pty for the next session; the link points to its slave.
  std::unique_ptr<scip::Connection> accept(std::string& error);
  void close();
  const std::string& slaveName() const { return slave_name_; }

 private:
  bool create(std::string& error);

  std::string link_path_;
  std::string slave_name_;
  int pending_master_ = -1;  // created for the next accept()
};

}  // namespace emulator
}  // namespace reflection_classifier
