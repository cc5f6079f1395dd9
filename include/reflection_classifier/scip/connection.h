// A SCIP byte stream over one file descriptor, a TCP socket or a terminal (serial port, USB
// CDC-ACM device, pseudo-terminal): blocking I/O with time-outs that reads LF-delimited lines
// and reply blocks (lines up to an empty line). POSIX only.
#pragma once

#include <memory>
#include <string>
#include <string_view>

namespace reflection_classifier {
namespace scip {

class Connection {
 public:
  // Takes ownership of `fd`.
  explicit Connection(int fd);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  bool send(std::string_view data, std::string& error);
  // Reads up to and including the next "\n\n". Returns false on time-out, close or overflow.
  bool readBlock(std::string& block, int timeout_ms, std::string& error);
  // Reads one line without its terminator (LF, CR or CRLF).
  bool readLine(std::string& line, int timeout_ms, std::string& error);
  // Drops whatever arrived and has not been read (after a baud change, a probe).
  void discardInput();
  void close();
  bool isOpen() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  // A reply larger than this is garbage, not a scan (a 3-echo HE scan is about 22 KB).
  static constexpr size_t kMaxBuffered = 256 * 1024;

 private:
  bool fill(int timeout_ms, std::string& error);

  int fd_;
  bool socket_;  // sockets are written with MSG_NOSIGNAL, terminals with write()
  std::string buffer_;
};

// Connects within `timeout_ms`; nullptr and `error` on failure.
std::unique_ptr<Connection> connectTcp(const std::string& host, int port, int timeout_ms,
                                       std::string& error);

class TcpListener {
 public:
  TcpListener() = default;
  ~TcpListener();
  TcpListener(const TcpListener&) = delete;
  TcpListener& operator=(const TcpListener&) = delete;

  bool listen(const std::string& host, int port, std::string& error);
  // nullptr after `timeout_ms` without a client.
  std::unique_ptr<Connection> accept(int timeout_ms);
  int port() const { return port_; }
  void close();

 private:
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace scip
}  // namespace reflection_classifier
