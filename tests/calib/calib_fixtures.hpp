#pragma once
// Log generators for the calib tests, over the library's recorders (hexplorer/calib/record.hpp, the
// same code `hexplorer-sim --record-log` runs): geometry runs from a perturbed robot
// description (FK of the project, noise and gross outliers) and open-loop joint runs
// recorded from the plant.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "hexplorer/calib/logs.hpp"
#include "hexplorer/calib/record.hpp"
#include "hexplorer/plant/plant.hpp"
#include "hexplorer/description/robot_description.hpp"

namespace calib_test {

using namespace hexplorer;

inline RobotModel load_nominal() {
  const description::LoadResult r = description::load_robot_model(std::string(HEXPLORER_SOURCE_DIR) + "/models/hexplorer.urdf");
  if (!r) throw std::runtime_error(r.error.message());
  return *r.model;
}

/// The truth of one leg: perturbed lengths and encoder offsets (calib::perturb_leg).
struct LegTruth {
  double dR[7] = {};      ///< [m]
  double offset[3] = {};  ///< true joint = reading + offset [m, m, rad]
  LegModel leg;           ///< the true leg (lengths changed, ranges shifted by the offsets)
};

/// Lengths perturbed uniformly within ±max_dR; offsets of up to ±screw_counts / ±hip_counts.
inline LegTruth perturb(const LegModel& leg, std::mt19937_64& rng, double max_dR = 2e-3,
                        double screw_counts = 80, double hip_counts = 5) {
  calib::GeometryParams d{};
  const auto truth = calib::perturb_leg(leg, rng, {max_dR, {screw_counts, screw_counts, hip_counts}}, &d);
  if (!truth) throw std::runtime_error("perturbed leg does not assemble");
  LegTruth t;
  for (int i = 0; i < 7; ++i) t.dR[i] = d[static_cast<std::size_t>(i)];
  for (int j = 0; j < 3; ++j) t.offset[j] = d[static_cast<std::size_t>(7 + j)];
  t.leg = *truth;
  return t;
}

using GeometryLogSpec = calib::GeometryRunSpec;

/// A geometry run of leg `leg_no` (calib::record_geometry_run): random poses in the true
/// joint box, readings homed with `nominal` and quantized, foot measured with noise and outliers.
inline std::vector<calib::GeometrySample> geometry_log(const LegModel& nominal, const LegTruth& truth, int leg_no,
                                                       std::mt19937_64& rng, const GeometryLogSpec& spec = {}) {
  return calib::record_geometry_run(nominal, truth.leg, leg_no, rng, spec);
}

/// An open-loop run of one joint of plant slot `slot` at 100 Hz, thesis-style (§5.2.1;
/// calib::record_open_loop with these levels and distance).
inline std::vector<calib::JointRunSample> record_open_loop(plant::Plant& plant, LegSlot slot, control::Joint joint,
                                                           const std::vector<double>& levels, double distance,
                                                           double timeout, double pause = 0.3) {
  calib::OpenLoopProgram p;
  p.levels = levels;
  p.distance = distance;
  p.timeout = timeout;
  p.pause = pause;
  return calib::record_open_loop(plant, slot, joint, p);
}

/// The same on a fresh plant (seed `seed`, joints mid-range, on its stand): one joint's run.
inline std::vector<calib::JointRunSample> record_on_stand(const RobotModel& model, LegSlot slot, control::Joint joint,
                                                          const std::vector<double>& levels, double distance,
                                                          std::uint64_t seed = 1) {
  plant::PlantConfig cfg;
  cfg.seed = seed;
  cfg.initial_pose = plant::InitialPose::kMiddle;
  std::string why;
  const auto p = plant::Plant::create(model, cfg, &why);
  if (!p) throw std::runtime_error(why);
  p->set_on_stand();
  return record_open_loop(*p, slot, joint, levels, distance, 2.0);
}

}  // namespace calib_test
