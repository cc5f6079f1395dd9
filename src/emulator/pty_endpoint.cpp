#include "reflection_classifier/emulator/pty_endpoint.h"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "reflection_classifier/scip/serial.h"

namespace reflection_classifier {
namespace emulator {

PtyEndpoint::~PtyEndpoint() { close(); }

bool PtyEndpoint::open(const std::string& link_path, std::string& error) {
  struct stat info {};
  if (::lstat(link_path.c_str(), &info) == 0 && !S_ISLNK(info.st_mode)) {
    error = link_path + " exists and is not a symbolic link; not replacing it";
    return false;
  }
  link_path_ = link_path;
  return create(error);
}

bool PtyEndpoint::create(std::string& error) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  char name[128];
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0 ||
      ::ptsname_r(master, name, sizeof(name)) != 0) {
    error = std::string("cannot create a pseudo-terminal: ") + std::strerror(errno);
    if (master >= 0) ::close(master);
    return false;
  }
  // Settings made on the master apply to the slave: raw, so that the line discipline neither
  // echoes the client's commands back nor rewrites line ends before the client configures it.
  if (!scip::makeRaw(master, error)) {
    ::close(master);
    return false;
  }
  // Link through a temporary name and rename it over the old link: clients never find the
  // path missing.
  const std::string temporary = link_path_ + ".new";
  ::unlink(temporary.c_str());
  if (::symlink(name, temporary.c_str()) != 0 || ::rename(temporary.c_str(), link_path_.c_str())) {
    error = "cannot link " + link_path_ + " to " + name + ": " + std::strerror(errno);
    ::unlink(temporary.c_str());
    ::close(master);
    return false;
  }
  slave_name_ = name;
  pending_master_ = master;
  return true;
}

std::unique_ptr<scip::Connection> PtyEndpoint::accept(std::string& error) {
  if (pending_master_ < 0 && !create(error)) return nullptr;
  auto connection = std::make_unique<scip::Connection>(pending_master_);
  pending_master_ = -1;
  return connection;
}

void PtyEndpoint::close() {
  if (pending_master_ >= 0) ::close(pending_master_);
  pending_master_ = -1;
  if (!link_path_.empty()) ::unlink(link_path_.c_str());
  link_path_.clear();
}

}  // namespace emulator
}  // namespace reflection_classifier
