// hexplorer-sim --record-log (record_log.hpp).
#include "record_log.hpp"

#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "hexplorer/calib/logs.hpp"
#include "hexplorer/calib/record.hpp"
#include "hexplorer/cli/output_file.hpp"
#include "hexplorer/cli/stop_signals.hpp"
#include "hexplorer/plant/plant.hpp"
#include "hexplorer/description/robot_description.hpp"

namespace hexplorer::sim_app {
namespace {

int fail(const std::string& msg) {
  std::fprintf(stderr, "hexplorer-sim: %s\n", msg.c_str());
  return 2;
}

/// A signal asked the run to stop (cli/stop_signals.hpp): nothing is written.
int interrupted() {
  std::fprintf(stderr, "hexplorer-sim: interrupted: no log written\n");
  return hexplorer::cli::StopSignals::exit_code();
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int record_log(const RobotModel& model, const std::string& model_path, const RecordLogOptions& o) {
  if (o.kind != "joint-run" && o.kind != "geometry")
    return fail("--log-kind: '" + o.kind + "' is not a log kind (joint-run or geometry)");
  std::vector<LegNumber> legs;
  for (int l : o.legs) {
    const std::optional<LegNumber> n = leg_number(l);
    if (!n) return fail(fmt::format("--legs: unknown leg {} (legs are 1..6)", l));
    legs.push_back(*n);
  }
  if (legs.empty()) legs.assign(kLegNumbers.begin(), kLegNumbers.end());
  std::vector<control::Joint> joints;
  for (const std::string& j : o.joints) {
    bool known = false;
    for (std::size_t k = 0; k < 3; ++k)
      if (j == control::kJointNames[k]) {
        joints.push_back(static_cast<control::Joint>(k));
        known = true;
      }
    if (!known) return fail("--joints: unknown joint '" + j + "' (L1, L2 or theta3)");
  }
  if (joints.empty()) joints = {control::Joint::kL1, control::Joint::kL2, control::Joint::kTheta3};
  if (!(o.perturb_mm >= 0.0 && o.perturb_mm <= 10.0))
    return fail(fmt::format("--perturb-mm: {} outside [0, 10] mm", o.perturb_mm));
  if (!o.perturb_counts.empty() && o.perturb_counts.size() != 3)
    return fail("--perturb-counts wants three numbers L1,L2,hip");
  for (double c : o.perturb_counts)
    if (!(c >= 0.0 && c <= 1e5)) return fail(fmt::format("--perturb-counts: {} outside [0, 1e5] counts", c));
  const bool candump = ends_with(o.path, ".log");
  if (candump && o.kind == "geometry")
    return fail("--record-log " + o.path +
                ": a geometry run's foot positions are measured off the robot (probe, motion capture) "
                "and are not on the CAN bus; write it as CSV");

  // The simulated robot: the description, perturbed if asked.
  std::mt19937_64 rng(o.seed);
  RobotModel truth = model;
  calib::Perturbation p;
  p.max_length = o.perturb_mm * 1e-3;
  p.max_counts = {0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < o.perturb_counts.size(); ++k) p.max_counts[k] = o.perturb_counts[k];
  const bool perturbed = p.max_length > 0 || p.max_counts[0] > 0 || p.max_counts[1] > 0 || p.max_counts[2] > 0;
  if (perturbed)
    for (LegNumber l : legs) {
      const std::size_t k = l.slot().index();
      const auto leg = calib::perturb_leg(model.legs[k], rng, p);
      if (!leg) return fail(fmt::format("leg {}: no perturbation within ±{} mm assembles", l.value(), o.perturb_mm));
      truth.legs[k] = *leg;
    }

  std::string text;
  std::size_t rows = 0;
  if (o.kind == "joint-run") {
    if (o.backend != "plant")
      return fail("--record-log joint-run records on the plant backend (the robot on its stand, each joint run "
                  "open loop); --backend " + o.backend + " cannot record it");
    plant::PlantConfig cfg;
    cfg.seed = o.seed;
    cfg.initial_pose = plant::InitialPose::kMiddle;
    std::string why;
    std::unique_ptr<plant::Plant> plant = plant::Plant::create(truth, cfg, &why);
    if (!plant) return fail("plant: " + why);
    plant->set_on_stand();
    // One run after the other, as on the robot: each run's times follow the previous one's.
    std::vector<calib::JointRunSample> all;
    double t_next = 0.0;
    for (LegNumber l : legs)
      for (control::Joint j : joints) {
        auto run = calib::record_open_loop(*plant, l.slot(), j, calib::default_open_loop_program(j));
        for (auto& s : run) s.t += t_next;
        if (!run.empty()) t_next = run.back().t + 0.5;
        all.insert(all.end(), run.begin(), run.end());
        if (!o.quiet) std::printf("leg %d %s: %zu samples, %.1f s\n", l.value(), control::kJointNames[static_cast<std::size_t>(j)],
                                  run.size(), run.empty() ? 0.0 : run.back().t - run.front().t);
        if (cli::StopSignals::requested()) return interrupted();  // between runs
      }
    rows = all.size();
    if (candump) {
      std::string err;
      if (!calib::format_joint_run_candump(all, text, &err)) return fail(o.path + ": " + err);
    } else {
      text = calib::format_joint_run_csv(all);
    }
  } else {
    calib::GeometryRunSpec spec;
    spec.samples = o.samples;
    spec.noise = o.noise;
    spec.outlier_fraction = o.outliers;
    if (spec.samples < 1 || spec.samples > 10000000) return fail("--samples: 1..1e7 poses per leg");
    if (!(spec.noise >= 0.0 && spec.noise <= 0.01)) return fail("--noise: [0, 0.01] m");
    if (!(spec.outlier_fraction >= 0.0 && spec.outlier_fraction <= 0.5)) return fail("--outliers: [0, 0.5]");
    std::vector<calib::GeometrySample> all;
    for (LegNumber l : legs) {
      const std::size_t k = l.slot().index();
      auto run = calib::record_geometry_run(model.legs[k], truth.legs[k], l.value(), rng, spec);
      if (static_cast<int>(run.size()) < spec.samples)
        return fail(fmt::format("leg {}: only {} of {} poses assemble", l.value(), run.size(), spec.samples));
      all.insert(all.end(), run.begin(), run.end());
      if (cli::StopSignals::requested()) return interrupted();  // between legs
    }
    rows = all.size();
    text = calib::format_geometry_csv(all);
  }

  // Both files whole or neither (cli::OutputFile): written beside their targets, then put
  // in place, the truth first; a second signal meanwhile removes both temporaries.
  if (cli::StopSignals::requested()) return interrupted();
  std::string why;
  cli::OutputFile truth_out, log_out;
  if (!o.truth_path.empty()) {
    std::ifstream f(model_path, std::ios::binary);
    std::ostringstream xml;
    xml << f.rdbuf();
    const description::WriteResult w = description::write_robot_model(truth, xml.str(), model_path);
    if (!w.xml) return fail(w.error.message());
    if (!truth_out.open(o.truth_path, "--truth", &why) || !truth_out.write(*w.xml, &why)) return fail(why);
  }
  if (!log_out.open(o.path, "--record-log", &why) || !log_out.write(text, &why)) return fail(why);
  if (!truth_out.commit(&why)) return fail(why);
  if (!log_out.commit(&why)) {
    if (!o.truth_path.empty() && !truth_out.direct()) std::remove(truth_out.target_path().c_str());
    return fail(why);
  }
  if (!o.quiet)
    std::printf("wrote %s (%s, %zu %s)%s%s\n", o.path.c_str(), candump ? "candump" : "CSV", rows,
                candump ? "frames" : "rows", o.truth_path.empty() ? "" : ", truth ", o.truth_path.c_str());
  return 0;
}

}  // namespace hexplorer::sim_app
