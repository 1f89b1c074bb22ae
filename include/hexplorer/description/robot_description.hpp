#pragma once
/// \file robot_description.hpp
/// Loading and writing the robot description (`models/hexplorer.urdf`, SPEC §7).
///
/// One URDF file describes Hexplorer: its standard part (links, inertials, the serial
/// modelling chain hip θ3 → θ1 → θ2 − θ1 → foot spring of each leg) is read with urdfdom;
/// the parallel closure URDF cannot express (the two lead screws, their pivots f and h,
/// R1..R7 of thesis Fig. 4.4) and the drive data live in the `<hexplorer:mechanism>`
/// extension element of the same file (docs/robot-description.md).  The loader converts
/// the URDF's z-up axes to the thesis axes (x = X, y = Z, z = −Y) and fills every field of
/// `RobotModel`, including each leg's assembled home pose (`assemble_home`).
///
/// A bad description is rejected with the file, line, element and reason; nothing is
/// silently clamped or defaulted.  No function here throws.  Not real-time: these
/// allocate and read files; call them once at start-up (or in calibration tools).
///
/// Implemented in the compiled target `hexplorer::description` (src/description/); this header names no
/// urdfdom or tinyxml2 type.
#include <optional>
#include <string>

#include "hexplorer/kinematics/robot_model.hpp"

namespace hexplorer::description {

/// Why a robot description was rejected.
struct LoadError {
  std::string file;     ///< the path, or the name given for a string
  int line = 0;         ///< 1-based line of the offending element; 0 when unknown
  std::string element;  ///< e.g. "<rpr> of leg 3", "<joint leg2_theta1>"
  std::string reason;   ///< e.g. "R2 must be positive (got -0.1)"

  /// "file:line: element: reason" (the line and element parts omitted when unknown),
  /// e.g. "models/x.urdf:42: <rpr> of leg 3: R2 must be positive (got -0.1)".
  std::string message() const;
};

/// Either a model or the reason there is none.
struct LoadResult {
  std::optional<RobotModel> model;  ///< set on success
  LoadError error;                  ///< meaningful only when `model` is empty

  bool ok() const { return model.has_value(); }
  explicit operator bool() const { return ok(); }
};

/// Loads and validates the robot description at `path`.  `RobotModel::source` = `path`.
LoadResult load_robot_model(const std::string& path);

/// The same from the file's text; `name_for_messages` stands for the file name in errors
/// and in `RobotModel::source`.
LoadResult load_robot_model_from_string(const std::string& xml,
                                        const std::string& name_for_messages = "<string>");

/// Either the rewritten description or the reason there is none.
struct WriteResult {
  std::optional<std::string> xml;  ///< set on success
  LoadError error;                 ///< meaningful only when `xml` is empty

  bool ok() const { return xml.has_value(); }
  explicit operator bool() const { return ok(); }
};

/// Rewrites `original_xml` (a valid description) so that it describes `model`'s per-leg
/// calibratable numbers: R1..R7 and the screw ranges L1/L2 [min, max] of each leg.
/// A value equal to `<leg_defaults>` is written as no override (an existing override
/// attribute is removed); any other value becomes an override attribute on that leg's
/// `<rpr>` / `<screw>` element (created if missing).  The URDF joint origins that repeat
/// R1, R2, R6, R7 (leg{i}_theta1, leg{i}_theta2, leg{i}_foot_spring) are updated to match.
/// Every other number (δ_i, ρ, masses, drives, limits of the hip) is left as it is.
/// Numbers are written in shortest round-trip form, so write → load reproduces `model`'s
/// values exactly.  Comments are kept; elements are re-indented by two spaces.
/// The output is re-loaded before it is returned: a model whose new numbers do not
/// assemble at the home pose yields an error, never a file the loader would reject.
WriteResult write_robot_model(const RobotModel& model, const std::string& original_xml,
                              const std::string& name_for_messages = "<string>");

/// One extreme of a modelling joint over a leg's joint box, and the pose where it is reached.
struct JointExtreme {
  double value = 0.0;         ///< the joint's value [rad]
  double L1 = 0.0, L2 = 0.0;  ///< the screw lengths of the pose [m]
};

/// What the passive modelling joints of one leg reach — the URDF's leg{i}_theta1 (θ1) and
/// leg{i}_theta2 (θ2 − θ1) — over its joint box [L1_min, L1_max] × [L2_min, L2_max] on the
/// leg's assembly branch (the hip angle θ3 moves neither).  The loader rejects a leg whose
/// ranges leave those joints' URDF limits.
struct ModellingJointRanges {
  JointExtreme theta1_min, theta1_max;          ///< θ1
  JointExtreme theta2_rel_min, theta2_rel_max;  ///< θ2 − θ1
};

/// The ranges of an assembled leg (`assemble_home()` done, as in every loaded model):
/// extremes on the box's edges, to 1e-12 m in the screw lengths, checked against a 1 mm grid.
/// Empty when a pose of the box does not assemble on the leg's branch.  Not real-time (a
/// few thousand Newton solves).
std::optional<ModellingJointRanges> modelling_joint_ranges(const LegGeometry& g);

/// The XML namespace of the extension element.
inline constexpr const char* kMechanismNamespace = "https://hexplorer.dev/urdf";

}  // namespace hexplorer::description
