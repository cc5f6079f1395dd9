// SCIP 2.0 codec and reply parser: spec vectors byte-exact, every rejection with its reason.
#include <gtest/gtest.h>

#include "reflection_classifier/scip/codec.h"
#include "reflection_classifier/scip/protocol.h"

namespace rc = reflection_classifier::scip;

TEST(ScipCodec, SpecificationVectors) {
  EXPECT_EQ(rc::encode(1234, 2), "CB");
  EXPECT_EQ(rc::encode(5432, 3), "1Dh");
  EXPECT_EQ(rc::encode(16000000, 4), "m2@0");
  EXPECT_EQ(rc::withChecksum("00"), "00P");
  EXPECT_EQ(rc::withChecksum("99"), "99b");
  uint32_t value = 0;
  ASSERT_TRUE(rc::decode("CB", 2, value));
  EXPECT_EQ(value, 1234u);
  ASSERT_TRUE(rc::decode("1Dh", 3, value));
  EXPECT_EQ(value, 5432u);
  ASSERT_TRUE(rc::decode("m2@0", 4, value));
  EXPECT_EQ(value, 16000000u);
}

TEST(ScipCodec, RoundTripOverTheWholeRange) {
  for (uint32_t v = 0; v < (1u << 18); v += 7) {
    uint32_t back = 0;
    ASSERT_TRUE(rc::decode(rc::encode(v, 3).c_str(), 3, back)) << v;
    ASSERT_EQ(back, v) << v;
  }
  uint32_t ignored;
  EXPECT_FALSE(
      rc::decode("\x2f"
                 "00",
                 3, ignored));
  EXPECT_FALSE(rc::decode("0p0", 3, ignored));
  EXPECT_EQ(rc::encode(1u << 20, 3), "ooo");  // clamped to the largest code
}

TEST(ScipCodec, DataBlocksOf64WithChecksums) {
  const std::string payload(130, '0');
  std::string out;
  rc::appendDataBlocks(payload, out);
  // 64 + 64 + 2 characters, each line with checksum and LF.
  ASSERT_EQ(out.size(), 130u + 3 * 2);
  EXPECT_EQ(out.substr(64, 2), std::string(1, rc::checksum(payload.substr(0, 64))) + "\n");
  EXPECT_EQ(out.substr(out.size() - 4), "00" + std::string(1, rc::checksum("00")) + "\n");
}

TEST(ScipProtocol, CommandFormatting) {
  rc::DataRequest md;
  md.name = "MD";
  md.start = 0;
  md.end = 1080;
  md.cluster = 1;
  md.count = 0;
  EXPECT_EQ(rc::formatDataCommand(md), "MD0000108001000");
  rc::DataRequest ge;
  ge.name = "GE";
  ge.start = 44;
  ge.end = 725;
  ge.cluster = 3;
  ge.tag = "abc";
  EXPECT_EQ(rc::formatDataCommand(ge), "GE0044072503;abc");
}

namespace {

rc::DataRequest multiEchoRequest(int steps) {
  rc::DataRequest request;
  request.name = "NE";
  request.start = 0;
  request.end = steps - 1;
  return request;
}

rc::EchoRecord sampleRecord(int steps) {
  rc::EchoRecord record;
  record.timestamp_ms = 0xABCDE;
  for (int i = 0; i < steps; ++i) {
    record.offsets.push_back(record.distance_mm.size());
    for (int k = 0; k <= i % 3; ++k) {
      record.distance_mm.push_back(1000 + 10 * i + 300 * k);
      record.intensity.push_back(500 + i + k);
    }
  }
  record.offsets.push_back(record.distance_mm.size());
  return record;
}

}  // namespace

TEST(ScipProtocol, MultiEchoReplyRoundTripByteExact) {
  const rc::DataRequest request = multiEchoRequest(3);
  rc::EchoRecord record;
  record.timestamp_ms = 1234;
  record.offsets = {0, 1, 3, 4};
  record.distance_mm = {5432, 1234, 5432, 1};
  record.intensity = {1234, 0, 1, 2};
  const std::string reply = rc::formatDataReply(request, 0, "99", record);
  // Echo, status, time stamp, then step 0 "1Dh0CB", step 1 "0CB000&1Dh001", step 2 "001002".
  const std::string data =
      "1Dh0CB"
      "0CB000&1Dh001"
      "001002";
  const std::string expected = "NE0000000201000\n99b\n" + rc::withChecksum(rc::encode(1234, 4)) +
                               "\n" + data + rc::checksum(data) + "\n\n";
  EXPECT_EQ(reply, expected);

  rc::EchoRecord back;
  std::string status, error;
  ASSERT_TRUE(rc::parseDataReply(reply, request, back, status, error)) << error;
  EXPECT_EQ(back.timestamp_ms, 1234u);
  EXPECT_EQ(back.offsets, record.offsets);
  EXPECT_EQ(back.distance_mm, record.distance_mm);
  EXPECT_EQ(back.intensity, record.intensity);
}

TEST(ScipProtocol, FullScanRoundTrip) {
  const rc::DataRequest request = multiEchoRequest(1081);
  const rc::EchoRecord record = sampleRecord(1081);
  const std::string reply = rc::formatDataReply(request, 0, "99", record);
  rc::EchoRecord back;
  std::string status, error;
  ASSERT_TRUE(rc::parseDataReply(reply, request, back, status, error)) << error;
  EXPECT_EQ(back.steps(), 1081u);
  EXPECT_EQ(back.distance_mm, record.distance_mm);
  EXPECT_EQ(back.intensity, record.intensity);
  EXPECT_EQ(back.timestamp_ms, record.timestamp_ms);
}

class ScipRejection : public ::testing::Test {
 protected:
  void SetUp() override {
    request = multiEchoRequest(100);
    reply = rc::formatDataReply(request, 0, "99", sampleRecord(100));
  }
  std::string parseError(const std::string& bytes) {
    rc::EchoRecord record;
    std::string status, error;
    EXPECT_FALSE(rc::parseDataReply(bytes, request, record, status, error));
    return error;
  }
  rc::DataRequest request;
  std::string reply;
};

TEST_F(ScipRejection, WrongDataChecksum) {
  std::string bad = reply;
  const size_t line_end =
      bad.find('\n', bad.find('\n', bad.find('\n', bad.find('\n') + 1) + 1) + 1);
  bad[line_end - 1] ^= 1;
  EXPECT_NE(parseError(bad).find("checksum"), std::string::npos);
}

TEST_F(ScipRejection, WrongStatusChecksum) {
  std::string bad = reply;
  bad[bad.find('\n') + 3] = 'c';
  EXPECT_NE(parseError(bad).find("status line checksum"), std::string::npos);
}

TEST_F(ScipRejection, ShortAndLongLines) {
  std::string short_line = reply;
  short_line.insert(short_line.find("\n", short_line.find("\n", short_line.find("\n") + 1) + 1) + 1,
                    "0\n");
  EXPECT_NE(parseError(short_line).find("too short"), std::string::npos);

  std::string long_line = reply;
  const size_t third = long_line.find("\n", long_line.find("\n", long_line.find("\n") + 1) + 1) + 1;
  const size_t end = long_line.find('\n', third);
  long_line.insert(end - 1, "00");
  EXPECT_NE(parseError(long_line).find("longer than 65"), std::string::npos);
}

TEST_F(ScipRejection, UnknownStatus) {
  std::string bad = reply;
  const size_t s = bad.find('\n') + 1;
  bad.replace(s, 3, rc::withChecksum("Zz"));
  EXPECT_NE(parseError(bad).find("unknown status"), std::string::npos);
}

TEST_F(ScipRejection, DeviceErrorStatus) {
  std::string bad = reply;
  const size_t s = bad.find('\n') + 1;
  bad.replace(s, 3, rc::withChecksum("10"));
  EXPECT_NE(parseError(bad).find("device status 10"), std::string::npos);
}

TEST_F(ScipRejection, WrongEcho) {
  std::string bad = reply;
  bad[0] = 'M';
  EXPECT_NE(parseError(bad).find("does not match"), std::string::npos);
}

TEST_F(ScipRejection, ValueCountMismatch) {
  rc::DataRequest fewer = request;
  fewer.end = 98;
  const std::string more = rc::formatDataReply(fewer, 0, "99", sampleRecord(100));
  rc::EchoRecord record;
  std::string status, error;
  EXPECT_FALSE(rc::parseDataReply(more, fewer, record, status, error));
  EXPECT_NE(error.find("more values"), std::string::npos) << error;

  rc::DataRequest more_steps = request;
  more_steps.end = 100;
  const std::string fewer_values = rc::formatDataReply(more_steps, 0, "99", sampleRecord(100));
  EXPECT_FALSE(rc::parseDataReply(fewer_values, more_steps, record, status, error));
  EXPECT_NE(error.find("data ends"), std::string::npos) << error;
}

TEST_F(ScipRejection, TruncatedAndGarbageNeverCrash) {
  for (size_t cut = 0; cut < reply.size(); cut += 7) {
    std::string part = reply.substr(0, cut) + "\n\n";
    rc::EchoRecord record;
    std::string status, error;
    EXPECT_FALSE(rc::parseDataReply(part, request, record, status, error)) << cut;
    EXPECT_FALSE(error.empty()) << cut;
  }
  EXPECT_FALSE(parseError("\x01\x7f#garbage\n\n").empty());
  EXPECT_FALSE(parseError("").empty());
}

TEST(ScipProtocol, ParameterLinesAndRequestValidation) {
  rc::Reply reply;
  std::string error;
  const std::string block = "PP\n00P\n" + rc::formatParameterLine("DMIN", "23") + "\n" +
                            rc::formatParameterLine("MODL", "UTM-30LX-EW") + "\n\n";
  ASSERT_TRUE(rc::splitReply(block, reply, error)) << error;
  std::map<std::string, std::string> values;
  ASSERT_TRUE(rc::parseParameters(reply, values, error)) << error;
  EXPECT_EQ(values["DMIN"], "23");
  EXPECT_EQ(values["MODL"], "UTM-30LX-EW");

  rc::DataRequest request;
  std::string status;
  EXPECT_FALSE(rc::parseDataRequest(rc::splitCommand("GD00x0108001"), 1080, request, status));
  EXPECT_EQ(status, "01");
  EXPECT_FALSE(rc::parseDataRequest(rc::splitCommand("GD0000109001"), 1080, request, status));
  EXPECT_EQ(status, "04");
  EXPECT_FALSE(rc::parseDataRequest(rc::splitCommand("GD0100005001"), 1080, request, status));
  EXPECT_EQ(status, "05");
  EXPECT_FALSE(rc::parseDataRequest(rc::splitCommand("MD00001080010x0"), 1080, request, status));
  EXPECT_EQ(status, "07");
  EXPECT_FALSE(rc::parseDataRequest(rc::splitCommand("MD000010"), 1080, request, status));
  EXPECT_EQ(status, "0C");
  ASSERT_TRUE(rc::parseDataRequest(rc::splitCommand("ND0000108001000;tag"), 1080, request, status));
  EXPECT_EQ(request.tag, "tag");
  EXPECT_TRUE(request.multiEcho());
  EXPECT_TRUE(request.continuous());
  EXPECT_FALSE(request.withIntensity());
}
