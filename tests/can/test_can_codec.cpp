// The header-only CAN codec (include/hexplorer/can/): golden frames computed by hand from
// can/hexplorer.dbc, round trips over every signal's range, the out-of-range policy,
// decode errors, the bus-load budget, and no allocation.
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>

#include "hexplorer/can/protocol.hpp"

namespace hexplorer::can {
namespace {

Frame make(std::uint16_t id, std::initializer_list<int> bytes) {
  Frame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (int b : bytes) f.data[i++] = static_cast<std::uint8_t>(b);
  return f;
}

template <typename T>
Frame encoded(const T& m, Status expect = Status::kOk) {
  Frame f;
  EXPECT_EQ(encode(m, f), expect);
  return f;
}

// ------------------------------------------------------------------ golden frames
// Each expected frame below was worked out by hand from the DBC: raw = round(value/factor),
// two's complement for signed signals, little-endian bytes, start bit = LSB.

TEST(CanGolden, EStopLeg3) {
  // 0x010 + 3; line bit 0, latched bit 1 → 0b11
  EXPECT_EQ(encoded(EStop{3, true, true}), make(0x013, {0x03}));
}

TEST(CanGolden, GaitInput) {
  // tick 5; vx 0.05/1e-5 = 5000 = 0x1388; vz −0.02 → −2000 = 0xF830; wy 0.15/1e-4 = 1500 = 0x05DC
  EXPECT_EQ(encoded(GaitInput{5, 0.05, -0.02, 0.15}), make(0x100, {0x05, 0x88, 0x13, 0x30, 0xF8, 0xDC, 0x05}));
}

TEST(CanGolden, GaitPhase) {
  // tick 0x2A; φ 1.5·2^20 = 0x00180000; β 0.5/2e-5 = 25000 = 0x61A8; reversed → byte 7 bit 0
  EXPECT_EQ(encoded(GaitPhase{0x2A, 1.5, 0.5, true}),
            make(0x101, {0x2A, 0x00, 0x00, 0x18, 0x00, 0xA8, 0x61, 0x01}));
  // φ −0.25 → −262144 = 0xFFFC0000; β 1 → 50000 = 0xC350
  EXPECT_EQ(encoded(GaitPhase{0, -0.25, 1.0, false}),
            make(0x101, {0x00, 0x00, 0x00, 0xFC, 0xFF, 0x50, 0xC3, 0x00}));
  // φ 2048 = 2^31·2^-20 wraps to −2^31 = 0x80000000 (decodes as −2048 ≡ 2048 mod 4096)
  EXPECT_EQ(encoded(GaitPhase{1, 2048.0, 0.0, false}),
            make(0x101, {0x01, 0x00, 0x00, 0x00, 0x80, 0x00, 0x00, 0x00}));
}

TEST(CanGolden, GaitAux) {
  // α π/2 → 15707.96 → 15708 = 0x3D5C; heave −0.005 → −500 = 0xFE0C; dt 0.1/1e-4 = 1000 = 0x03E8
  EXPECT_EQ(encoded(GaitAux{7, std::numbers::pi / 2, -0.005, 0.1}),
            make(0x102, {0x07, 0x5C, 0x3D, 0x0C, 0xFE, 0xE8, 0x03}));
  // α 3π/2 wraps to −π/2 → −15708 = 0xC2A4
  EXPECT_EQ(encoded(GaitAux{7, 3 * std::numbers::pi / 2, -0.005, 0.1}),
            make(0x102, {0x07, 0xA4, 0xC2, 0x0C, 0xFE, 0xE8, 0x03}));
}

TEST(CanGolden, PhaseEstimateLeg1) {
  // φ 1.505·2^20 = 1578106.88 → 1578107 = 0x0018147B; transfer → support bit 0
  EXPECT_EQ(encoded(PhaseEstimate{1, 9, 1.505, false}), make(0x111, {0x09, 0x7B, 0x14, 0x18, 0x00, 0x00}));
}

TEST(CanGolden, LegJointsLeg2) {
  // L1 0.08/2e-6 = 40000 = 0x9C40; L2 n/a = 0xFFFF; θ3 −0.5236 → −5236 = 0xEB8C; φ_L 0.75·2^16 = 0xC000
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(encoded(LegJoints{2, 0.08, nan, -0.5236, 0.75}),
            make(0x202, {0x40, 0x9C, 0xFF, 0xFF, 0x8C, 0xEB, 0x00, 0xC0}));
}

TEST(CanGolden, LegFootLeg6) {
  // x 0.12 → 12000 = 0x2EE0; y −0.24 → −24000 = 0xA240; z 0.01 → 1000 = 0x03E8; tick 200 = 0xC8;
  // switches 0x41 (L1 under, contact) in bits 56–62, support bit 63 → 0xC1
  EXPECT_EQ(encoded(LegFoot{6, 0.12, -0.24, 0.01, 200, 0x41, true}),
            make(0x216, {0xE0, 0x2E, 0x40, 0xA2, 0xE8, 0x03, 0xC8, 0xC1}));
}

TEST(CanGolden, FaultLeg5) {
  // reason 3 (encoder); joint 2 in bits 8–11, mode 5 (walking) in 12–15 → 0x52;
  // value 12.5f = 0x41480000; time 1.234 s → 1234 = 0x04D2
  EXPECT_EQ(encoded(Fault{5, 3, 2, 5, 12.5F, 1.234}),
            make(0x025, {0x03, 0x52, 0x00, 0x00, 0x48, 0x41, 0xD2, 0x04}));
  // no joint → nibble 0xF; mode 7 → 0x7F; time 66.536 s wraps modulo 65.536 to 1.000 s = 0x03E8
  EXPECT_EQ(encoded(Fault{5, 1, kNoJoint, 7, 0.0F, 66.536}),
            make(0x025, {0x01, 0x7F, 0x00, 0x00, 0x00, 0x00, 0xE8, 0x03}));
  // reason 4 (kinematics) in bits 0–3, detail 3 (IK unreachable) in bits 4–7 → 0x34
  EXPECT_EQ(encoded(Fault{5, 4, kNoJoint, 5, 0.0F, 0.0, 3}),
            make(0x025, {0x34, 0x5F, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}));
}

TEST(CanGolden, BrainMessages) {
  // halt, leg 5, leg silent, the next broadcast tick 0x12A (its low 8 bits)
  EXPECT_EQ(encoded(ModeChange{2, 5, 10, 0x2A}), make(0x030, {0x02, 0x05, 0x0A, 0x2A}));
  EXPECT_EQ(encoded(SendUpdate{3, kAllLegsTarget}), make(0x180, {0x03, 0x07, 0x3F}));  // every leg may lift
  EXPECT_EQ(encoded(SendUpdate{3, kAllLegsTarget, 0x2D}), make(0x180, {0x03, 0x07, 0x2D}));  // legs 2, 5 hold
  EXPECT_EQ(encoded(HomeCommand{4}), make(0x300, {0x04}));
  EXPECT_EQ(encoded(Heartbeat{0, 0x1234, 2, 0}), make(0x700, {0x34, 0x12, 0x02, 0x00}));
}

TEST(CanGolden, Homing) {
  // ok 0; reason 6; joint none 0xFF; duration 12.34/0.01 = 1234 = 0x04D2; span 1.0472/1e-4 = 10472 = 0x28E8
  EXPECT_EQ(encoded(HomeResult{4, false, 6, kNoJoint, 12.34, 1.0472}),
            make(0x314, {0x00, 0x06, 0xFF, 0xD2, 0x04, 0xE8, 0x28}));
  // l1 −1 = 0xFFFFFF; l2 39000 = 0x009858; hip 350 = 0x015E
  EXPECT_EQ(encoded(HomeCounts{1, -1, 39000, 350}),
            make(0x321, {0xFF, 0xFF, 0xFF, 0x58, 0x98, 0x00, 0x5E, 0x01}));
}

TEST(CanGolden, RemoteIo) {
  // IO_CMD to leg 3: pwm1 0.5 → 10000 = 0x2710; pwm2 −0.25 → −5000 = 0xEC78; pwm3 1 → 20000 =
  // 0x4E20; brake 0, estop_reset 1 → byte 6 = 0x02; seq 0x7F
  EXPECT_EQ(encoded(IoCommand{3, {0.5, -0.25, 1.0}, false, true, 0x7F}),
            make(0x0C3, {0x10, 0x27, 0x78, 0xEC, 0x20, 0x4E, 0x02, 0x7F}));
  // IO_COUNTS of leg 1: l1 −1 = 0xFFFFFF; l2 39000 = 0x009858; hip 350 = 0x015E — and a count
  // beyond 24 bits goes out as its low bits: 2^24 + 5 → 5
  EXPECT_EQ(encoded(IoCounts{1, -1, 39000, 350}), make(0x0D1, {0xFF, 0xFF, 0xFF, 0x58, 0x98, 0x00, 0x5E, 0x01}));
  EXPECT_EQ(encoded(IoCounts{1, (1 << 24) + 5, 0, 0}), make(0x0D1, {0x05, 0, 0, 0, 0, 0, 0, 0}));
  // IO_STATE of leg 6: switches E-stop line + foot contact = 0x50, brake → bit 7: 0xD0; seq 9; tick 200
  EXPECT_EQ(encoded(IoState{6, 0x50, true, 9, 200}), make(0x0E6, {0xD0, 0x09, 0xC8}));
}

TEST(CanRange, CountsUnwrapNextToTheLast) {
  for (int bits : {16, 24})
    for (std::int32_t last : {0, 1000, -70000, 8388000, -2147483000, 2147483000})
      for (std::int32_t step : {0, 1, -1, 300, -300, (1 << (bits - 1)) - 1, -(1 << (bits - 1))}) {
        const std::int64_t next64 = static_cast<std::int64_t>(last) + step;
        if (next64 > INT32_MAX || next64 < INT32_MIN) continue;
        const auto next = static_cast<std::int32_t>(next64);
        EXPECT_EQ(unwrap_count(wrap_count(next, bits), last, bits), next) << bits << " " << last << " " << step;
      }
}

TEST(CanGolden, JointRunLeg2) {
  // count −1 = 0xFFFFFFFF; pwm 0.5/5e-5 = 10000 = 0x2710; joint 2 (hip) in bits 48–49; tick 0x10
  EXPECT_EQ(encoded(JointRun{2, -1, 0.5, 2, 0x10}), make(0x342, {0xFF, 0xFF, 0xFF, 0xFF, 0x10, 0x27, 0x02, 0x10}));
  // count 100000 = 0x000186A0; pwm −1 → −20000 = 0xB1E0; joint 0
  EXPECT_EQ(encoded(JointRun{6, 100000, -1.0, 0, 0}), make(0x346, {0xA0, 0x86, 0x01, 0x00, 0xE0, 0xB1, 0x00, 0x00}));
}

TEST(CanGolden, DecodeGoldenFrames) {
  LegFoot foot;
  ASSERT_EQ(decode(make(0x216, {0xE0, 0x2E, 0x40, 0xA2, 0xE8, 0x03, 0xC8, 0xC1}), foot), Status::kOk);
  EXPECT_EQ(foot.leg, 6);
  EXPECT_DOUBLE_EQ(foot.x, 0.12);
  EXPECT_DOUBLE_EQ(foot.y, -0.24);
  EXPECT_DOUBLE_EQ(foot.z, 0.01);
  EXPECT_EQ(foot.tick, 200);
  EXPECT_EQ(foot.switches, 0x41);
  EXPECT_TRUE(foot.support);
  LegJoints j;
  ASSERT_EQ(decode(make(0x202, {0x40, 0x9C, 0xFF, 0xFF, 0x8C, 0xEB, 0x00, 0xC0}), j), Status::kOk);
  EXPECT_EQ(j.leg, 2);
  EXPECT_DOUBLE_EQ(j.L1, 0.08);
  EXPECT_TRUE(std::isnan(j.L2));
  EXPECT_DOUBLE_EQ(j.theta3, -0.5236);
  EXPECT_DOUBLE_EQ(j.phi_L, 0.75);
  GaitPhase g;
  ASSERT_EQ(decode(make(0x101, {0x01, 0x00, 0x00, 0x00, 0x80, 0x00, 0x00, 0x00}), g), Status::kOk);
  EXPECT_DOUBLE_EQ(g.phi, -2048.0);
  Fault fault;
  ASSERT_EQ(decode(make(0x025, {0x01, 0x7F, 0x00, 0x00, 0x00, 0x00, 0xE8, 0x03}), fault), Status::kOk);
  EXPECT_EQ(fault.joint, kNoJoint);
  EXPECT_EQ(fault.mode, 7);
  EXPECT_DOUBLE_EQ(fault.time, 1.0);
}

// ------------------------------------------------------------------ every signal's range

// Encodes `value` into signal `i` of message `m` (others zero / their minimum), decodes it.
Status round_trip(const MessageSpec& m, int i, double value, double& back) {
  double v[kMaxSignals] = {};
  for (int k = 0; k < m.num_signals; ++k) v[k] = m.signals[k].kind == SignalKind::kEnum ? m.signals[k].min : 0.0;
  v[i] = value;
  Frame f;
  const Status s = encode_values(m, m.first_node, v, f);
  if (!ok(s)) return s;
  double out[kMaxSignals];
  const MessageSpec* dm = nullptr;
  std::uint8_t node = 0;
  EXPECT_EQ(decode_values(f, dm, node, out), Status::kOk);
  EXPECT_EQ(dm, &m);
  EXPECT_EQ(node, m.first_node);
  back = out[i];
  return s;
}

TEST(CanRange, EverySignalMinMaxAndResolution) {
  for (const MessageSpec& m : kMessages) {
    for (int i = 0; i < m.num_signals; ++i) {
      const SignalSpec& s = m.signals[i];
      SCOPED_TRACE(std::string(m.name) + "." + s.name);
      double back = 0;
      if (s.kind == SignalKind::kFloat32) {
        for (double x : {0.0, -1.5, 12.5, 3.0e38, -3.0e38}) {
          ASSERT_EQ(round_trip(m, i, x, back), Status::kOk);
          EXPECT_EQ(back, static_cast<double>(static_cast<float>(x)));
        }
        continue;
      }
      if (s.kind == SignalKind::kEnum) {
        for (double x = s.min; x <= s.max; x += 1) {
          ASSERT_EQ(round_trip(m, i, x, back), Status::kOk);
          EXPECT_EQ(back, x);
        }
        continue;
      }
      const double lo = static_cast<double>(raw_min(s)) * s.factor + s.offset;
      const double hi = static_cast<double>(raw_max(s)) * s.factor + s.offset;
      // the DBC's stated range is the representable one
      EXPECT_NEAR(s.min, lo, 1e-9 * std::max(1.0, std::abs(lo)));
      EXPECT_NEAR(s.max, hi, 1e-9 * std::max(1.0, std::abs(hi)));
      // an angle wraps: its usable range is [−π, π), here the steps ±31415 inside it
      const double hi_ok = s.kind == SignalKind::kAngle ? 31415 * s.factor : hi;
      const double lo_ok = s.kind == SignalKind::kAngle ? -31415 * s.factor : lo;
      for (double x : {lo_ok, hi_ok, 0.0, s.factor, -s.factor, 7 * s.factor, lo_ok + s.factor, hi_ok - s.factor}) {
        if (x < lo_ok || x > hi_ok) continue;
        ASSERT_EQ(round_trip(m, i, x, back), Status::kOk) << x;
        EXPECT_NEAR(back, x, 1e-9 * s.factor + 1e-12 * std::abs(x)) << x;
      }
      // any value within the range comes back within half a step
      for (int k = 1; k < 200; ++k) {
        const double x = lo_ok + (hi_ok - lo_ok) * k / 200.0 + 0.3 * s.factor;
        if (x > hi_ok) continue;
        ASSERT_TRUE(ok(round_trip(m, i, x, back)));
        EXPECT_LE(std::abs(back - x), 0.5 * s.factor * (1 + 1e-9)) << x;
      }
    }
  }
}

TEST(CanRange, OutOfRangeSaturatesScaledSignals) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const MessageSpec& m : kMessages) {
    for (int i = 0; i < m.num_signals; ++i) {
      const SignalSpec& s = m.signals[i];
      if (s.kind != SignalKind::kScaled) continue;
      SCOPED_TRACE(std::string(m.name) + "." + s.name);
      const double lo = static_cast<double>(raw_min(s)) * s.factor + s.offset;
      const double hi = static_cast<double>(raw_max(s)) * s.factor + s.offset;
      double back = 0;
      EXPECT_EQ(round_trip(m, i, hi + 10 * s.factor, back), Status::kSaturated);
      EXPECT_DOUBLE_EQ(back, hi);  // saturates at the largest value, never the n/a code
      EXPECT_EQ(round_trip(m, i, lo - 10 * s.factor, back), Status::kSaturated);
      EXPECT_DOUBLE_EQ(back, lo);
      EXPECT_EQ(round_trip(m, i, inf, back), Status::kSaturated);
      EXPECT_DOUBLE_EQ(back, hi);
      EXPECT_EQ(round_trip(m, i, -inf, back), Status::kSaturated);
      EXPECT_DOUBLE_EQ(back, lo);
      const Status nan = round_trip(m, i, std::numeric_limits<double>::quiet_NaN(), back);
      if (s.has_na) {
        EXPECT_EQ(nan, Status::kOk);
        EXPECT_TRUE(std::isnan(back));
      } else {
        EXPECT_EQ(nan, Status::kInvalidValue);
      }
    }
  }
}

TEST(CanRange, EnumsOutsideTheirSetAreErrors) {
  Frame f = make(0x123, {1});
  const Frame before = f;
  EXPECT_EQ(encode(Fault{1, 13, 0, 0, 0.0F, 0.0}, f), Status::kInvalidValue);  // no reason 13
  EXPECT_EQ(encode(Fault{1, 0, 3, 0, 0.0F, 0.0}, f), Status::kInvalidValue);   // no joint 3
  EXPECT_EQ(encode(ModeChange{7, 0, 0}, f), Status::kInvalidValue);  // requests 0–6 (6: park)
  EXPECT_EQ(encode(Fault{1, 0, 0, 12, 0.0F, 0.0}, f), Status::kInvalidValue);  // leg modes 0–11 (11: parked)
  EXPECT_EQ(encode(SendUpdate{0, 0}, f), Status::kInvalidValue);
  EXPECT_EQ(encode(HomeCommand{7}, f), Status::kInvalidValue);
  EXPECT_EQ(encode(EStop{0, true, true}, f), Status::kInvalidValue);  // leg 0 is the brain
  EXPECT_EQ(encode(LegJoints{7, 0, 0, 0, 0}, f), Status::kInvalidValue);
  EXPECT_EQ(encode(Heartbeat{7, 0, 0, 0}, f), Status::kInvalidValue);
  EXPECT_EQ(f, before);  // nothing written on an error
  // decoding a raw value outside the set
  Fault fault;
  EXPECT_EQ(decode(make(0x021, {0x0D, 0x00, 0, 0, 0, 0, 0, 0}), fault), Status::kBadValue);  // reason 13
  EXPECT_EQ(decode(make(0x021, {0x00, 0x03, 0, 0, 0, 0, 0, 0}), fault), Status::kBadValue);  // joint 3
  ModeChange mc;
  EXPECT_EQ(decode(make(0x030, {0x07, 0x00, 0x00, 0x00}), mc), Status::kBadValue);
  EXPECT_EQ(decode(make(0x030, {0x06, 0x05, 0x00, 0xFF}), mc), Status::kOk);  // park leg 5
  EXPECT_EQ(mc.request, 6);
  EXPECT_EQ(mc.tick, 0xFF);
  // the 3-byte frame without the tick is not this protocol's
  EXPECT_EQ(decode(make(0x030, {0x06, 0x05, 0x00}), mc), Status::kBadLength);
}

TEST(CanRange, PhaseWrapsModulo4096CyclesAndUnwraps) {
  for (double phi : {0.0, 0.005, 1.25, 2047.5, 2048.25, 4095.9, 10000.125, -3.75, -5000.5}) {
    SCOPED_TRACE(phi);
    PhaseEstimate back;
    ASSERT_EQ(decode(encoded(PhaseEstimate{2, 1, phi, true}), back), Status::kOk);
    EXPECT_GE(back.phi, -2048.0);
    EXPECT_LT(back.phi, 2048.0);
    const double frac = phi - std::floor(phi), back_frac = back.phi - std::floor(back.phi);
    EXPECT_NEAR(back_frac, frac, 1e-6);                        // φ mod 1 survives the wrap
    EXPECT_NEAR(unwrap_phase(back.phi, phi + 0.3), phi, 1e-6);  // next to a reference
  }
}

TEST(CanRange, AngleWrapsIntoMinusPiPi) {
  for (double a : {0.0, 3.0, -3.0, std::numbers::pi, -std::numbers::pi, 7.0, -7.0, 100.0}) {
    GaitAux back;
    ASSERT_EQ(decode(encoded(GaitAux{0, a, 0, 0}), back), Status::kOk);
    EXPECT_NEAR(std::remainder(back.alpha - a, 2 * std::numbers::pi), 0.0, 0.5e-4 + 1e-12) << a;
  }
  Frame f;
  EXPECT_EQ(encode(GaitAux{0, std::numeric_limits<double>::quiet_NaN(), 0, 0}, f), Status::kInvalidValue);
}

TEST(CanRoundTrip, TypedMessages) {
  auto same = [](auto in) {
    decltype(in) out{};
    EXPECT_EQ(decode(encoded(in), out), Status::kOk);
    return out;
  };
  const Fault f = same(Fault{4, 9, 1, 6, -2.25F, 12.345});
  EXPECT_EQ(f.leg, 4);
  EXPECT_EQ(f.reason, 9);
  EXPECT_EQ(f.joint, 1);
  EXPECT_EQ(f.mode, 6);
  EXPECT_EQ(f.value, -2.25F);
  EXPECT_NEAR(f.time, 12.345, 1e-9);
  const HomeResult h = same(HomeResult{6, true, 0, 2, 30.5, 1.05});
  EXPECT_TRUE(h.ok);
  EXPECT_EQ(h.joint, 2);
  EXPECT_NEAR(h.duration, 30.5, 1e-9);
  EXPECT_NEAR(h.hip_span, 1.05, 1e-9);
  const HomeCounts c = same(HomeCounts{3, -8388608, 8388607, -350});
  EXPECT_EQ(c.l1, -8388608);
  EXPECT_EQ(c.l2, 8388607);
  EXPECT_EQ(c.hip, -350);
  const IoCommand ic = same(IoCommand{2, {0.99995, -1.0, 0.0}, true, false, 255});
  EXPECT_NEAR(ic.pwm[0], 0.99995, 1e-12);
  EXPECT_EQ(ic.pwm[1], -1.0);
  EXPECT_TRUE(ic.brake);
  EXPECT_EQ(ic.seq, 255);
  const IoCounts io = same(IoCounts{5, -8388608, 8388607, -32768});
  EXPECT_EQ(io.l1, -8388608);
  EXPECT_EQ(io.hip, -32768);
  const IoState st = same(IoState{4, 0x7F, false, 1, 2});
  EXPECT_EQ(st.switches, 0x7F);
  EXPECT_FALSE(st.brake);
  const JointRun r = same(JointRun{4, -2147483647 - 1, -0.73215, 1, 255});
  EXPECT_EQ(r.count, -2147483647 - 1);
  EXPECT_NEAR(r.pwm, -0.73215, 2.5e-5);
  EXPECT_EQ(r.joint, 1);
  EXPECT_EQ(r.tick, 255);
  const Heartbeat hb = same(Heartbeat{6, 65535, 7, 11});
  EXPECT_EQ(hb.node, 6);
  EXPECT_EQ(hb.counter, 65535);
  const EStop e = same(EStop{2, true, false});
  EXPECT_EQ(e.leg, 2);
  EXPECT_TRUE(e.line);
  EXPECT_FALSE(e.latched);
  const GaitInput g = same(GaitInput{255, -0.1, 0.2, -0.15});
  EXPECT_EQ(g.tick, 255);
  EXPECT_NEAR(g.vx, -0.1, 5e-6);
  EXPECT_NEAR(g.vz, 0.2, 5e-6);
  EXPECT_NEAR(g.wy, -0.15, 5e-5);
}

// ------------------------------------------------------------------ decode errors

TEST(CanDecode, RejectsUnknownIdsLengthsAndOtherMessages) {
  GaitInput g;
  EXPECT_EQ(decode(make(0x000, {0}), g), Status::kUnknownId);
  EXPECT_EQ(decode(make(0x017, {0}), g), Status::kUnknownId);  // no leg 7
  EXPECT_EQ(decode(make(0x100, {1, 2, 3}), g), Status::kBadLength);
  EXPECT_EQ(decode(make(0x101, {0, 0, 0, 0, 0, 0, 0, 0}), g), Status::kWrongMessage);
  // every identifier: the table agrees with find_message
  int known = 0;
  for (std::uint16_t id = 0; id <= kMaxStandardId; ++id) {
    std::uint8_t node = 0;
    const MessageSpec* m = find_message(id, node);
    if (m == nullptr) continue;
    ++known;
    EXPECT_EQ(can_id(m->message, node), id);
  }
  EXPECT_EQ(known, 79);  // 11 per-leg messages (66; IO_CMD is addressed to a leg), 6 from the brain, the heartbeat from all 7
}

TEST(CanPriority, EStopAndFaultsWinArbitration) {
  const auto lowest_other = [] {
    std::uint16_t lo = kMaxStandardId;
    for (const MessageSpec& m : kMessages)
      if (m.message != MessageId::kEStop && m.message != MessageId::kFault)
        lo = std::min<std::uint16_t>(lo, static_cast<std::uint16_t>(m.base_id + m.first_node));
    return lo;
  }();
  EXPECT_LT(can_id(MessageId::kEStop, kLastLeg), can_id(MessageId::kFault, kFirstLeg));
  EXPECT_LT(can_id(MessageId::kFault, kLastLeg), lowest_other);
  EXPECT_LT(can_id(MessageId::kModeChange, 0), can_id(MessageId::kGaitInput, 0));
  // identifiers are listed in priority order and never overlap
  for (std::size_t i = 1; i < kMessages.size(); ++i)
    EXPECT_GT(kMessages[i].base_id + kMessages[i].first_node, kMessages[i - 1].base_id + kMessages[i - 1].last_node);
  for (const MessageSpec& m : kMessages) EXPECT_LE(m.base_id + m.last_node, kMaxStandardId);
}

// ------------------------------------------------------------------ bus load

TEST(CanBusLoad, FrameTimesAndBudget) {
  EXPECT_EQ(frame_bits_nominal(8), 111);
  EXPECT_EQ(frame_bits_worst(8), 135);
  EXPECT_EQ(frame_bits_worst(0), 55);
  EXPECT_EQ(frame_bits_worst(1), 65);
  // docs/can-protocol.md: 187,900 bit/s worst case, 154,700 bit/s without stuff bits
  EXPECT_DOUBLE_EQ(periodic_bits_per_second(true), 187900.0);
  EXPECT_DOUBLE_EQ(periodic_bits_per_second(false), 154700.0);
  EXPECT_LT(periodic_bus_load(true), 0.30);
  // Remote leg I/O (docs/can-protocol.md): 6 legs × 100 Hz × (IO_CMD 8 + IO_COUNTS 8 + IO_STATE
  // 3 bytes) = 6 × 100 × (135 + 135 + 85) worst-case bits
  EXPECT_EQ(frame_bits_worst(3), 85);
  EXPECT_DOUBLE_EQ(io_bits_per_second(true), 213000.0);
  EXPECT_LT(io_bits_per_second(true) / kBitrate, 0.30);
}

TEST(CanBusLoad, CycleTimesAreTheRates) {
  // A message of the walking budget runs at its cycle rate; one outside it (rate 0) is on
  // event or periodic in another configuration.  docs/can-protocol.md's rates:
  for (const MessageSpec& m : kMessages) {
    SCOPED_TRACE(m.name);
    if (m.rate_hz > 0) {
      EXPECT_EQ(m.rate_hz, m.cycle_hz);
    }
    EXPECT_EQ(cycle_time_ms(m), m.cycle_hz > 0 ? static_cast<int>(1000 / m.cycle_hz) : 0);
  }
  for (MessageId id : {MessageId::kIoCommand, MessageId::kIoCounts, MessageId::kIoState, MessageId::kSendUpdate,
                       MessageId::kLegJoints, MessageId::kLegFoot, MessageId::kJointRun})
    EXPECT_EQ(cycle_time_ms(spec(id)), 10) << spec(id).name;  // 100 Hz, the leg nodes' tick
  for (MessageId id : {MessageId::kGaitInput, MessageId::kGaitPhase, MessageId::kGaitAux, MessageId::kPhaseEstimate,
                       MessageId::kHeartbeat})
    EXPECT_EQ(cycle_time_ms(spec(id)), 100) << spec(id).name;  // 10 Hz, the gait loop
  for (MessageId id : {MessageId::kEStop, MessageId::kFault, MessageId::kModeChange, MessageId::kHomeCommand,
                       MessageId::kHomeResult, MessageId::kHomeCounts})
    EXPECT_EQ(cycle_time_ms(spec(id)), 0) << spec(id).name;  // on event
}

// ------------------------------------------------------------------ real time

// Every message of the protocol (all 18 of kMessages), 1,000 times each: encoded from its
// struct, decoded back to it and through the generic decoder, inside the counted region;
// each message is asserted by its name as round-tripped there.
TEST(CanRealTime, EveryMessageEncodesAndDecodesWithoutAllocating) {
  using hexplorer::test::g_allocations;
  using hexplorer::test::g_counting;
  std::array<int, kNumMessages> round_trips{}, failures{};
  double sink = 0;
  const auto both_ways = [&](const auto& in, auto& out) {
    Frame f;
    const bool ok = encode(in, f) == Status::kOk && decode(f, out) == Status::kOk;
    const MessageSpec* m = nullptr;
    std::uint8_t node = 0;
    double values[kMaxSignals];
    if (decode_values(f, m, node, values) != Status::kOk || m == nullptr) return;
    ++(ok ? round_trips : failures)[static_cast<std::size_t>(m->message)];
    sink += values[0];
  };
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 1000; ++k) {
    const auto leg = static_cast<std::uint8_t>(1 + k % 6);
    const auto tick = static_cast<std::uint8_t>(k);
    EStop es{leg, k % 2 == 0, true}, es2;
    both_ways(es, es2);
    Fault fa{leg, 3, 1, 5, 0.25f, 1.5, 0}, fa2;
    both_ways(fa, fa2);
    ModeChange mc{2, leg, 3, tick}, mc2;
    both_ways(mc, mc2);
    IoCommand ic{leg, {0.1, -0.2, 0.3}, false, false, tick}, ic2;
    both_ways(ic, ic2);
    IoCounts io{leg, 1000 + k, -2000 - k, 300}, io2;
    both_ways(io, io2);
    IoState is{leg, kIoSwitchFootContact, false, tick, tick}, is2;
    both_ways(is, is2);
    GaitInput gi{tick, 0.01, -0.01, 0.05}, gi2;
    both_ways(gi, gi2);
    GaitPhase gp{tick, k * 0.01, 0.5, false}, gp2;
    both_ways(gp, gp2);
    GaitAux ga{tick, 0.3, 0.01, 0.1}, ga2;
    both_ways(ga, ga2);
    PhaseEstimate pe{leg, tick, 0.25, true}, pe2;
    both_ways(pe, pe2);
    SendUpdate su{tick, leg, static_cast<std::uint8_t>(0x3F & ~(1u << (leg - 1)))}, su2;
    both_ways(su, su2);
    LegJoints lj{leg, 0.06, 0.07, 0.1, 0.5}, lj2;
    both_ways(lj, lj2);
    LegFoot lf{leg, 0.1, -0.24, 0.0, tick, 0x40, true}, lf2;
    both_ways(lf, lf2);
    HomeCommand hc{leg}, hc2;
    both_ways(hc, hc2);
    HomeResult hr{leg, true, 0, kNoJoint, 20.0, 1.04}, hr2;
    both_ways(hr, hr2);
    HomeCounts hn{leg, 100, 200, -300}, hn2;
    both_ways(hn, hn2);
    JointRun jr{leg, 12345 + k, 0.5, 2, tick}, jr2;
    both_ways(jr, jr2);
    Heartbeat hb{leg, static_cast<std::uint16_t>(k), 5, 0}, hb2;
    both_ways(hb, hb2);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  for (const MessageSpec& m : kMessages) {
    EXPECT_EQ(round_trips[static_cast<std::size_t>(m.message)], 1000) << m.name;
    EXPECT_EQ(failures[static_cast<std::size_t>(m.message)], 0) << m.name;
  }
  EXPECT_NE(sink, 0.0);
}

}  // namespace
}  // namespace hexplorer::can
