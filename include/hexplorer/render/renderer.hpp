#pragma once
/// \file renderer.hpp
/// Off-screen renderer of the walking robot (thesis Fig. 4.6) with OSMesa: no display, no
/// GPU (Mesa's llvmpipe), legacy OpenGL immediate mode.
///
/// The scene for one telemetry row (sim/telemetry.hpp), in the world frame {W} (thesis
/// axes, y up, which are OpenGL's axes too):
///  - the ground y = 0 with a 10 cm grid (a heavier line every metre) and the robot's shadow;
///  - the two body rings (annuli at y = ±ring_separation/2 about the body origin);
///  - per leg: the hip axle, the bracket carrying f = (R3, 0), h = (R4, 0) and the R1 pivot
///    (R7, R6), the R1 link from the pivot to the coupler midpoint m, the coupler c–e, the
///    strut from m to the foot and the lead screws f–c and h–e.  The leg-plane points come
///    from forward kinematics of the row's (L1, L2, θ3) on the model's geometry, warm-started
///    per leg from the previous frame (cold start from the home pose after a jump in time);
///  - the feet: red if they bear the robot, blue if not, and on the ground the support
///    polygon, the convex hull of exactly the red feet.  Which feet bear it is
///    `RenderOptions::feet` (FootMarking): by default those in contact, the polygon the
///    Bullet and kinematic backends compute S_M on;
///  - the projected centre of mass (the body axis, as the simulation takes it);
///  - a text overlay (Cairo on the read-back frame): t, the command, β, α and S_M, and a
///    legend that names the FootMarking in use.
/// The camera follows the body's position at a fixed world orientation, so turning shows;
/// it is a pure function of the row (a snapshot equals the video frame at the same time).
/// Because its height and orientation never change, the sky and the fogged ground plane
/// are one picture: `init` draws it (colour and depth) into a frame buffer object and every
/// frame starts with a copy of it; the grid, the shadow and the rest are drawn per frame.
///
/// One Renderer owns one OSMesa context; it makes it current on every `render`, so several
/// renderers may live in one thread (not be used from two threads at once).
#include <memory>
#include <string>

#include "hexplorer/kinematics/robot_model.hpp"
#include "hexplorer/render/image.hpp"
#include "hexplorer/sim/telemetry.hpp"

namespace hexplorer::render {

/// Which feet the renderer draws as bearing the robot: red, and the support polygon is
/// their convex hull; the others are blue.  Foot colour and polygon follow the same one.
enum class FootMarking {
  kContact,    ///< the feet in contact (LegTelemetry::contact): the Bullet backend's spring
               ///< switch, the kinematic backend's foot height; S_M's polygon in both
  kGaitPhase,  ///< the feet in their support phase (LegTelemetry::support): for the plant
               ///< backend, which has no ground (its contact flags stay clear)
};

struct RenderOptions {
  int width = 1280, height = 720;
  bool overlay = true;         ///< draw the text overlay
  bool shadows = true;         ///< draw the robot's shadow on the ground
  double camera_distance = 1.4;   ///< eye to target [m]
  double camera_elevation = 0.50; ///< above the horizontal [rad]
  double camera_azimuth = 2.2;    ///< of the eye about the target from +x toward −z [rad]
  double fov_y = 0.70;            ///< vertical field of view [rad]
  std::string title;           ///< first overlay line (e.g. the backend), may be empty
  FootMarking feet = FootMarking::kContact;  ///< which feet are red and span the polygon
};

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Creates the OSMesa context and the frame buffer (width and height ≥ 16; even sizes
  /// if the frames go to H.264).  False with `why` on error.
  bool init(const RobotModel& robot, const RenderOptions& options, std::string* why);

  /// Draws the scene of `row` into `frame()`.  `command` is the overlay's command text
  /// (empty: the row's filtered command).  False with `why` on a GL error.
  bool render(const sim::TelemetryRow& row, const std::string& command, std::string* why);

  const Image& frame() const;
  /// glGetString(GL_RENDERER) / GL_VERSION of the context ("" before init).
  std::string gl_renderer() const;
  std::string gl_version() const;
  const RenderOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexplorer::render
