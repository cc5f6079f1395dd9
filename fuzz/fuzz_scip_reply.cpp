// The driver's side of SCIP: the TCP framing (blocks and lines from a byte stream cut anywhere)
// and every reply parser, on arbitrary bytes.
#include <sys/socket.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include "reflection_classifier/scip/connection.h"
#include "reflection_classifier/scip/protocol.h"

namespace scip = reflection_classifier::scip;

namespace {

scip::DataRequest request(const char* name, int start, int end, int cluster) {
  scip::DataRequest r;
  r.name = name;
  r.start = start;
  r.end = end;
  r.cluster = cluster;
  return r;
}

void parseBlock(std::string_view block) {
  static const scip::DataRequest requests[] = {
      request("ME", 0, 1080, 1), request("HE", 0, 1080, 1), request("GD", 0, 1080, 1),
      request("MD", 100, 200, 3), request("GE", 540, 540, 1)};
  scip::EchoRecord record;
  std::string status, error;
  for (const scip::DataRequest& r : requests) scip::parseDataReply(block, r, record, status, error);
  scip::Reply reply;
  if (!scip::splitReply(block, reply, error)) return;
  std::map<std::string, std::string> values;
  scip::parseParameters(reply, values, error);
  uint32_t timestamp = 0;
  scip::parseTimeReply(reply, timestamp, error);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  parseBlock(bytes);

  // The same bytes through a socket: the first byte picks lines or blocks.
  int fds[2];
  if (size > 200000 || socketpair(AF_UNIX, SOCK_STREAM, 0, fds) != 0) return 0;
  size_t sent = 0;
  while (sent < size) {
    const ssize_t n = write(fds[1], data + sent, size - sent);
    if (n <= 0) break;
    sent += static_cast<size_t>(n);
  }
  close(fds[1]);
  scip::Connection connection(fds[0]);
  std::string piece, error;
  const bool lines = size > 0 && (data[0] & 1);
  for (int i = 0; i < 10000; ++i) {
    const bool ok =
        lines ? connection.readLine(piece, 0, error) : connection.readBlock(piece, 0, error);
    if (!ok) break;
    if (!lines) parseBlock(piece);
  }
  return 0;
}
