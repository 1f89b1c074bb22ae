// The 3-D scene of the renderer (scene.hpp): OSMesa, legacy OpenGL immediate mode.
#include "scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "foot_marking.hpp"
#include "hexplorer/gait/stability_margin.hpp"

namespace hexplorer::render {
namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

// Linear fog from the sky colour: none nearer than kFogStart [m], all of it at kFogEnd.
constexpr float kFogStart = 4.0f, kFogEnd = 10.0f;
// The light: directional, from above, behind the camera's left shoulder.
const Vector3d kLight = Vector3d(0.35, 1.0, 0.45).normalized();

void vertex(const Vector3d& p) { glVertex3d(p.x(), p.y(), p.z()); }
void normal(const Vector3d& n) { glNormal3d(n.x(), n.y(), n.z()); }

/// Column-major 4×4 matrices for glLoadMatrixd / glMultMatrixd.
using Mat4 = std::array<double, 16>;

Mat4 perspective(double fov_y, double aspect, double znear, double zfar) {
  const double f = 1.0 / std::tan(0.5 * fov_y);
  Mat4 m{};
  m[0] = f / aspect;
  m[5] = f;
  m[10] = (zfar + znear) / (znear - zfar);
  m[11] = -1.0;
  m[14] = 2.0 * zfar * znear / (znear - zfar);
  return m;
}

Mat4 look_at(const Vector3d& eye, const Vector3d& center, const Vector3d& up) {
  const Vector3d f = (center - eye).normalized();
  const Vector3d s = f.cross(up).normalized();
  const Vector3d u = s.cross(f);
  Mat4 m{};
  m[0] = s.x(); m[4] = s.y(); m[8] = s.z();
  m[1] = u.x(); m[5] = u.y(); m[9] = u.z();
  m[2] = -f.x(); m[6] = -f.y(); m[10] = -f.z();
  m[12] = -s.dot(eye);
  m[13] = -u.dot(eye);
  m[14] = f.dot(eye);
  m[15] = 1.0;
  return m;
}

/// Projection of everything onto the plane y = y0 along the directional light `l`
/// (towards the light): M = (P·L) I − L Pᵀ with P = (0, 1, 0, −y0), L = (l, 0).
Mat4 shadow_matrix(const Vector3d& l, double y0) {
  const std::array<double, 4> P{0.0, 1.0, 0.0, -y0};
  const std::array<double, 4> L{l.x(), l.y(), l.z(), 0.0};
  const double d = P[0] * L[0] + P[1] * L[1] + P[2] * L[2] + P[3] * L[3];
  Mat4 m{};
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col)
      m[static_cast<std::size_t>(col * 4 + row)] =
          (row == col ? d : 0.0) - L[static_cast<std::size_t>(row)] * P[static_cast<std::size_t>(col)];
  return m;
}

}  // namespace

/// Leg-plane points of every leg in {W}, from forward kinematics of the joint values.
void Scene::solve_legs(const sim::TelemetryRow& row) {
  const sim::BodyPose X{row.body_x, row.body_z, row.body_yaw, row.body_y};
  for (std::size_t k = 0; k < kNumLegs; ++k) {
    const LegModel& leg = robot.legs[k];
    const LegGeometry& g = leg.geometry;
    const sim::LegTelemetry& lt = row.legs[k];
    LegPoints& o = pts[k];
    const JointCoords q{lt.L1, lt.L2, lt.theta3};
    LegKinematicState& ks = kin[k];
    FkResult r = forward_kinematics(g, q, ks);
    if (!r.converged()) {
      reset_to_home(g, ks);
      r = forward_kinematics(g, q, ks);
    }
    o.ok = r.converged();
    o.foot = lt.foot_W;
    if (!o.ok) continue;
    const NaturalCoords& n = ks.natural;
    const double c3 = std::cos(lt.theta3), s3 = std::sin(lt.theta3);
    const auto P = [&](double v, double w) {
      return sim::world_from_body(X, sim::body_from_leg(leg, robot.rho, Vector3d(v * c3, w, -v * s3)));
    };
    o.f = P(g.R3, 0.0);
    o.h = P(g.R4, 0.0);
    o.pivot = P(g.R7, g.R6);
    o.c = P(n.vc, n.wc);
    o.e = P(n.ve, n.we);
    o.m = P(0.5 * (n.vc + n.ve), 0.5 * (n.wc + n.we));
    const Eigen::Vector2d vw = planar_foot_from_natural(g, n);
    o.foot = P(vw(0), vw(1));
    o.bracket_lo = P(std::min({g.R7, 0.0, g.R3}), 0.0);
    o.bracket_hi = P(std::max({g.R3, g.R4, 0.0}) + 0.01, 0.0);
    o.bracket_pivot = P(g.R7, 0.0);
  }
}

void Scene::destroy_context() {
  if (!ctx) return;
  if (bg_fbo && OSMesaMakeCurrent(ctx, frame.bgrx.data(), GL_UNSIGNED_BYTE, opt.width, opt.height)) {
    glDeleteFramebuffers(1, &bg_fbo);
    glDeleteTextures(1, &bg_color);
    glDeleteRenderbuffers(1, &bg_depth);
  }
  bg_fbo = bg_color = bg_depth = 0;
  OSMesaDestroyContext(ctx);
  ctx = nullptr;
}

void Scene::color(const Rgb& c) const {
  if (!shadow_pass) glColor3d(c.r, c.g, c.b);
}

void Scene::cylinder(const Vector3d& a, const Vector3d& b, double r, int slices, bool caps) const {
  const Vector3d axis = b - a;
  const double len = axis.norm();
  if (!(len > 1e-9)) return;
  const Vector3d n = axis / len;
  const Vector3d t = std::abs(n.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d u = n.cross(t).normalized();
  const Vector3d v = n.cross(u);
  glBegin(GL_QUAD_STRIP);
  for (int k = 0; k <= slices; ++k) {
    const double ang = 2.0 * kPi * k / slices;
    const Vector3d d = std::cos(ang) * u + std::sin(ang) * v;
    normal(d);
    vertex(b + r * d);  // (b, a): counter-clockwise seen from outside
    vertex(a + r * d);
  }
  glEnd();
  if (!caps) return;
  for (int end = 0; end < 2; ++end) {
    const Vector3d c = end == 0 ? a : b;
    const Vector3d nn = end == 0 ? Vector3d(-n) : n;
    glBegin(GL_TRIANGLE_FAN);
    normal(nn);
    vertex(c);
    for (int k = 0; k <= slices; ++k) {
      const double ang = 2.0 * kPi * (end == 0 ? slices - k : k) / slices;
      vertex(c + r * (std::cos(ang) * u + std::sin(ang) * v));
    }
    glEnd();
  }
}

void Scene::sphere(const Vector3d& c, double r, int stacks, int slices) const {
  for (int i = 0; i < stacks; ++i) {
    const double a0 = kPi * (-0.5 + static_cast<double>(i) / stacks);
    const double a1 = kPi * (-0.5 + static_cast<double>(i + 1) / stacks);
    glBegin(GL_QUAD_STRIP);
    for (int j = 0; j <= slices; ++j) {
      const double b = 2.0 * kPi * j / slices;
      const Vector3d n1(std::cos(a1) * std::cos(b), std::sin(a1), -std::cos(a1) * std::sin(b));
      const Vector3d n0(std::cos(a0) * std::cos(b), std::sin(a0), -std::cos(a0) * std::sin(b));
      normal(n1);
      vertex(c + r * n1);
      normal(n0);
      vertex(c + r * n0);
    }
    glEnd();
  }
}

/// A flat annulus of thickness `th` centred at height y of the body frame.
/// Every solid is closed and wound counter-clockwise seen from outside, so both passes
/// cull back faces (hidden behind the front faces anyway).
void Scene::ring(const sim::BodyPose& X, double y, double r_in, double r_out, double th) const {
  constexpr int kSeg = 72;
  const auto P = [&](double r, double a, double yy) {
    return sim::world_from_body(X, Vector3d(r * std::cos(a), yy, -r * std::sin(a)));
  };
  const double y0 = y - 0.5 * th, y1 = y + 0.5 * th;
  for (int face = 0; face < 4; ++face) {
    glBegin(GL_QUAD_STRIP);
    for (int k = 0; k <= kSeg; ++k) {
      const double a = 2.0 * kPi * k / kSeg;
      const Vector3d radial = sim::rotate_y(X.yaw, Vector3d(std::cos(a), 0.0, -std::sin(a)));
      switch (face) {
        case 0:  // top
          normal(Vector3d::UnitY());
          vertex(P(r_in, a, y1));
          vertex(P(r_out, a, y1));
          break;
        case 1:  // bottom
          normal(-Vector3d::UnitY());
          vertex(P(r_out, a, y0));
          vertex(P(r_in, a, y0));
          break;
        case 2:  // outer wall
          normal(radial);
          vertex(P(r_out, a, y1));
          vertex(P(r_out, a, y0));
          break;
        default:  // inner wall
          normal(-radial);
          vertex(P(r_in, a, y0));
          vertex(P(r_in, a, y1));
          break;
      }
    }
    glEnd();
  }
}

void Scene::box(const sim::BodyPose& X, const Vector3d& half) const {
  static constexpr int kFaces[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3},
                                       {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
  static constexpr double kNormals[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                            {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const auto corner = [&](int i) {
    return sim::world_from_body(X, Vector3d((i & 1) ? half.x() : -half.x(),
                                            (i & 2) ? half.y() : -half.y(),
                                            (i & 4) ? half.z() : -half.z()));
  };
  glBegin(GL_QUADS);
  for (int f = 0; f < 6; ++f) {
    normal(sim::rotate_y(X.yaw, Vector3d(kNormals[f][0], kNormals[f][1], kNormals[f][2])));
    for (int k = 0; k < 4; ++k) vertex(corner(kFaces[f][k]));
  }
  glEnd();
}

/// The robot: rings, electronics box, legs and feet.
void Scene::draw_robot(const sim::TelemetryRow& row) {
  const sim::BodyPose X{row.body_x, row.body_z, row.body_yaw, row.body_y};
  const double sep = robot.ring_separation;
  const double r_out = robot.ring_radius;
  const double r_in = std::max(0.5 * r_out, r_out - 0.05);
  color(kRing);
  ring(X, 0.5 * sep, r_in, r_out, 0.006);
  ring(X, -0.5 * sep, r_in, r_out, 0.006);
  color(kBox);
  box(X, Vector3d(0.06, 0.025, 0.06));
  for (std::size_t k = 0; k < kNumLegs; ++k) {
    const LegModel& leg = robot.legs[k];
    const sim::LegTelemetry& lt = row.legs[k];
    const auto W = [&](const Vector3d& p_L) {
      return sim::world_from_body(X, sim::body_from_leg(leg, robot.rho, p_L));
    };
    // Hip axle between the rings.
    color(kBracket);
    cylinder(W(Vector3d(0, -0.5 * sep - 0.01, 0)), W(Vector3d(0, 0.5 * sep + 0.01, 0)), 0.008);
    const LegPoints& o = pts[k];
    if (o.ok) {
      // Bracket: along the leg plane's v axis through f and h, and up to the R1 pivot.
      color(kBracket);
      cylinder(o.bracket_lo, o.bracket_hi, 0.007);
      cylinder(o.bracket_pivot, o.pivot, 0.006);
      // R1 link pivot → m, coupler c–e, strut m → foot (a parked leg in its own colour).
      const bool parked = row.parked_leg == static_cast<int>(k) + 1;
      color(parked ? kParkedLeg : kLink);
      cylinder(o.pivot, o.m, 0.007);
      cylinder(o.m, o.foot, 0.007);
      color(parked ? kParkedLeg : kCoupler);
      cylinder(o.c, o.e, 0.008);
      sphere(o.m, 0.010, 6, 10);
      // Lead screws f–c and h–e: the motor housing at the fixed end, the screw beyond.
      color(kScrew);
      for (const auto& [a, b] : {std::pair{o.f, o.c}, std::pair{o.h, o.e}}) {
        const Vector3d dir = (b - a).normalized();
        cylinder(a, a + 0.05 * dir, 0.011);
        cylinder(a, b, 0.004, 10, false);
        sphere(a, 0.006, 5, 8);
        sphere(b, 0.006, 5, 8);
      }
    }
    const Vector3d foot = o.foot;
    color(row.parked_leg == static_cast<int>(k) + 1 ? kParkedLeg
                                                     : bears_the_robot(opt.feet, lt) ? kBearingFoot : kFreeFoot);
    sphere(foot + Vector3d(0, 0.016, 0), 0.016);
  }
}

/// The ground plane y = 0, ±9 m about `centre` (unlit; fog fades it into the sky).
void Scene::draw_ground_plane(const Vector3d& centre) const {
  const double ext = 9.0;
  const double cx = centre.x(), cz = centre.z();
  glDisable(GL_LIGHTING);
  color(kGround);
  glBegin(GL_QUADS);
  glVertex3d(cx - ext, 0.0, cz - ext);
  glVertex3d(cx - ext, 0.0, cz + ext);
  glVertex3d(cx + ext, 0.0, cz + ext);
  glVertex3d(cx + ext, 0.0, cz - ext);
  glEnd();
}

/// The 10 cm grid on the ground (a heavier line every metre), ±4 m about `centre`
/// rounded to the metre; no depth test.
/// No GL_LINE_SMOOTH: llvmpipe's antialiased lines cost ≈ 2 ms a 1280×720 frame.
void Scene::draw_grid(const Vector3d& centre) const {
  const double cx = std::round(centre.x()), cz = std::round(centre.z());
  glDisable(GL_LIGHTING);
  glDisable(GL_DEPTH_TEST);
  const int fine = 40;  // ±4 m of 10 cm lines
  for (int pass = 0; pass < 2; ++pass) {
    glLineWidth(pass == 0 ? 1.0f : 2.0f);
    color(pass == 0 ? kGridFine : kGridMetre);
    glBegin(GL_LINES);
    for (int i = -fine; i <= fine; ++i) {
      if ((i % 10 == 0) != (pass == 1)) continue;
      const double o = 0.1 * i;
      glVertex3d(cx + o, 0.0, cz - 0.1 * fine);
      glVertex3d(cx + o, 0.0, cz + 0.1 * fine);
      glVertex3d(cx - 0.1 * fine, 0.0, cz + o);
      glVertex3d(cx + 0.1 * fine, 0.0, cz + o);
    }
    glEnd();
  }
  glLineWidth(1.0f);
}

void Scene::draw_support_and_com(const sim::TelemetryRow& row) const {
  std::array<gait::GroundPoint<double>, gait::kMaxSupportFeet> feet{};
  std::array<bool, gait::kMaxSupportFeet> in{};
  for (std::size_t k = 0; k < kNumLegs; ++k) {
    feet[k] = gait::GroundPoint<double>(row.legs[k].foot_W.x(), row.legs[k].foot_W.z());
    in[k] = bears_the_robot(opt.feet, row.legs[k]);  // the red feet (draw_robot)
  }
  const gait::SupportPolygon<double> poly = gait::support_polygon(feet, in);
  const double y = 0.001;
  if (poly.size >= 3) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glColor4d(kPolygon.r, kPolygon.g, kPolygon.b, 0.22);
    glBegin(GL_POLYGON);
    for (std::size_t k = 0; k < poly.size; ++k) glVertex3d(poly.vertex[k](0), y, poly.vertex[k](1));
    glEnd();
    glDisable(GL_BLEND);
  }
  if (poly.size >= 2) {
    glLineWidth(2.5f);
    color(kPolygon);
    glBegin(poly.size >= 3 ? GL_LINE_LOOP : GL_LINES);
    for (std::size_t k = 0; k < poly.size; ++k) glVertex3d(poly.vertex[k](0), y, poly.vertex[k](1));
    glEnd();
  }
  // Projected centre of mass: a disc with a cross, and the plumb line from the body.
  const double cx = row.body_x, cz = row.body_z, rr = 0.018;
  color(kCom);
  glBegin(GL_TRIANGLE_FAN);
  glVertex3d(cx, y, cz);
  for (int k = 0; k <= 24; ++k) {
    const double a = 2.0 * kPi * k / 24;
    glVertex3d(cx + rr * std::cos(a), y, cz - rr * std::sin(a));
  }
  glEnd();
  glLineWidth(2.0f);
  glBegin(GL_LINES);
  glVertex3d(cx - 2.2 * rr, y, cz);
  glVertex3d(cx + 2.2 * rr, y, cz);
  glVertex3d(cx, y, cz - 2.2 * rr);
  glVertex3d(cx, y, cz + 2.2 * rr);
  glEnd();
  glLineWidth(1.0f);
}

/// The point the camera looks at: above the body, at a fixed height.
Vector3d Scene::camera_target(const sim::TelemetryRow& row) { return {row.body_x, 0.10, row.body_z}; }

Vector3d Scene::eye_from_target(const Vector3d& target) const {
  const double ce = std::cos(opt.camera_elevation), se = std::sin(opt.camera_elevation);
  return target + opt.camera_distance * Vector3d(ce * std::cos(opt.camera_azimuth), se,
                                                 -ce * std::sin(opt.camera_azimuth));
}

/// Projection and view for a camera looking at `target`.
void Scene::set_camera(const Vector3d& target, bool flip_y) const {
  const double aspect = static_cast<double>(opt.width) / opt.height;
  Mat4 proj = perspective(opt.fov_y, aspect, 0.05, 40.0);
  if (flip_y) proj[5] = -proj[5];
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(proj.data());
  const Mat4 view = look_at(eye_from_target(target), target, Vector3d::UnitY());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view.data());
}

void Scene::enable_fog() {
  glEnable(GL_FOG);
  const GLfloat fog[4] = {static_cast<GLfloat>(kSky.r), static_cast<GLfloat>(kSky.g),
                          static_cast<GLfloat>(kSky.b), 1.0f};
  glFogi(GL_FOG_MODE, GL_LINEAR);
  glFogfv(GL_FOG_COLOR, fog);
  glFogf(GL_FOG_START, kFogStart);
  glFogf(GL_FOG_END, kFogEnd);
}

/// Sky and the fogged ground plane (with depth) under a camera looking at `target`.
void Scene::draw_background(const Vector3d& target) const {
  glClearColor(static_cast<GLfloat>(kSky.r), static_cast<GLfloat>(kSky.g), static_cast<GLfloat>(kSky.b), 1.0f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  enable_fog();
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  draw_ground_plane(target);
  glDisable(GL_FOG);
}

/// Draws the background once into `bg_fbo` (the camera at the origin: the picture is the
/// same for every target).  It is drawn upside down (the projection's y negated) and
/// blitted back with its rows reversed: Mesa keeps the window-system buffer top row first,
/// so that blit is a straight copy of equal formats, which llvmpipe does as a memcpy
/// (≈ 0.5 ms for colour, depth and stencil at 1280×720) where any other is a shaded
/// full-screen quad (≈ 6 ms, as much as drawing the fogged plane).  No FBO (not expected
/// with llvmpipe): every frame draws the background.
void Scene::build_background() {
  glGenFramebuffers(1, &bg_fbo);
  glGenTextures(1, &bg_color);
  glGenRenderbuffers(1, &bg_depth);
  glBindTexture(GL_TEXTURE_2D, bg_color);
  // Unsized GL_RGBA with GL_BGRA data: Mesa picks B8G8R8A8, the window buffer's format.
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, opt.width, opt.height, 0, GL_BGRA, GL_UNSIGNED_BYTE, nullptr);
  glBindTexture(GL_TEXTURE_2D, 0);
  glBindRenderbuffer(GL_RENDERBUFFER, bg_depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, opt.width, opt.height);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, bg_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, bg_color, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, bg_depth);
  const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  if (complete) {
    glViewport(0, 0, opt.width, opt.height);
    const Vector3d target = camera_target(sim::TelemetryRow{});
    set_camera(target, true);
    draw_background(target);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (!complete || glGetError() != GL_NO_ERROR) {
    glDeleteFramebuffers(1, &bg_fbo);
    glDeleteTextures(1, &bg_color);
    glDeleteRenderbuffers(1, &bg_depth);
    bg_fbo = bg_color = bg_depth = 0;
  }
}

/// True if every point of the robot, its shadow, the support polygon and the COM mark is
/// nearer to the eye than kFogStart (there the fog factor is exactly 1).
bool Scene::scene_within_fog_start(const sim::TelemetryRow& row, const Vector3d& target) const {
  const Vector3d eye = eye_from_target(target);
  const sim::BodyPose X{row.body_x, row.body_z, row.body_yaw, row.body_y};
  const Vector3d body = sim::world_from_body(X, Vector3d::Zero());
  // The rings, the box and the hip axles lie within this radius of the body origin.
  double r = std::hypot(robot.ring_radius, 0.5 * robot.ring_separation + 0.02);
  for (std::size_t k = 0; k < kNumLegs; ++k) {
    const LegPoints& o = pts[k];
    r = std::max(r, (o.foot - body).norm());
    if (!o.ok) continue;
    for (const Vector3d* p : {&o.f, &o.h, &o.pivot, &o.c, &o.e, &o.m, &o.bracket_lo, &o.bracket_hi})
      r = std::max(r, (*p - body).norm());
  }
  r += 0.05;  // the parts' radii and the feet's spheres
  // A shadow point lies below its point, at most height / l_y · |l_xz| aside.
  const double height = std::max(0.0, body.y()) + r;
  const double aside = height * std::hypot(kLight.x(), kLight.z()) / kLight.y();
  const double reach = std::hypot(r + aside, height);
  return (body - eye).norm() + reach < static_cast<double>(kFogStart);
}

Scene::~Scene() { destroy_context(); }

bool Scene::create_context(const RobotModel& robot_model, const RenderOptions& options, std::string* why) {
  const auto bad = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  destroy_context();
  robot = robot_model;
  opt = options;
  // BGRA with a 24-bit depth and an 8-bit stencil buffer (the shadow is drawn once per
  // pixel through the stencil).
  ctx = OSMesaCreateContextExt(OSMESA_BGRA, 24, 8, 0, nullptr);
  if (!ctx) return bad("OSMesaCreateContextExt failed");
  frame.width = options.width;
  frame.height = options.height;
  frame.bgrx.assign(4 * static_cast<std::size_t>(options.width) * static_cast<std::size_t>(options.height), 0);
  if (!OSMesaMakeCurrent(ctx, frame.bgrx.data(), GL_UNSIGNED_BYTE, options.width, options.height))
    return bad("OSMesaMakeCurrent failed");
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top of the picture
  const auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
  };
  renderer = str(GL_RENDERER);
  version = str(GL_VERSION);
  return true;
}

void Scene::prepare() {
  for (std::size_t k = 0; k < kNumLegs; ++k) reset_to_home(robot.legs[k].geometry, kin[k]);
  last_t = -1e300;
  build_background();
}

bool Scene::draw(const sim::TelemetryRow& row, std::string* why) {
  const auto bad = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!OSMesaMakeCurrent(ctx, frame.bgrx.data(), GL_UNSIGNED_BYTE, opt.width, opt.height))
    return bad("OSMesaMakeCurrent failed");
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  // A jump in time (a snapshot between video frames, a new run): cold-start the FK.
  if (std::abs(row.t - last_t) > 0.2)
    for (std::size_t k = 0; k < kNumLegs; ++k) reset_to_home(robot.legs[k].geometry, kin[k]);
  last_t = row.t;
  solve_legs(row);

  glViewport(0, 0, opt.width, opt.height);
  const Vector3d target = camera_target(row);
  set_camera(target);
  glShadeModel(GL_SMOOTH);
  shadow_pass = false;
  if (bg_fbo) {
    // The camera follows the body at a fixed height and orientation, so the fogged ground
    // plane is the same picture every frame: copy its colour, depth and stencil.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, bg_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, opt.height, opt.width, 0, 0, 0, opt.width, opt.height,
                      GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  } else {
    draw_background(target);
  }
  glDepthFunc(GL_LEQUAL);
  enable_fog();
  draw_grid(target);
  // Nothing else reaches as far as the fog: it would change no pixel of the robot, its
  // shadow or the support polygon, and llvmpipe pays for it in every fragment.
  if (scene_within_fog_start(row, target)) glDisable(GL_FOG);

  if (opt.shadows) {
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_EQUAL, 0, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glColor4d(0.0, 0.0, 0.0, 0.22);
    glPushMatrix();
    const Mat4 sh = shadow_matrix(kLight, 0.0005);
    glMultMatrixd(sh.data());
    // The shadow of a closed solid is the projection of its faces towards the light alone
    // (they keep their winding on the ground seen from above): the rest is culled.
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    shadow_pass = true;
    draw_robot(row);
    shadow_pass = false;
    glDisable(GL_CULL_FACE);
    glPopMatrix();
    glDisable(GL_BLEND);
    glDisable(GL_STENCIL_TEST);
  }
  draw_support_and_com(row);

  // The robot, lit.
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);  // normals as given
  const GLfloat pos[4] = {static_cast<GLfloat>(kLight.x()), static_cast<GLfloat>(kLight.y()),
                          static_cast<GLfloat>(kLight.z()), 0.0f};
  const GLfloat amb[4] = {0.38f, 0.38f, 0.40f, 1.0f}, dif[4] = {0.75f, 0.75f, 0.72f, 1.0f};
  const GLfloat spec[4] = {0.35f, 0.35f, 0.35f, 1.0f}, black[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, pos);
  glLightfv(GL_LIGHT0, GL_AMBIENT, amb);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, dif);
  glLightfv(GL_LIGHT0, GL_SPECULAR, spec);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, black);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, spec);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 32.0f);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  draw_robot(row);
  glDisable(GL_CULL_FACE);
  glDisable(GL_LIGHTING);
  glDisable(GL_FOG);
  glFinish();
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) return bad("OpenGL error " + std::to_string(err));
  return true;
}

}  // namespace hexplorer::render
