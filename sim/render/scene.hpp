#pragma once
// The 3-D scene of the renderer (renderer.hpp): the OSMesa context and its frame, the
// background frame buffer object, forward kinematics of the legs, and the OpenGL drawing
// of the ground, the grid, the shadow, the support polygon, the projected COM and the
// robot.  The text overlay is drawn over its frame afterwards (overlay.hpp).  Private to
// sim/render/.
#include <array>
#include <string>

#include <Eigen/Core>
// The frame buffer object calls (GL 3.0) are exported by libOSMesa itself.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include "hexplorer/kinematics/forward_kinematics.hpp"
#include "hexplorer/kinematics/robot_model.hpp"
#include "hexplorer/render/image.hpp"
#include "hexplorer/render/renderer.hpp"
#include "hexplorer/sim/body_motion.hpp"
#include "hexplorer/sim/telemetry.hpp"
#include "palette.hpp"

namespace hexplorer::render {

struct Scene {
  RobotModel robot;
  RenderOptions opt;
  OSMesaContext ctx = nullptr;
  Image frame;
  std::array<LegKinematicState, kNumLegs> kin{};
  double last_t = -1e300;
  bool shadow_pass = false;  // drawing the shadow: no colours or normals
  // The background (sky, the fogged ground plane: its colour, depth and a zero stencil)
  // drawn once into a frame buffer object; every frame starts with a copy of it.
  GLuint bg_fbo = 0, bg_color = 0, bg_depth = 0;
  std::string renderer, version;
  struct LegPoints {
    bool ok = false;  // forward kinematics converged: the mechanism is drawn
    Eigen::Vector3d f, h, pivot, c, e, m, foot, bracket_lo, bracket_hi, bracket_pivot;
  };
  std::array<LegPoints, kNumLegs> pts{};

  Scene() = default;
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  /// Creates the OSMesa context for `options` (any earlier one destroyed) and sizes the
  /// frame; false with `why` on error.
  bool create_context(const RobotModel& robot, const RenderOptions& options, std::string* why);
  /// Cold-starts the legs' forward kinematics and draws the background once.
  void prepare();
  /// Draws the scene of `row` into `frame`; false with `why` on a GL error.
  bool draw(const sim::TelemetryRow& row, std::string* why);

  void destroy_context();
  void solve_legs(const sim::TelemetryRow& row);

  // Solids and colours (immediate mode).
  void color(const Rgb& c) const;
  void cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, int slices = 14,
                bool caps = true) const;
  void sphere(const Eigen::Vector3d& c, double r, int stacks = 10, int slices = 16) const;
  void ring(const sim::BodyPose& X, double y, double r_in, double r_out, double th) const;
  void box(const sim::BodyPose& X, const Eigen::Vector3d& half) const;

  // What the scene shows.
  void draw_robot(const sim::TelemetryRow& row);
  void draw_ground_plane(const Eigen::Vector3d& centre) const;
  void draw_grid(const Eigen::Vector3d& centre) const;
  void draw_support_and_com(const sim::TelemetryRow& row) const;

  // Camera, fog and background.
  static Eigen::Vector3d camera_target(const sim::TelemetryRow& row);
  Eigen::Vector3d eye_from_target(const Eigen::Vector3d& target) const;
  void set_camera(const Eigen::Vector3d& target, bool flip_y = false) const;
  static void enable_fog();
  void draw_background(const Eigen::Vector3d& target) const;
  void build_background();
  bool scene_within_fog_start(const sim::TelemetryRow& row, const Eigen::Vector3d& target) const;
};

}  // namespace hexplorer::render
