// Blocking TCP with time-outs for SCIP: a connection that reads LF-delimited lines and
// reply blocks (lines up to an empty line), and a listener for the emulator. POSIX only.
#pragma once

#include <memory>
#include <string>
#include <string_view>

namespace reflection_classifier {
namespace scip {

class TcpConnection {
 public:
  explicit TcpConnection(int fd);
  ~TcpConnection();
  TcpConnection(const TcpConnection&) = delete;
  TcpConnection& operator=(const TcpConnection&) = delete;

  // Connects within `timeout_ms`; nullptr and `error` on failure.
  static std::unique_ptr<TcpConnection> connect(const std::string& host, int port, int timeout_ms,
                                                std::string& error);

  bool send(std::string_view data, std::string& error);
  // Reads up to and including the next "\n\n". Returns false on time-out, close or overflow.
  bool readBlock(std::string& block, int timeout_ms, std::string& error);
  // Reads one line without its terminator (LF, CR or CRLF).
  bool readLine(std::string& line, int timeout_ms, std::string& error);
  void close();
  bool isOpen() const { return fd_ >= 0; }

  // A reply larger than this is garbage, not a scan (a 3-echo HE scan is about 22 KB).
  static constexpr size_t kMaxBuffered = 256 * 1024;

 private:
  bool fill(int timeout_ms, std::string& error);

  int fd_;
  std::string buffer_;
};

class TcpListener {
 public:
  TcpListener() = default;
  ~TcpListener();
  TcpListener(const TcpListener&) = delete;
  TcpListener& operator=(const TcpListener&) = delete;

  bool listen(const std::string& host, int port, std::string& error);
  // nullptr after `timeout_ms` without a client.
  std::unique_ptr<TcpConnection> accept(int timeout_ms);
  int port() const { return port_; }
  void close();

 private:
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace scip
}  // namespace reflection_classifier
