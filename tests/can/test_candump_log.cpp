// The candump log writer and reader (src/can/, include/hexplorer/can/candump_log.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "hexplorer/can/candump_log.hpp"
#include "hexplorer/can/protocol.hpp"

namespace hexplorer::can {
namespace {

LogRecord record(std::int64_t s, std::uint32_t us, const char* iface, std::uint16_t id,
                 std::initializer_list<int> bytes) {
  LogRecord r;
  r.seconds = s;
  r.microseconds = us;
  r.interface = iface;
  r.frame.id = id;
  r.frame.dlc = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (int b : bytes) r.frame.data[i++] = static_cast<std::uint8_t>(b);
  return r;
}

TEST(CandumpLog, FormatsTheCandumpLine) {
  EXPECT_EQ(format_candump_line(record(1700000000, 123456, "can0", 0x123, {0x00, 0x11})),
            "(1700000000.123456) can0 123#0011");
  EXPECT_EQ(format_candump_line(record(5, 7, "vcan0", 0x7FF, {})), "(5.000007) vcan0 7FF#");
  EXPECT_EQ(format_candump_line(record(0, 0, "can1", 0x011, {0xDE, 0xAD, 0xBE, 0xEF, 1, 2, 3, 0xFF})),
            "(0.000000) can1 011#DEADBEEF010203FF");
}

TEST(CandumpLog, ParsesTheCandumpLine) {
  LogRecord r;
  std::string why;
  ASSERT_TRUE(parse_candump_line("(1700000000.123456) can0 123#0011", r, &why)) << why;
  EXPECT_EQ(r.seconds, 1700000000);
  EXPECT_EQ(r.microseconds, 123456u);
  EXPECT_EQ(r.interface, "can0");
  EXPECT_EQ(r.frame.id, 0x123);
  EXPECT_EQ(r.frame.dlc, 2);
  EXPECT_EQ(r.frame.data[0], 0x00);
  EXPECT_EQ(r.frame.data[1], 0x11);
  EXPECT_DOUBLE_EQ(timestamp(r), 1700000000.123456);
  ASSERT_TRUE(parse_candump_line("(1.000000) vcan0 7ff#deadbeef\r", r, &why)) << why;  // lower case, CRLF
  EXPECT_EQ(r.frame.id, 0x7FF);
  EXPECT_EQ(r.frame.dlc, 4);
  EXPECT_EQ(r.frame.data[3], 0xEF);
  ASSERT_TRUE(parse_candump_line("(2.000000) can0 100#", r, &why)) << why;
  EXPECT_EQ(r.frame.dlc, 0);
}

TEST(CandumpLog, RejectsWhatTheProtocolDoesNotCarryWithAReason) {
  const struct {
    const char* line;
    const char* reason;
  } cases[] = {
      {"1700000000.123456 can0 123#00", "expected '('"},
      {"(1700000000.123456 can0 123#00", "missing ')'"},
      {"(1700000000.12345) can0 123#00", "exactly 6 digits"},
      {"(17x0.123456) can0 123#00", "seconds"},
      {"(1.123456) can0", "missing frame"},
      {"(1.123456) can0 12300", "missing '#'"},
      {"(1.123456) can0 12345678#00", "extended (29-bit)"},
      {"(1.123456) can0 12#00", "3 hex digits"},
      {"(1.123456) can0 G23#00", "not a hex digit"},
      {"(1.123456) can0 800#00", "above 0x7FF"},
      {"(1.123456) can0 123#R", "remote frame"},
      {"(1.123456) can0 123##10011", "CAN FD"},
      {"(1.123456) can0 123#001", "odd number"},
      {"(1.123456) can0 123#001122334455667788", "more than 8 bytes"},
      {"(1.123456) can0 123#0011223344556677_9", "DLC suffix"},
      {"(1.123456) can0 123#00 T", "unexpected text"},
      {"(1.123456) can0 123#0x", "not a hex digit"},
  };
  for (const auto& c : cases) {
    LogRecord r;
    std::string why;
    EXPECT_FALSE(parse_candump_line(c.line, r, &why)) << c.line;
    EXPECT_NE(why.find(c.reason), std::string::npos) << c.line << " -> " << why;
  }
}

TEST(CandumpLog, ReaderErrorsCarryFileAndLine) {
  std::istringstream in(
      "(1700000000.000000) can0 101#2A00001800A86101\n"
      "\n"
      "(1700000000.000137) can0 013#03\n"
      "(1700000000.000274) can0 013#0\n");
  const CandumpReadResult r = read_candump(in, "walk.log");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error, "walk.log:4: data: odd number of hex digits");
  EXPECT_EQ(r.records.size(), 2u);
  EXPECT_EQ(read_candump_file("/nonexistent/dir/x.log").error, "/nonexistent/dir/x.log: cannot open");
}

TEST(CandumpLog, FileRoundTripOfProtocolFrames) {
  std::vector<LogRecord> log;
  Frame f;
  ASSERT_EQ(encode(GaitPhase{1, 2.5, 0.5, false}, f), Status::kOk);
  log.push_back({1700000000, 0, "can0", f});
  ASSERT_EQ(encode(LegFoot{3, 0.1, -0.24, 0.0, 1, 0x40, true}, f), Status::kOk);
  log.push_back({1700000000, 999999, "can0", f});
  ASSERT_EQ(encode(EStop{6, true, true}, f), Status::kOk);
  log.push_back({1700000001, 42, "vcan0", f});
  const std::string path = ::testing::TempDir() + "candump_roundtrip.log";
  std::string error;
  ASSERT_TRUE(write_candump_file(path, log, &error)) << error;
  const CandumpReadResult r = read_candump_file(path);
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.records.size(), log.size());
  for (std::size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(r.records[i].seconds, log[i].seconds);
    EXPECT_EQ(r.records[i].microseconds, log[i].microseconds);
    EXPECT_EQ(r.records[i].interface, log[i].interface);
    EXPECT_EQ(r.records[i].frame, log[i].frame);
  }
  LegFoot foot;
  ASSERT_EQ(decode(r.records[1].frame, foot), Status::kOk);
  EXPECT_EQ(foot.leg, 3);
  EXPECT_DOUBLE_EQ(foot.y, -0.24);
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "(1700000000.000000) can0 101#0100002800A86100");
  std::remove(path.c_str());
}

TEST(CandumpLog, WriterRefusesFramesTheFormatCannotCarry) {
  std::ostringstream out;
  CandumpWriter w(out);
  EXPECT_FALSE(w.write(record(1, 0, "can0", 0x800, {})));
  EXPECT_EQ(w.error(), "identifier above 0x7FF");
  LogRecord r = record(1, 0, "can0", 0x100, {});
  r.frame.dlc = 9;
  EXPECT_FALSE(w.write(r));
  EXPECT_FALSE(w.write(record(1, 1000000, "can0", 0x100, {})));
  EXPECT_FALSE(w.write(record(1, 0, "can 0", 0x100, {})));
  EXPECT_TRUE(w.write(record(1, 0, "can0", 0x100, {1})));
  EXPECT_EQ(w.lines(), 1u);
  EXPECT_EQ(out.str(), "(1.000000) can0 100#01\n");
  std::string error;
  EXPECT_FALSE(write_candump_file("/nonexistent/dir/x.log", {}, &error));
  EXPECT_EQ(error, "/nonexistent/dir/x.log: cannot open for writing");
}

}  // namespace
}  // namespace hexplorer::can
