#include "reflection_classifier/scip/connection.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace reflection_classifier {
namespace scip {

namespace {

std::string systemError(const char* what) {
  return std::string(what) + ": " + std::strerror(errno);
}

bool waitFor(int fd, short events, int timeout_ms) {
  pollfd pfd{fd, events, 0};
  int result;
  do {
    result = ::poll(&pfd, 1, timeout_ms);
  } while (result < 0 && errno == EINTR);
  return result > 0;
}

}  // namespace

Connection::Connection(int fd) : fd_(fd) {
  struct stat info {};
  socket_ = ::fstat(fd_, &info) == 0 && S_ISSOCK(info.st_mode);
  if (socket_) {
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  }
}

Connection::~Connection() { close(); }

void Connection::discardInput() {
  buffer_.clear();
  if (fd_ < 0) return;
  if (!socket_) ::tcflush(fd_, TCIFLUSH);
  char chunk[4096];
  while (waitFor(fd_, POLLIN, 0) && ::read(fd_, chunk, sizeof(chunk)) > 0) {
  }
}

void Connection::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  buffer_.clear();
}

std::unique_ptr<Connection> connectTcp(const std::string& host, int port, int timeout_ms,
                                       std::string& error) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* result = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &result);
  if (rc != 0) {
    error = "cannot resolve " + host + ": " + gai_strerror(rc);
    return nullptr;
  }
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    ::freeaddrinfo(result);
    error = systemError("socket");
    return nullptr;
  }
  const int flags = ::fcntl(fd, F_GETFL, 0);
  ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
  int connected = ::connect(fd, result->ai_addr, result->ai_addrlen);
  ::freeaddrinfo(result);
  if (connected < 0 && errno == EINPROGRESS) {
    if (!waitFor(fd, POLLOUT, timeout_ms)) {
      ::close(fd);
      error = "connect to " + host + ":" + std::to_string(port) + " timed out";
      return nullptr;
    }
    int so_error = 0;
    socklen_t len = sizeof(so_error);
    ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &so_error, &len);
    errno = so_error;
    connected = so_error == 0 ? 0 : -1;
  }
  if (connected < 0) {
    error = "connect to " + host + ":" + std::to_string(port) + ": " + std::strerror(errno);
    ::close(fd);
    return nullptr;
  }
  ::fcntl(fd, F_SETFL, flags);
  return std::make_unique<Connection>(fd);
}

bool Connection::send(std::string_view data, std::string& error) {
  if (fd_ < 0) {
    error = "not connected";
    return false;
  }
  size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = socket_ ? ::send(fd_, data.data() + sent, data.size() - sent, MSG_NOSIGNAL)
                              : ::write(fd_, data.data() + sent, data.size() - sent);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = systemError("send");
      return false;
    }
    sent += static_cast<size_t>(n);
  }
  return true;
}

bool Connection::fill(int timeout_ms, std::string& error) {
  if (fd_ < 0) {
    error = "not connected";
    return false;
  }
  if (buffer_.size() > kMaxBuffered) {
    error = "more than " + std::to_string(kMaxBuffered) + " bytes without a reply end";
    buffer_.clear();
    return false;
  }
  if (!waitFor(fd_, POLLIN, timeout_ms)) {
    error = "read timed out after " + std::to_string(timeout_ms) + " ms";
    return false;
  }
  char chunk[16384];
  ssize_t n;
  do {
    n = ::read(fd_, chunk, sizeof(chunk));
  } while (n < 0 && errno == EINTR);
  if (n == 0) {
    error = "connection closed by peer";
    return false;
  }
  if (n < 0) {
    // A terminal whose other side closed (a pty's peer, an unplugged USB device) reads EIO.
    error = systemError("read");
    return false;
  }
  buffer_.append(chunk, static_cast<size_t>(n));
  return true;
}

bool Connection::readBlock(std::string& block, int timeout_ms, std::string& error) {
  size_t searched = 0;
  for (;;) {
    const size_t end = buffer_.find("\n\n", searched);
    if (end != std::string::npos) {
      block.assign(buffer_, 0, end + 2);
      buffer_.erase(0, end + 2);
      return true;
    }
    searched = buffer_.empty() ? 0 : buffer_.size() - 1;
    if (!fill(timeout_ms, error)) return false;
  }
}

bool Connection::readLine(std::string& line, int timeout_ms, std::string& error) {
  for (;;) {
    const size_t end = buffer_.find_first_of("\r\n");
    if (end != std::string::npos) {
      line.assign(buffer_, 0, end);
      size_t consumed = end + 1;
      if (buffer_[end] == '\r' && consumed < buffer_.size() && buffer_[consumed] == '\n')
        ++consumed;
      buffer_.erase(0, consumed);
      return true;
    }
    if (!fill(timeout_ms, error)) return false;
  }
}

TcpListener::~TcpListener() { close(); }

void TcpListener::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool TcpListener::listen(const std::string& host, int port, std::string& error) {
  close();
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    error = systemError("socket");
    return false;
  }
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &address.sin_addr) != 1) {
    error = "not an IPv4 address: " + host;
    close();
    return false;
  }
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof(address)) < 0 ||
      ::listen(fd_, 4) < 0) {
    error = systemError(("bind " + host + ":" + std::to_string(port)).c_str());
    close();
    return false;
  }
  socklen_t len = sizeof(address);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &len);
  port_ = ntohs(address.sin_port);
  return true;
}

std::unique_ptr<Connection> TcpListener::accept(int timeout_ms) {
  if (fd_ < 0 || !waitFor(fd_, POLLIN, timeout_ms)) return nullptr;
  const int client = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (client < 0) return nullptr;
  return std::make_unique<Connection>(client);
}

}  // namespace scip
}  // namespace reflection_classifier
