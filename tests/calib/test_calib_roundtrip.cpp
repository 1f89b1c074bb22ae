// Round trip: record open-loop runs on the plant → fit the PWM maps → write the feed-forward
// file → load it → the leg node's velocity controller (velocity_pi.hpp with the node's gains
// and its edge-timing Kalman estimator, leg_node.hpp) tracks velocity steps better than with
// the nominal linear map.  The plant's own steady-state curve (plant::ideal_feedforward) is
// the floor no fitted map can beat.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "calib_fixtures.hpp"
#include "hexplorer/control/leg_node.hpp"
#include "hexplorer/control/velocity_estimator.hpp"
#include "hexplorer/control/velocity_pi.hpp"
#include "hexplorer/calib/pwm_fit.hpp"
#include "hexplorer/calib/feedforward_file.hpp"

using namespace hexplorer;
using namespace calib_test;
using control::Joint;

namespace {

constexpr std::uint64_t kSeed = 33;
constexpr LegNumber kLeg(3);
constexpr LegSlot kSlot = kLeg.slot();

std::unique_ptr<plant::Plant> make_plant(const RobotModel& model) {
  plant::PlantConfig cfg;
  cfg.seed = kSeed;
  cfg.initial_pose = plant::InitialPose::kMiddle;
  std::string why;
  auto p = plant::Plant::create(model, cfg, &why);
  if (!p) throw std::runtime_error(why);
  p->set_on_stand();
  return p;
}

struct Tracking {
  double rms = 0;       ///< RMS(v − v_ref) over the whole profile [unit/s]
  double rms_slow = 0;  ///< over the ticks where |v_ref| < 30 % of the level (dead zone, reversals)
};

/// The support phase's kind of reference: trapezoidal velocity excursions (0.5 s ramp, 0.5 s
/// hold, 0.5 s ramp), signs + − − + so the joint returns to the middle of its range, at
/// levels 0.3, 0.6, 1.0 × `top` (screws 15 mm/s, hip 0.25 rad/s: ≤ 15 mm / 0.25 rad each),
/// under the leg node's velocity PI + estimator with map `ff`.
Tracking track(const RobotModel& model, Joint joint, const control::FeedforwardMap& ff) {
  auto plant = make_plant(model);
  const auto j = static_cast<std::size_t>(joint);
  const auto hj = static_cast<hal::Joint>(static_cast<int>(joint));
  const control::LegNodeConfig cfg;
  control::VelocityPiModel m;
  m.feedforward = ff;
  m.kp = cfg.velocity_kp[j];
  m.ki = cfg.velocity_ki[j];
  m.integral_limit = cfg.velocity_integral_limit[j];
  m.dt = cfg.dt;
  control::VelocityPiState st;
  const double res = 1.0 / plant->params(kSlot, hj).counts_per_unit;
  const auto est_m = control::make_edge_kalman(res, cfg.dt, cfg.estimator_psd[j]);
  control::EdgeKalmanState est;
  const double top = joint == Joint::kTheta3 ? 0.25 : 0.015;
  hal::Time t = plant->time(kSlot);
  const auto tick = std::chrono::milliseconds(10);
  double sum = 0, sum_slow = 0;
  int n = 0, n_slow = 0;
  double t_s = 0;
  bool first = true;
  double q_prev = plant->truth(kSlot, hj).position;
  for (double level : {0.3 * top, 0.6 * top, top})
    for (double sign : {1.0, -1.0, -1.0, 1.0})
      for (int k = 0; k < 150; ++k) {
        const double shape = k < 50 ? k / 50.0 : (k < 100 ? 1.0 : (150 - k) / 50.0);
        const double v_ref = sign * level * shape;
        plant->advance(kSlot, t);
        const hal::LegSensors s = plant->sense(kSlot);
        const double v_meas = control::edge_kalman_step(est_m, est, t_s, static_cast<std::int64_t>(s.counts[j]));
        // The joint's own velocity over the tick (after the hip's backlash, not the motor's).
        const double q = plant->truth(kSlot, hj).position;
        const double v_true = (q - q_prev) / 0.01;
        q_prev = q;
        if (!first) {
          const double e = v_true - v_ref;
          sum += e * e;
          ++n;
          if (std::abs(v_ref) < 0.3 * level) {
            sum_slow += e * e;
            ++n_slow;
          }
        }
        first = false;
        hal::LegCommands c;
        c.brake = false;
        c.estop_reset = true;
        c.pwm[j] = control::velocity_pi_step(m, st, v_ref, v_meas).pwm;
        plant->set_commands(kSlot, c);
        t += tick;
        t_s += 0.01;
      }
  return {std::sqrt(sum / n), std::sqrt(sum_slow / n_slow)};
}

}  // namespace

TEST(CalibRoundTrip, FittedMapTracksVelocityBetterThanTheNominal) {
  const RobotModel model = load_nominal();
  // Record and fit, as hexplorer-sim --record-log and hexplorer-calibrate pwm-map do.
  auto rec_plant = make_plant(model);
  std::vector<calib::JointRunSample> log;
  for (Joint j : {Joint::kL1, Joint::kL2, Joint::kTheta3}) {
    const auto run = calib::record_open_loop(*rec_plant, kSlot, j, calib::default_open_loop_program(j));
    log.insert(log.end(), run.begin(), run.end());
  }
  const calib::PwmFitResult fit = calib::fit_pwm_maps(model, log);
  ASSERT_TRUE(fit.ok) << fit.error;
  const control::RobotFeedforward nominal = calib::nominal_feedforward(model);
  const std::string text = calib::format_feedforward_with_residuals(calib::merge_fits(nominal, fit.joints), fit.joints);
  control::RobotFeedforward loaded{};
  std::string why;
  ASSERT_TRUE(calib::parse_feedforward_yaml(text, "ff.yaml", loaded, &why)) << why;
  const control::LegFeedforward ideal = plant::ideal_feedforward(*rec_plant, kSlot);

  for (Joint j : {Joint::kL1, Joint::kL2, Joint::kTheta3}) {
    const auto k = static_cast<std::size_t>(j);
    const Tracking a = track(model, j, nominal[kSlot.index()].joint[k]);
    const Tracking b = track(model, j, loaded[kSlot.index()].joint[k]);
    const Tracking c = track(model, j, ideal.joint[k]);
    const char* unit = j == Joint::kTheta3 ? "rad/s" : "mm/s";
    const double s = j == Joint::kTheta3 ? 1.0 : 1e3;
    std::printf("leg %d %-6s velocity RMS error [%s]: nominal %.4f, fitted %.4f, plant's own curve %.4f; "
                "near zero speed: %.4f, %.4f, %.4f\n",
                kLeg.value(), control::kJointNames[k], unit, s * a.rms, s * b.rms, s * c.rms, s * a.rms_slow, s * b.rms_slow,
                s * c.rms_slow);
    // Better than the nominal by a clear margin: the nominal map has no dead zone and one
    // gain for both directions, so near zero speed and on every ramp the PI must integrate
    // the map's error away (measured: the fit cuts the RMS error to 0.29–0.43 of it).
    EXPECT_LT(b.rms, 0.8 * a.rms) << control::kJointNames[k];
    // Near zero speed the screws gain the most.  The hip does not: there its backlash gap
    // and stiction dominate, and the plant's own curve does no better than the nominal.
    if (j != Joint::kTheta3) {
      EXPECT_LT(b.rms_slow, 0.8 * a.rms_slow) << control::kJointNames[k];
    }
    // As good as the plant's own curve within 10 % (the fit is within 2 % of that curve).
    EXPECT_LT(b.rms, 1.1 * c.rms) << control::kJointNames[k];
    EXPECT_LT(b.rms_slow, 1.1 * c.rms_slow) << control::kJointNames[k];
  }
}
