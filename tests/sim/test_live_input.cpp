// The live supervisory input (include/hexplorer/sim/live_input.hpp, hexplorer-robot's
// --stdin and --joystick): command lines from standard input, the Linux joystick API, and
// the lock-free mailbox between the reader thread and the real-time loop.  The readers are driven through pipes, as they
// would be by a terminal or /dev/input/js0.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <string>
#include <thread>

#include "hexplorer/sim/live_input.hpp"

namespace hexplorer::sim {
namespace {

TEST(RobotInput, CommandLines) {
  gait::BodyInputs in;
  std::string why;
  EXPECT_EQ(parse_input_line("0.01 0 0.05", in, &why), LineKind::kCommand);
  EXPECT_EQ(in.vx, 0.01);
  EXPECT_EQ(in.wy, 0.05);
  EXPECT_EQ(in.heave, 0.0);
  EXPECT_EQ(parse_input_line("  -0.02,0.01\t0 0.005  # crab left, raised", in, &why), LineKind::kCommand);
  EXPECT_EQ(in.vx, -0.02);
  EXPECT_EQ(in.vz, 0.01);
  EXPECT_EQ(in.heave, 0.005);
  EXPECT_EQ(parse_input_line("   # just a comment", in, &why), LineKind::kEmpty);
  EXPECT_EQ(parse_input_line("", in, &why), LineKind::kEmpty);
  EXPECT_EQ(parse_input_line("quit", in, &why), LineKind::kQuit);
  EXPECT_EQ(parse_input_line("0.01 0", in, &why), LineKind::kError);
  EXPECT_EQ(why, "expected vx vz wy [heave], got 2 numbers");
  EXPECT_EQ(parse_input_line("0.01 fast 0", in, &why), LineKind::kError);
  EXPECT_EQ(why, "not a number: 'fast'");
  EXPECT_EQ(parse_input_line("1 2 3 4 5", in, &why), LineKind::kError);
  EXPECT_EQ(why, "more than 4 numbers (vx vz wy [heave])");
  EXPECT_EQ(parse_input_line("0.01 0 nan", in, &why), LineKind::kError);
  EXPECT_EQ(why, "not a number: 'nan'");
  EXPECT_EQ(in.vx, -0.02);  // a bad line leaves the last good command
  EXPECT_EQ(parse_input_line("0.5 -0.5 1.5 -0.065", in, &why), LineKind::kCommand);  // the range's edges are in
  EXPECT_EQ(parse_input_line("5 0 0", in, &why), LineKind::kError);  // outside the physical range
  EXPECT_EQ(why, "vx = 5 m/s is outside [-0.5, 0.5] m/s");
  EXPECT_EQ(parse_input_line("0 0 0 0.1", in, &why), LineKind::kError);
  EXPECT_EQ(why, "heave = 0.1 m is outside [-0.065, 0.065] m");
  EXPECT_EQ(in.vx, 0.5);
}

TEST(RobotInput, MailboxNeverHandsOutATornCommand) {
  InputMailbox box;
  gait::BodyInputs out{9, 9, 9, 9};
  EXPECT_FALSE(box.read(out));  // nothing yet: untouched
  EXPECT_EQ(out.vx, 9.0);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int k = 1; !stop; ++k) box.publish(gait::BodyInputs{1.0 * k, 1.0 * k, 1.0 * k, 1.0 * k});
  });
  int reads = 0, torn = 0;
  while (reads < 200000) {
    if (box.read(out)) {
      ++reads;
      torn += !(out.vx == out.vz && out.vz == out.wy && out.wy == out.heave);
    }
  }
  stop = true;
  writer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_GT(box.updates(), 0u);
}

TEST(RobotInput, LineReaderPublishesCommandsReportsBadLinesAndStopsOnQuit) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const std::string text = "0.01 0 0\n0.01 x 0\n0.02 0.005 0.1\nquit\n0.5 0.5 0.5\n";
  ASSERT_EQ(::write(fds[1], text.data(), text.size()), static_cast<ssize_t>(text.size()));
  InputMailbox box;
  std::atomic<bool> stop{false}, done{false};
  char err_buf[256] = {};
  std::FILE* err = fmemopen(err_buf, sizeof err_buf, "w");
  ASSERT_NE(err, nullptr);
  const int published = run_line_reader(fds[0], "stdin", box, stop, done, err, "hexplorer-robot");
  std::fclose(err);
  EXPECT_EQ(published, 2);  // the line after "quit" is never read as a command
  EXPECT_TRUE(done);
  gait::BodyInputs in;
  ASSERT_TRUE(box.read(in));
  EXPECT_EQ(in.vx, 0.02);
  EXPECT_EQ(in.wy, 0.1);
  EXPECT_STREQ(err_buf, "hexplorer-robot: stdin:2: not a number: 'x' (ignored)\n");
  ::close(fds[0]);
  ::close(fds[1]);
}

TEST(RobotInput, LineReaderEndsAtEndOfFileAndOnStop) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  ASSERT_EQ(::write(fds[1], "0.01 0 0", 8), 8);  // no newline: the last line still counts
  ::close(fds[1]);
  InputMailbox box;
  std::atomic<bool> stop{false}, done{false};
  EXPECT_EQ(run_line_reader(fds[0], "stdin", box, stop, done, stderr, "hexplorer-robot"), 1);
  EXPECT_TRUE(done);
  ::close(fds[0]);
  // an open, silent input: the reader returns within its 100 ms poll once stopped
  ASSERT_EQ(::pipe(fds), 0);
  std::atomic<bool> done2{false};
  std::thread t([&] { run_line_reader(fds[0], "stdin", box, stop, done2, stderr, "hexplorer-robot"); });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  stop = true;
  t.join();
  EXPECT_TRUE(done2);
  ::close(fds[0]);
  ::close(fds[1]);
}

TEST(RobotInput, JoystickEventsDriveTheInputThroughTheMap) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  auto send = [&](std::uint8_t type, std::uint8_t number, std::int16_t value) {
    js_event e{};
    e.type = type;
    e.number = number;
    e.value = value;
    ASSERT_EQ(::write(fds[1], &e, sizeof e), static_cast<ssize_t>(sizeof e));
  };
  send(JS_EVENT_AXIS | JS_EVENT_INIT, 1, 0);  // the driver's initial state
  send(JS_EVENT_BUTTON, 0, 1);                // buttons are not mapped
  send(JS_EVENT_AXIS, 1, -32767);             // stick fully forward: +v_x
  send(JS_EVENT_AXIS, 0, 1000);               // inside the dead zone: 0
  send(JS_EVENT_AXIS, 2, 16384);              // half twist
  send(JS_EVENT_AXIS, 7, 30000);              // an axis no input uses
  ::close(fds[1]);
  InputMailbox box;
  std::atomic<bool> stop{false};
  const JoystickMap map;
  EXPECT_EQ(run_joystick_reader(fds[0], map, box, stop), 4);  // init + three mapped moves
  ::close(fds[0]);
  gait::BodyInputs in;
  ASSERT_TRUE(box.read(in));
  EXPECT_DOUBLE_EQ(in.vx, 0.02);
  EXPECT_EQ(in.vz, 0.0);
  EXPECT_NEAR(in.wy, 0.1 * 16384.0 / 32767.0, 1e-12);
  EXPECT_EQ(in.heave, 0.0);
}

}  // namespace
}  // namespace hexplorer::sim
