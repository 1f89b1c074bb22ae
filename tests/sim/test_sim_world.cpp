// The world settings (sim/world.hpp) where the backends apply them:
//  - the drive spread: ×1 leaves the plant's configuration as it is, ×0 makes every drive of
//    a kind the same, ×1.5 widens every drawn parameter's spread across the legs, and at any
//    spread in [0, 1.5] a forward gain stays ≤ 1 and a loaded friction ≥ the unloaded one
//    (property over a grid of spreads and seeds);
//  - the sensor noise: an encoder read with jitter a ≤ 1 count is never more than one count
//    off the exact one, is off sometimes, and repeats exactly for the same seed; without
//    noise a read is the exact count; a contact switch reads at random only within the
//    bounce after a change;
//  - Bullet: the mass scale and the payload change the multibody's mass and centre of mass
//    as the inertials and the lever rule say; friction and gravity reach the world's
//    configuration; each setting outside its range or on a backend without it is refused
//    naming its option;
//  - every setting given at its default value runs bit for bit as none given (Bullet, plant);
//  - --payload KG:X:Z and --sensor-noise JITTER[:BOUNCE_MS] parse exactly the decimal
//    numbers inside their ranges (property over random and hostile parts).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "hexplorer/bullet/bullet_simulation.hpp"
#include "hexplorer/plant/plant.hpp"
#include "hexplorer/sim/plant_simulation.hpp"
#include "hexplorer/sim/world.hpp"
#include "shipped_model.hpp"

namespace hexplorer {
namespace {

const RobotModel& robot() { return test::shipped_robot(); }

/// A parameter of every leg's drive `j`.
std::vector<double> across_legs(const plant::Plant& p, hal::Joint j, double (*get)(const plant::JointParams&)) {
  std::vector<double> v;
  for (LegSlot s : kLegSlots) v.push_back(get(p.params(s, j)));
  return v;
}
double spread(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi - *lo;
}

using Getter = double (*)(const plant::JointParams&);
const Getter kGetters[] = {
    [](const plant::JointParams& p) { return p.dead_band_forward; },
    [](const plant::JointParams& p) { return p.gain_forward; },
    [](const plant::JointParams& p) { return p.tau; },
    [](const plant::JointParams& p) { return p.coulomb[0]; },
    [](const plant::JointParams& p) { return p.coulomb[1]; },
    [](const plant::JointParams& p) { return p.viscous[1]; },
};

TEST(SimWorld, DriveSpreadScalesTheDrawnParametersSpreadAndKeepsThePhysicalBounds) {
  const plant::PlantConfig base;
  const plant::PlantConfig same = plant::scale_drive_spread(base, 1.0);
  EXPECT_EQ(same.dead_band.lo, base.dead_band.lo);
  EXPECT_EQ(same.viscous_loaded.hi, base.viscous_loaded.hi);
  std::string why;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    plant::PlantConfig c0 = base, c1 = base;
    c0.seed = c1.seed = seed;
    const auto p1 = plant::Plant::create(robot(), c1, &why);
    const auto p0 = plant::Plant::create(robot(), plant::scale_drive_spread(c0, 0.0), &why);
    plant::PlantConfig c15 = plant::scale_drive_spread(c1, 1.5);
    const auto p15 = plant::Plant::create(robot(), c15, &why);
    ASSERT_TRUE(p0 && p1 && p15) << why;
    for (hal::Joint j : {hal::Joint::kL1, hal::Joint::kL2, hal::Joint::kHip})
      for (Getter g : kGetters) {
        EXPECT_EQ(spread(across_legs(*p0, j, g)), 0.0);
        // The same draws, 1.5 × as far from the middle (but where a bound stops them).
        EXPECT_GE(spread(across_legs(*p15, j, g)), spread(across_legs(*p1, j, g)) - 1e-12);
      }
    EXPECT_NEAR(spread(across_legs(*p15, hal::Joint::kL1, kGetters[2])),
                1.5 * spread(across_legs(*p1, hal::Joint::kL1, kGetters[2])), 1e-12);  // τ: no bound near
  }
  for (double f = 0.0; f <= 1.5 + 1e-9; f += 0.1)
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      plant::PlantConfig c = plant::scale_drive_spread(base, f);
      c.seed = seed;
      const auto p = plant::Plant::create(robot(), c, &why);
      ASSERT_TRUE(p) << f << ": " << why;
      for (LegSlot s : kLegSlots)
        for (hal::Joint j : {hal::Joint::kL1, hal::Joint::kL2, hal::Joint::kHip}) {
          const plant::JointParams& q = p->params(s, j);
          EXPECT_LE(q.gain_forward, 1.0);
          EXPECT_LE(q.gain_reverse, q.gain_forward);
          EXPECT_GE(q.coulomb[1], q.coulomb[0]);
          EXPECT_GE(q.viscous[1], q.viscous[0]);
          EXPECT_GE(q.dead_band_forward, 0.0);
        }
    }
}

TEST(SimWorld, EncoderJitterIsAtMostOneCountOffAndRepeatsForTheSeed) {
  std::string why;
  for (double jitter : {0.0, 0.3, 1.0}) {
    std::vector<std::int32_t> first;
    for (int repeat = 0; repeat < 2; ++repeat) {
      plant::PlantConfig c;
      c.seed = 5;
      c.encoder_jitter = jitter;
      const auto p = plant::Plant::create(robot(), c, &why);
      ASSERT_TRUE(p) << why;
      int off = 0, reads = 0;
      std::vector<std::int32_t> seen;
      hal::LegCommands cmd;
      cmd.brake = false;
      cmd.pwm = {0.6, -0.6, 0.5};
      for (LegSlot s : kLegSlots) p->set_commands(s, cmd);
      for (int k = 1; k <= 400; ++k) {
        const hal::Time t = hal::Time{} + k * std::chrono::milliseconds(10);
        for (LegSlot s : kLegSlots) {
          p->advance(s, t);
          const hal::LegSensors exact = p->sense(s);
          const hal::LegSensors noisy = p->read_sensors(s);
          for (std::size_t j = 0; j < 3; ++j) {
            const int d = noisy.counts[j] - exact.counts[j];
            EXPECT_LE(std::abs(d), jitter > 0.0 ? 1 : 0);
            off += d != 0;
            ++reads;
            seen.push_back(noisy.counts[j]);
          }
        }
      }
      if (jitter > 0.0) {
        EXPECT_GT(off, 0) << jitter;
        EXPECT_LT(off, reads) << jitter;
      }
      if (repeat == 0) first = seen;
      else EXPECT_EQ(seen, first) << jitter;
    }
  }
}

TEST(SimWorld, AContactSwitchBouncesOnlyWithinTheBounceAfterAChange) {
  plant::PlantConfig c;
  c.contact_bounce = std::chrono::milliseconds(20);
  std::string why;
  const auto p = plant::Plant::create(robot(), c, &why);
  ASSERT_TRUE(p) << why;
  const LegSlot s(0);
  int wrong_inside = 0, inside = 0;
  hal::Time t{};
  bool loaded = false;
  for (int change = 0; change < 200; ++change) {
    loaded = !loaded;
    p->set_loaded(s, loaded);
    for (int ms = 1; ms <= 40; ++ms) {
      t += std::chrono::milliseconds(1);
      p->advance(s, t);
      const bool read = p->read_sensors(s).foot_contact;
      if (ms < 20) {
        ++inside;
        wrong_inside += read != loaded;
      } else {
        EXPECT_EQ(read, loaded) << change << " " << ms;
      }
    }
  }
  // Each read within the bounce is a fair coin: about half of 3800 wrong.
  EXPECT_GT(wrong_inside, inside * 4 / 10);
  EXPECT_LT(wrong_inside, inside * 6 / 10);
}

TEST(SimWorld, BulletTakesTheMassScalePayloadFrictionAndGravity) {
  std::string why;
  const auto make = [&](const sim::WorldOptions& w) {
    auto s = std::make_unique<bullet::BulletSimulation>();
    bullet::BulletSimulationConfig c;
    c.world_settings = w;
    c.start = sim::Start::kStanding;
    EXPECT_TRUE(s->init(robot(), c, &why)) << why;
    return s;
  };
  const auto base = make({});
  const double M = base->world().total_mass();
  sim::WorldOptions w;
  w.mass_scale = 1.25;
  EXPECT_NEAR(make(w)->world().total_mass(), 1.25 * M, 1e-9 * M);
  w = {};
  w.payload = sim::Payload{2.0, 0.08, -0.05};
  const auto loaded = make(w);
  EXPECT_NEAR(loaded->world().total_mass(), M + 2.0, 1e-9 * M);
  // The lever rule, in the body frame (both put down level in the same pose; the stand
  // holds the centre of mass, not the body origin, in place): the centre of mass moves toward
  // the payload by kg / (M + kg) of its offset (float physics: 0.1 mm).
  const Eigen::Vector3d r0 = base->world().com_W() - base->world().body().p_WB;
  const Eigen::Vector3d r1 = loaded->world().com_W() - loaded->world().body().p_WB;
  EXPECT_NEAR(r1.x(), r0.x() + 2.0 / (M + 2.0) * (0.08 - r0.x()), 1e-4);
  EXPECT_NEAR(r1.z(), r0.z() + 2.0 / (M + 2.0) * (-0.05 - r0.z()), 1e-4);
  EXPECT_LT(loaded->expected_standing_height(), base->expected_standing_height());
  w = {};
  w.friction = 0.35;
  w.gravity = 10.2;
  const auto other = make(w);
  EXPECT_EQ(other->world().config().foot_friction, 0.35);
  EXPECT_EQ(other->world().config().gravity, 10.2);
  // Out of range or not honoured: refused, naming the option.
  for (const auto& [opts, backend, want] : std::vector<std::tuple<sim::WorldOptions, std::string, std::string>>{
           {sim::WorldOptions{.friction = 1.3}, "bullet", "--friction: 1.3 is outside [0.3, 1.2]"},
           {sim::WorldOptions{.gravity = 9.81 * 2}, "bullet", "--gravity: 19.62 is outside [9, 10.6] m/s^2"},
           {sim::WorldOptions{.payload = sim::Payload{1, 0.1, 0.05}}, "bullet", "--payload: (X, Z) = (0.1, 0.05)"},
           {sim::WorldOptions{.mass_scale = 1.1}, "plant", "--mass-scale: the plant backend cannot honour it"},
           {sim::WorldOptions{.drive_spread = 0.5}, "kinematic", "--drive-spread: the kinematic backend cannot"},
       }) {
    std::string e;
    EXPECT_FALSE(sim::check_world(opts, sim::world_support(backend), backend, robot(), &e)) << want;
    EXPECT_NE(e.find(want), std::string::npos) << e;
  }
}

TEST(SimWorld, EverySettingAtItsDefaultRunsBitForBitAsNoneGiven) {
  sim::WorldOptions defaults;
  defaults.friction = 0.8;
  defaults.mass_scale = 1.0;
  defaults.payload = sim::Payload{};
  defaults.drive_spread = 1.0;
  defaults.sensor_noise = sim::SensorNoise{};
  defaults.gravity = 9.81;
  for (const char* backend : {"bullet", "plant"}) {
    std::vector<std::vector<double>> runs;
    for (const sim::WorldOptions& w : {sim::WorldOptions{}, defaults}) {
      sim::SimulationOptions o;
      o.start = sim::Start::kStanding;
      o.world = w;
      if (std::string(backend) == "plant") o.world.friction = o.world.mass_scale = o.world.gravity = std::nullopt;
      if (std::string(backend) == "plant") o.world.payload = std::nullopt;
      std::string why;
      const auto s = std::string(backend) == "bullet" ? bullet::make_bullet_simulation(robot(), o, &why)
                                                      : sim::make_plant_simulation(robot(), o, &why);
      ASSERT_TRUE(s) << why;
      std::vector<double> trace;
      const auto sink = [&](const sim::TelemetryRow& r) {
        trace.insert(trace.end(), {r.t, r.phi, r.body_x, r.body_y, r.body_z, r.body_yaw});
        for (const sim::LegTelemetry& l : r.legs) trace.insert(trace.end(), {l.foot_W.x(), l.foot_W.y(), l.L1, l.pwm[0]});
      };
      ASSERT_TRUE(s->bring_up(sink));
      while (s->time() < 3.0) s->gait_tick(gait::BodyInputs{0.01, 0.005, 0.02, 0.0}, sink);
      runs.push_back(trace);
    }
    EXPECT_EQ(runs[0], runs[1]) << backend;
  }
}

TEST(SimWorld, PropertyPayloadAndSensorNoiseParseExactlyTheDecimalNumbersInTheirRanges) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> near(-0.5, 6.0), small(-0.15, 0.15), ms(-5.0, 40.0);
  const std::vector<std::string> hostile = {"nan", "inf", "-inf", "1e400", "", " 1", "0x1", "1,5", "a", "1e", "--"};
  const auto text = [](double v) {
    char b[48];
    std::snprintf(b, sizeof b, "%.17g", v);
    return std::string(b);
  };
  int accepted = 0, refused = 0;
  for (int k = 0; k < 4000; ++k) {
    const bool bad = k % 8 == 0;
    const double kg = near(rng), x = small(rng), z = small(rng), jitter = near(rng) / 5.0, bounce = ms(rng);
    std::string parts[3] = {text(kg), text(x), text(z)};
    if (bad) parts[k % 3] = hostile[static_cast<std::size_t>(k / 8) % hostile.size()];
    sim::Payload p;
    std::string why;
    const bool ok = sim::parse_payload(parts[0] + ":" + parts[1] + ":" + parts[2], p, &why);
    const bool want = !bad && kg >= 0.0 && kg <= 5.0 && std::hypot(x, z) <= 0.1;
    EXPECT_EQ(ok, want) << parts[0] << ":" << parts[1] << ":" << parts[2] << ": " << why;
    EXPECT_TRUE(ok ? p.kg == kg && p.x == x && p.z == z : why.rfind("--payload", 0) == 0) << why;
    (ok ? accepted : refused)++;
    std::string j = text(jitter), b = text(bounce);
    if (bad) (k % 2 ? j : b) = hostile[static_cast<std::size_t>(k / 8) % hostile.size()];
    const bool with_bounce = k % 3 != 0;
    sim::SensorNoise n;
    const bool nok = sim::parse_sensor_noise(with_bounce ? j + ":" + b : j, n, &why);
    const bool nwant = !(bad && (with_bounce || k % 2)) && jitter >= 0.0 && jitter <= 1.0 &&
                       (!with_bounce || (bounce >= 0.0 && bounce <= 30.0));
    EXPECT_EQ(nok, nwant) << j << ":" << b << " " << with_bounce << ": " << why;
    EXPECT_TRUE(nok ? n.jitter == jitter && n.bounce_ms == (with_bounce ? bounce : 0.0)
                    : why.rfind("--sensor-noise", 0) == 0)
        << why;
  }
  EXPECT_GT(accepted, 400);  // both sides exercised
  EXPECT_GT(refused, 2000);
}

}  // namespace
}  // namespace hexplorer
