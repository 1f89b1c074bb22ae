#pragma once
// hexplorer-sim --record-log: the calibration logs of the simulated robot (docs/calibration.md),
// recorded with the library's recorders (hexplorer/calib/record.hpp) instead of a walk.
//
//   joint-run  open-loop runs of each chosen joint (thesis §5.2.1) on the plant backend, the
//              robot on its stand: CSV `t,leg,joint,pwm,count`, or a candump log of JOINT_RUN
//              frames when FILE ends in `.log`.
//   geometry   poses of each chosen leg with the foot "measured" externally (true FK + noise
//              + gross outliers) and the joint readings homed with --model: CSV
//              `t,leg,L1,L2,theta3,foot_x,foot_y,foot_z`.
// The simulated robot is --model, or --model perturbed (--perturb-mm, --perturb-counts; drawn
// from --seed); --truth FILE.urdf writes the robot the log was recorded from, so a fit can be
// compared with the truth.  Every output is written whole or not at all.
#include <cstdint>
#include <string>
#include <vector>

#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::sim_app {

struct RecordLogOptions {
  std::string path;                 ///< the log to write
  std::string kind = "joint-run";   ///< joint-run | geometry
  std::string backend = "plant";    ///< joint-run: plant only (see record_log)
  std::vector<int> legs;            ///< 1..6 (empty: all)
  std::vector<std::string> joints;  ///< L1, L2, theta3 (empty: all)
  double perturb_mm = 0.0;          ///< ± R1..R7 of the simulated robot [mm]
  std::vector<double> perturb_counts;  ///< ± zero offsets {L1, L2, hip} [counts] (empty: 0)
  std::string truth_path;           ///< write the simulated robot's description here
  int samples = 2000;               ///< geometry: poses per leg
  double noise = 1e-4;              ///< geometry: per-axis σ of the measurement [m]
  double outliers = 0.01;           ///< geometry: fraction of gross errors
  std::uint64_t seed = 1;
  bool quiet = false;
};

/// Records the log; 0 on success, else an exit status with the reason on stderr (and no
/// file written).  `model_path` is the description `model` was loaded from (--truth rewrites it).
int record_log(const RobotModel& model, const std::string& model_path, const RecordLogOptions& options);

}  // namespace hexplorer::sim_app
