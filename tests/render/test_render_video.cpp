// The off-screen renderer (sim/render/), the H.264/MP4 encoder and the PNG writer
// (sim/render/), and hexplorer-sim's --video/--snapshot: a few seconds of the kinematic
// walk at 320×240, read back with libavformat/libavcodec.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <Eigen/Geometry>

#include "app_runner.hpp"
#include "hexplorer/description/robot_description.hpp"
#include "hexplorer/sim/body_motion.hpp"
#include "hexplorer/sim/kinematic_simulation.hpp"
#include "hexplorer/gait/stability_margin.hpp"
#include "hexplorer/render/renderer.hpp"
#include "hexplorer/render/png_writer.hpp"
#include "hexplorer/render/video_encoder.hpp"
#include "mp4_boxes.hpp"
#include "shipped_model.hpp"
#include "temp_files.hpp"

namespace {

namespace fs = std::filesystem;
using hexplorer::render::FootMarking;
using hexplorer::render::Image;
using hexplorer::render::RenderOptions;
using hexplorer::render::Renderer;
using hexplorer::sim::TelemetryRow;
using hexplorer::test::run_app;

constexpr int kW = 320, kH = 240, kFps = 30;
constexpr double kSeconds = 3.0;

const hexplorer::RobotModel& robot() { return hexplorer::test::shipped_robot(); }

/// Rows of a short walk (forward and turning), one per control tick, from t = 0.
const std::vector<TelemetryRow>& walk() {
  static const std::vector<TelemetryRow> rows = [] {
    std::vector<TelemetryRow> out;
    hexplorer::sim::KinematicSimulation sim;
    std::string why;
    if (!sim.init(robot(), hexplorer::sim::KinematicSimulationConfig{}, &why)) {
      ADD_FAILURE() << why;
      return out;
    }
    out.push_back(sim.last_row());
    while (sim.time() + 1e-9 < kSeconds + 0.1 && !sim.halt().halted)
      sim.gait_tick(hexplorer::gait::BodyInputs{0.02, 0.0, 0.1, 0.0},
                    [&](const TelemetryRow& r) { out.push_back(r); });
    return out;
  }();
  return rows;
}

const TelemetryRow& row_at(double t) {
  const std::vector<TelemetryRow>& rows = walk();
  std::size_t best = 0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (std::abs(rows[i].t - t) < std::abs(rows[best].t - t)) best = i;
  return rows[best];
}

fs::path temp_path(const std::string& name) {
  static const fs::path dir = hexplorer::test::fresh_temp_dir("hexplorer-render", "video");
  return dir / name;
}

/// Variance of the luma (Rec. 601) over the frame.
double luma_variance(const Image& im) {
  double s = 0, s2 = 0;
  const double n = static_cast<double>(im.width) * im.height;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const auto p = im.rgb(x, y);
      const double l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
      s += l;
      s2 += l * l;
    }
  return s2 / n - (s / n) * (s / n);
}

/// Pixels whose value differs in any channel.
long changed_pixels(const Image& a, const Image& b) {
  long n = 0;
  for (std::size_t i = 0; i + 3 < a.bgrx.size(); i += 4)
    if (a.bgrx[i] != b.bgrx[i] || a.bgrx[i + 1] != b.bgrx[i + 1] || a.bgrx[i + 2] != b.bgrx[i + 2]) ++n;
  return n;
}

struct VideoProbe {
  std::string error;
  AVCodecID codec = AV_CODEC_ID_NONE;
  int width = 0, height = 0;
  long header_frames = 0;  ///< the stream's nb_frames (the mp4 sample count)
  long packets = 0, decoded = 0;
  double duration_s = 0.0;
  std::vector<double> y_variance;   ///< per decoded frame
  std::vector<double> y_mean_diff;  ///< per decoded frame: mean |ΔY| from the previous one
  std::vector<double> y_lower_mean; ///< per decoded frame: mean luma of its bottom three quarters
};

/// Reads `path` back with libavformat and decodes every frame with libavcodec.
VideoProbe probe(const std::string& path) {
  VideoProbe p;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) < 0) {
    p.error = "cannot open " + path;
    return p;
  }
  if (avformat_find_stream_info(fmt, nullptr) < 0) p.error = "no stream info";
  const int si = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (si < 0) {
    p.error = "no video stream";
    avformat_close_input(&fmt);
    return p;
  }
  AVStream* st = fmt->streams[si];
  p.codec = st->codecpar->codec_id;
  p.width = st->codecpar->width;
  p.height = st->codecpar->height;
  p.header_frames = static_cast<long>(st->nb_frames);
  p.duration_s = static_cast<double>(st->duration) * av_q2d(st->time_base);
  const AVCodec* dec = avcodec_find_decoder(p.codec);
  AVCodecContext* ctx = dec ? avcodec_alloc_context3(dec) : nullptr;
  if (!ctx || avcodec_parameters_to_context(ctx, st->codecpar) < 0 || avcodec_open2(ctx, dec, nullptr) < 0) {
    p.error = "cannot open the decoder";
    avcodec_free_context(&ctx);
    avformat_close_input(&fmt);
    return p;
  }
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  std::vector<std::uint8_t> prev;
  const auto take = [&] {
    while (avcodec_receive_frame(ctx, frame) >= 0) {
      ++p.decoded;
      std::vector<std::uint8_t> y(static_cast<std::size_t>(frame->width) * static_cast<std::size_t>(frame->height));
      double s = 0, s2 = 0, d = 0;
      for (int r = 0; r < frame->height; ++r)
        for (int c = 0; c < frame->width; ++c) {
          const std::uint8_t v = frame->data[0][static_cast<std::ptrdiff_t>(r) * frame->linesize[0] + c];
          const std::size_t k = static_cast<std::size_t>(r) * static_cast<std::size_t>(frame->width) +
                                static_cast<std::size_t>(c);
          y[k] = v;
          s += v;
          s2 += static_cast<double>(v) * v;
          if (!prev.empty()) d += std::abs(static_cast<int>(v) - static_cast<int>(prev[k]));
        }
      const double n = static_cast<double>(y.size());
      p.y_variance.push_back(s2 / n - (s / n) * (s / n));
      p.y_mean_diff.push_back(prev.empty() ? 0.0 : d / n);
      double sl = 0;
      long nl = 0;
      for (int r = frame->height / 4 + 8; r < frame->height; ++r)
        for (int c = 0; c < frame->width; ++c, ++nl)
          sl += y[static_cast<std::size_t>(r) * static_cast<std::size_t>(frame->width) + static_cast<std::size_t>(c)];
      p.y_lower_mean.push_back(sl / static_cast<double>(std::max(1L, nl)));
      prev.swap(y);
      av_frame_unref(frame);
    }
  };
  while (av_read_frame(fmt, pkt) >= 0) {
    if (pkt->stream_index == si) {
      ++p.packets;
      avcodec_send_packet(ctx, pkt);
      take();
    }
    av_packet_unref(pkt);
  }
  avcodec_send_packet(ctx, nullptr);
  take();
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&ctx);
  avformat_close_input(&fmt);
  return p;
}

/// Width and height from a PNG's IHDR chunk (bytes 16..23, big-endian).
bool png_size(const std::string& path, int& w, int& h) {
  std::ifstream in(path, std::ios::binary);
  unsigned char b[24] = {};
  if (!in.read(reinterpret_cast<char*>(b), sizeof b)) return false;
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (int i = 0; i < 8; ++i)
    if (b[i] != sig[i]) return false;
  w = (b[16] << 24) | (b[17] << 16) | (b[18] << 8) | b[19];
  h = (b[20] << 24) | (b[21] << 16) | (b[22] << 8) | b[23];
  return true;
}

RenderOptions small(bool overlay) {
  RenderOptions o;
  o.width = kW;
  o.height = kH;
  o.overlay = overlay;
  return o;
}

TEST(RenderTest, FramesAreNotBlankDeterministicAndShowTheRobotMoving) {
  ASSERT_GT(walk().size(), 200u);
  Renderer r;
  std::string why;
  ASSERT_TRUE(r.init(robot(), small(false), &why)) << why;
  std::printf("GL_RENDERER: %s; GL_VERSION: %s\n", r.gl_renderer().c_str(), r.gl_version().c_str());
  EXPECT_FALSE(r.gl_renderer().empty());
  ASSERT_TRUE(r.render(row_at(2.0), "", &why)) << why;
  const Image a = r.frame();
  ASSERT_EQ(a.width, kW);
  ASSERT_EQ(a.height, kH);
  EXPECT_GT(luma_variance(a), 100.0) << "a blank or nearly uniform frame";
  // Same row again: the same picture (the FK warm start changes nothing visible).
  ASSERT_TRUE(r.render(row_at(2.0), "", &why)) << why;
  EXPECT_EQ(changed_pixels(a, r.frame()), 0);
  // One video frame later the legs and the ground under the following camera have moved.
  ASSERT_TRUE(r.render(row_at(2.0 + 1.0 / kFps), "", &why)) << why;
  EXPECT_GT(changed_pixels(a, r.frame()), 100);
  // The overlay adds text (bright and dark pixels) to the top left corner.
  Renderer ro;
  ASSERT_TRUE(ro.init(robot(), small(true), &why)) << why;
  ASSERT_TRUE(ro.render(row_at(2.0), "", &why)) << why;
  EXPECT_GT(changed_pixels(a, ro.frame()), 500);
}

/// A camera nearly straight above the body, far and narrow (nearly orthographic; still
/// nearer than the fog's start), no overlay or shadow, and the world → pixel map of the
/// renderer's camera (renderer.hpp: the eye at camera_distance from the target
/// (body_x, 0.10, body_z), camera_elevation above the horizontal, camera_azimuth about it;
/// perspective fov_y; pixel row 0 at the top).
struct TopView {
  RenderOptions opt;
  explicit TopView(FootMarking feet) {
    opt.width = 960;
    opt.height = 720;
    opt.overlay = false;
    opt.shadows = false;
    opt.camera_distance = 3.6;
    opt.camera_elevation = 1.55;
    opt.fov_y = 0.30;
    opt.feet = feet;
  }
  Eigen::Vector2d pixel(const TelemetryRow& row, const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d target(row.body_x, 0.10, row.body_z);
    const double ce = std::cos(opt.camera_elevation), se = std::sin(opt.camera_elevation);
    const Eigen::Vector3d eye =
        target + opt.camera_distance * Eigen::Vector3d(ce * std::cos(opt.camera_azimuth), se,
                                                       -ce * std::sin(opt.camera_azimuth));
    const Eigen::Vector3d f = (target - eye).normalized();
    const Eigen::Vector3d s = f.cross(Eigen::Vector3d::UnitY()).normalized();
    const Eigen::Vector3d u = s.cross(f);
    const Eigen::Vector3d d = p_W - eye;
    const double F = 1.0 / std::tan(0.5 * opt.fov_y);
    const double aspect = static_cast<double>(opt.width) / opt.height;
    const double xn = F / aspect * s.dot(d) / f.dot(d), yn = F * u.dot(d) / f.dot(d);
    return {0.5 * (xn + 1.0) * opt.width, 0.5 * (1.0 - yn) * opt.height};
  }
};

/// Pixels of foot `k`'s sphere (radius 16 mm, resting on the foot point), within 0.8 of its
/// drawn radius, that are the red foot's colour and the blue foot's: by hue, which no other
/// part of the robot, the polygon's red outline (R/G 4.5) or the ground has.
std::pair<int, int> red_and_blue_foot_pixels(const Image& im, const TopView& v, const TelemetryRow& row,
                                             std::size_t k) {
  const Eigen::Vector3d c = row.legs[k].foot_W + Eigen::Vector3d(0, 0.016, 0);
  const Eigen::Vector2d pc = v.pixel(row, c);
  const double r = 0.8 * (v.pixel(row, c + Eigen::Vector3d(0.016, 0, 0)) - pc).norm();
  int red = 0, blue = 0;
  for (int y = static_cast<int>(pc.y() - r); y <= static_cast<int>(pc.y() + r) + 1; ++y)
    for (int x = static_cast<int>(pc.x() - r); x <= static_cast<int>(pc.x() + r) + 1; ++x) {
      if (x < 0 || y < 0 || x >= im.width || y >= im.height) continue;
      if ((Eigen::Vector2d(x + 0.5, y + 0.5) - pc).norm() > r) continue;
      const auto p = im.rgb(x, y);
      if (p[0] > 100 && p[0] > 6 * p[1] && p[0] > 6 * p[2]) ++red;  // the red foot: R/G 8.5
      if (p[2] > 100 && p[2] > 6 * p[0]) ++blue;                    // the blue foot: B/R 9.5, links ≤ 4.2
    }
  return {red, blue};
}

bool bears(FootMarking m, const hexplorer::sim::LegTelemetry& l) {
  return m == FootMarking::kContact ? l.contact : l.support;
}

/// The convex hull of the feet of `row` that bear the robot under `m`.
hexplorer::gait::SupportPolygon<double> hull(const TelemetryRow& row, FootMarking m) {
  std::array<hexplorer::gait::GroundPoint<double>, 6> feet{};
  std::array<bool, 6> in{};
  for (std::size_t k = 0; k < 6; ++k) {
    feet[k] = hexplorer::gait::GroundPoint<double>(row.legs[k].foot_W.x(), row.legs[k].foot_W.z());
    in[k] = bears(m, row.legs[k]);
  }
  return hexplorer::gait::support_polygon(feet, in);
}

/// Ground points on a 1 cm grid that nothing of the robot covers from above (outside the
/// rings, away from every leg's plane and foot) and that lie off both hulls' outlines: a
/// point must be tinted by the polygon's fill exactly when it is inside the hull of the
/// feet the marking in use counts.  `telling` points are inside that hull and not the other
/// marking's, or the reverse: there the two would draw different polygons.
struct GroundCheck {
  int checked = 0, mismatched = 0, telling = 0;  ///< telling: inside one hull, not the other
};
GroundCheck check_polygon_fill(const Image& im, const TopView& v, const TelemetryRow& row) {
  using hexplorer::gait::signed_distance_to_polygon;
  const hexplorer::RobotModel& R = robot();
  const hexplorer::sim::BodyPose X{row.body_x, row.body_z, row.body_yaw, row.body_y};
  const auto drawn = hull(row, v.opt.feet);
  const auto other = hull(row, v.opt.feet == FootMarking::kContact ? FootMarking::kGaitPhase : FootMarking::kContact);
  const auto dist = [](const hexplorer::gait::SupportPolygon<double>& P, const Eigen::Vector2d& q) {
    return P.size >= 3 ? signed_distance_to_polygon(P, hexplorer::gait::GroundPoint<double>(q)) : -1.0;
  };
  GroundCheck g;
  const Eigen::Vector2d body(row.body_x, row.body_z);
  for (double dx = -0.45; dx <= 0.45; dx += 0.01)
    for (double dz = -0.45; dz <= 0.45; dz += 0.01) {
      const Eigen::Vector2d q = body + Eigen::Vector2d(dx, dz);
      if ((q - body).norm() < 0.225) continue;  // rings (radius 0.2 m), box and hip axles
      bool covered = false;
      for (std::size_t k = 0; k < 6 && !covered; ++k) {
        const Eigen::Vector3d hip3 = hexplorer::sim::world_from_body(
            X, hexplorer::sim::body_from_leg(R.legs[k], R.rho, Eigen::Vector3d::Zero()));
        const Eigen::Vector2d hip(hip3.x(), hip3.z()), foot(row.legs[k].foot_W.x(), row.legs[k].foot_W.z());
        const Eigen::Vector2d e = (foot - hip).normalized();
        const double t = std::clamp((q - hip).dot(e), 0.0, 0.32);  // the leg plane's mechanism
        covered = (hip + t * e - q).norm() < 0.035 || (foot - q).norm() < 0.03;
      }
      const double a = dist(drawn, q), b = dist(other, q);
      if (covered || std::abs(a) < 0.008 || std::abs(b) < 0.008) continue;  // the outlines
      const Eigen::Vector2d px = v.pixel(row, Eigen::Vector3d(q.x(), 0.0, q.y()));
      const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
      if (x < 0 || y < 0 || x >= im.width || y >= im.height) continue;
      const auto p = im.rgb(x, y);
      const bool tinted = p[0] > p[1] + 20;  // the fill (R, G) ≈ (229, 191), ground (230, 230)
      ++g.checked;
      if ((a > 0) != (b > 0)) ++g.telling;
      if (tinted != (a > 0)) ++g.mismatched;
    }
  return g;
}

TEST(RenderTest, RedFeetAreExactlyTheFeetTheDrawnSupportPolygonIsBuiltFrom) {
  // Rows of the walk whose support phase and contact disagree for some foot (a support
  // foot not yet landed, a transfer foot not yet lifted), and the standing row with the
  // two flags split into the two tripods each way.
  std::vector<TelemetryRow> rows;
  for (const TelemetryRow& r : walk()) {
    bool differs = false;
    for (const auto& l : r.legs) differs = differs || l.support != l.contact;
    if (differs && (rows.empty() || r.t > rows.back().t + 0.1)) rows.push_back(r);
  }
  ASSERT_GE(rows.size(), 2u) << "the walk has too few rows where support and contact differ";
  for (int tripod = 0; tripod < 2; ++tripod) {
    TelemetryRow r = row_at(0.0);
    for (std::size_t k = 0; k < 6; ++k) {
      const bool in_tripod = k % 2 == static_cast<std::size_t>(tripod);
      r.legs[k].support = tripod == 0 ? true : in_tripod;
      r.legs[k].contact = tripod == 0 ? in_tripod : true;
    }
    rows.push_back(r);
  }
  for (FootMarking m : {FootMarking::kContact, FootMarking::kGaitPhase}) {
    const TopView v(m);
    Renderer r;
    std::string why;
    ASSERT_TRUE(r.init(robot(), v.opt, &why)) << why;
    int differing_feet = 0, telling = 0;
    for (const TelemetryRow& row : rows) {
      ASSERT_TRUE(r.render(row, "", &why)) << why;
      for (std::size_t k = 0; k < 6; ++k) {
        const auto [red, blue] = red_and_blue_foot_pixels(r.frame(), v, row, k);
        const bool in_polygon = bears(m, row.legs[k]);
        if (row.legs[k].support != row.legs[k].contact) ++differing_feet;
        EXPECT_TRUE(in_polygon ? red >= 3 && blue == 0 : blue >= 3 && red == 0)
            << "t " << row.t << " leg " << k + 1 << (in_polygon ? " spans" : " is not in") << " the polygon, red "
            << red << " px, blue " << blue << " px (support " << row.legs[k].support << ", contact "
            << row.legs[k].contact << ")";
      }
      const GroundCheck g = check_polygon_fill(r.frame(), v, row);
      EXPECT_GT(g.checked, 200) << "t " << row.t;
      EXPECT_EQ(g.mismatched, 0) << "t " << row.t
                                 << ": ground tinted outside the hull of the red feet, or bare inside it";
      telling += g.telling;
    }
    EXPECT_GE(differing_feet, 8);
    EXPECT_GT(telling, 100) << "too few ground points inside one hull and not the other";
  }
}

TEST(RenderTest, RejectsBadSizes) {
  Renderer r;
  std::string why;
  RenderOptions o;
  o.width = 0;
  EXPECT_FALSE(r.init(robot(), o, &why));
  EXPECT_FALSE(why.empty());
  const TelemetryRow row;
  Renderer none;
  EXPECT_FALSE(none.render(row, "", &why));
}

TEST(VideoTest, ExpectedFrameCountSizeCodecAndMotion) {
  Renderer r;
  std::string why;
  ASSERT_TRUE(r.init(robot(), small(false), &why)) << why;  // no overlay: differences are motion
  hexplorer::render::VideoEncoder enc;
  const std::string path = temp_path("walk.mp4").string();
  ASSERT_TRUE(enc.open(path, kW, kH, kFps, &why)) << why;
  const int n = static_cast<int>(std::lround(kSeconds * kFps));
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(r.render(row_at(static_cast<double>(k) / kFps), "", &why)) << why;
    ASSERT_TRUE(enc.write(r.frame(), &why)) << why;
  }
  EXPECT_FALSE(fs::exists(path)) << "the file appears only on close";
  ASSERT_TRUE(enc.close(&why)) << why;
  EXPECT_EQ(enc.encoder_name(), "libx264");
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));

  const VideoProbe p = probe(path);
  ASSERT_TRUE(p.error.empty()) << p.error;
  EXPECT_EQ(p.codec, AV_CODEC_ID_H264);
  EXPECT_EQ(p.width, kW);
  EXPECT_EQ(p.height, kH);
  EXPECT_EQ(p.header_frames, n);
  EXPECT_EQ(p.packets, n);
  EXPECT_EQ(p.decoded, n);
  EXPECT_NEAR(p.duration_s, kSeconds, 0.5 / kFps);
  ASSERT_EQ(p.y_variance.size(), static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) EXPECT_GT(p.y_variance[static_cast<std::size_t>(k)], 100.0) << "frame " << k;
  // Consecutive frames differ wherever the robot moved between them (body or a foot by
  // more than 1 mm; the filtered command starts from rest, so the first frames may not).
  int moving = 0, still = 0;
  for (int k = 1; k < n; ++k) {
    const TelemetryRow& a = row_at(static_cast<double>(k - 1) / kFps);
    const TelemetryRow& b = row_at(static_cast<double>(k) / kFps);
    double motion = std::hypot(b.body_x - a.body_x, b.body_z - a.body_z);
    for (std::size_t i = 0; i < 6; ++i) motion = std::max(motion, (b.legs[i].foot_W - a.legs[i].foot_W).norm());
    if (motion < 1e-3) continue;
    ++moving;
    if (!(p.y_mean_diff[static_cast<std::size_t>(k)] > 0.05)) {
      ++still;
      ADD_FAILURE() << "frame " << k << " moved " << motion << " m, mean |dY| " << p.y_mean_diff[static_cast<std::size_t>(k)];
    }
  }
  EXPECT_GT(moving, n / 2);
  EXPECT_EQ(still, 0);
  fs::remove(path);
}

TEST(VideoTest, RejectsOddSizesAndUnopenedWrites) {
  hexplorer::render::VideoEncoder enc;
  std::string why;
  EXPECT_FALSE(enc.open(temp_path("odd.mp4").string(), 321, 240, 30, &why));
  EXPECT_NE(why.find("even"), std::string::npos) << why;
  EXPECT_FALSE(enc.is_open());
  Image im;
  EXPECT_FALSE(enc.write(im, &why));
}

/// A synthetic frame: a uniform grey `level` with a noise band (seeded by `seed`) in the
/// top quarter, so frames are told apart and the encoder has bits to write.
Image synthetic_frame(int w, int h, int level, unsigned seed, bool noisy_everywhere = false) {
  Image im;
  im.width = w;
  im.height = h;
  im.bgrx.assign(4 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h), static_cast<std::uint8_t>(level));
  unsigned x = seed * 2654435761u + 1u;
  const int rows = noisy_everywhere ? h : h / 4;
  for (std::size_t i = 0, n = 4 * static_cast<std::size_t>(w) * static_cast<std::size_t>(rows); i < n; ++i) {
    x = x * 1664525u + 1013904223u;
    im.bgrx[i] = static_cast<std::uint8_t>(x >> 24);
  }
  return im;
}

/// Mean luma of the bottom three quarters of each decoded frame of `path` (empty when it
/// cannot be read).
std::vector<double> decoded_lower_luma(const std::string& path) { return probe(path).y_lower_mean; }

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::string out(static_cast<std::size_t>(std::max<std::streamoff>(0, in.tellg())), '\0');
  in.seekg(0);
  in.read(out.data(), static_cast<std::streamsize>(out.size()));
  return out;
}

TEST(VideoTest, IndexPrecedesTheMediaSoTheFileStreams) {
  constexpr int n = 45;
  for (int depth : {0, 2}) {
    hexplorer::render::VideoOptions vo;
    vo.pipeline_depth = depth;
    hexplorer::render::VideoEncoder enc;
    std::string why;
    const std::string path = temp_path("stream" + std::to_string(depth) + ".mp4").string();
    ASSERT_TRUE(enc.open(path, kW, kH, kFps, &why, vo)) << why;
    for (int k = 0; k < n; ++k)
      ASSERT_TRUE(enc.write(synthetic_frame(kW, kH, 40 + 3 * k, static_cast<unsigned>(k)), &why)) << why;
    ASSERT_TRUE(enc.close(&why)) << why;
    const std::vector<std::string> boxes = hexplorer::test::mp4_top_level_boxes(file_bytes(path));
    ASSERT_FALSE(boxes.empty()) << "depth " << depth << ": the top-level boxes do not tile the file";
    EXPECT_EQ(boxes.front(), "ftyp");
    const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
    const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
    ASSERT_NE(moov, boxes.end()) << "depth " << depth << ": no moov box";
    ASSERT_NE(mdat, boxes.end()) << "depth " << depth << ": no mdat box";
    EXPECT_LT(moov - boxes.begin(), mdat - boxes.begin()) << "depth " << depth << ": moov after mdat";
    const VideoProbe p = probe(path);  // and the moved index still points at every frame
    ASSERT_TRUE(p.error.empty()) << p.error;
    EXPECT_EQ(p.header_frames, n);
    EXPECT_EQ(p.decoded, n);
    fs::remove(path);
  }
}

TEST(VideoTest, ColourConversionIsBt601LimitedRange) {
  const int w = 64, h = 32;
  const Image im = synthetic_frame(w, h, 0, 7, true);
  std::vector<std::uint8_t> y(static_cast<std::size_t>(w * h)), u(static_cast<std::size_t>(w * h / 4)),
      v(static_cast<std::size_t>(w * h / 4));
  hexplorer::render::bgrx_to_yuv420p(im.bgrx.data(), im.stride(), w, h, y.data(), w, u.data(), w / 2, v.data(), w / 2);
  int worst = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const auto p = im.rgb(c, r);
      const double ey = 16.0 + (65.481 * p[0] + 128.553 * p[1] + 24.966 * p[2]) / 255.0;
      worst = std::max(worst, static_cast<int>(std::lround(std::abs(ey - y[static_cast<std::size_t>(r * w + c)]))));
    }
  for (int r = 0; r < h / 2; ++r)
    for (int c = 0; c < w / 2; ++c) {
      double R = 0, G = 0, B = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const auto p = im.rgb(2 * c + dx, 2 * r + dy);
          R += p[0] / 4.0;
          G += p[1] / 4.0;
          B += p[2] / 4.0;
        }
      const double eu = 128.0 + (-37.797 * R - 74.203 * G + 112.0 * B) / 255.0;
      const double ev = 128.0 + (112.0 * R - 93.786 * G - 18.214 * B) / 255.0;
      const std::size_t k = static_cast<std::size_t>(r * (w / 2) + c);
      worst = std::max(worst, static_cast<int>(std::lround(std::abs(eu - u[k]))));
      worst = std::max(worst, static_cast<int>(std::lround(std::abs(ev - v[k]))));
    }
  EXPECT_LE(worst, 1);
}

TEST(VideoTest, PipelinedWriterDeliversEveryFrameInOrderAsTheSequentialOne) {
  constexpr int n = 75;
  const auto level = [](int k) { return 40 + (k * 37) % 170; };  // no two neighbours alike
  std::string files[2];
  for (int depth : {0, 2}) {
    hexplorer::render::VideoOptions vo;
    vo.pipeline_depth = depth;
    hexplorer::render::VideoEncoder enc;
    std::string why;
    const std::string path = temp_path("order" + std::to_string(depth) + ".mp4").string();
    ASSERT_TRUE(enc.open(path, kW, kH, kFps, &why, vo)) << why;
    for (int k = 0; k < n; ++k) ASSERT_TRUE(enc.write(synthetic_frame(kW, kH, level(k), static_cast<unsigned>(k)), &why)) << why;
    EXPECT_EQ(enc.frames_written(), n);
    ASSERT_TRUE(enc.close(&why)) << why;
    const VideoProbe p = probe(path);
    ASSERT_TRUE(p.error.empty()) << p.error;
    EXPECT_EQ(p.header_frames, n);
    EXPECT_EQ(p.decoded, n);
    EXPECT_NEAR(p.duration_s, static_cast<double>(n) / kFps, 0.5 / kFps);
    const std::vector<double> luma = decoded_lower_luma(path);
    ASSERT_EQ(luma.size(), static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k)
      EXPECT_NEAR(luma[static_cast<std::size_t>(k)], 16.0 + 219.0 * level(k) / 255.0, 2.0) << "depth " << depth << " frame " << k;
    files[depth == 0 ? 0 : 1] = file_bytes(path);
    fs::remove(path);
  }
  EXPECT_FALSE(files[0].empty());
  EXPECT_TRUE(files[0] == files[1]) << "the pipelined file differs from the sequential one";
}

TEST(VideoTest, AnEncoderErrorIsReportedAndLeavesNoFile) {
  // Files of this process may not grow past 64 kB for the test (the header fits; the
  // frames' packets, noise to x264, do not): the muxer's writes then fail with EFBIG, on
  // the encoder's worker with a pipeline.
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  for (int depth : {0, 2}) {
    const std::string path = temp_path("big" + std::to_string(depth) + ".mp4").string();
    hexplorer::render::VideoOptions vo;
    vo.pipeline_depth = depth;
    hexplorer::render::VideoEncoder enc;
    std::string why;
    rlimit small = old;
    small.rlim_cur = 64 * 1024;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    const bool opened = enc.open(path, kW, kH, kFps, &why, vo);
    bool failed = false;
    int k = 0;
    for (; opened && k < 300 && !failed; ++k)
      failed = !enc.write(synthetic_frame(kW, kH, 128, static_cast<unsigned>(k), true), &why);
    std::string close_why;
    const bool closed = opened && enc.close(&close_why);
    setrlimit(RLIMIT_FSIZE, &old);
    ASSERT_TRUE(opened) << why;
    EXPECT_TRUE(failed) << "depth " << depth << ": 300 frames of noise written into 64 kB";
    EXPECT_NE(why.find("File too large"), std::string::npos) << why;
    EXPECT_LT(k, 100) << "the error came late";
    EXPECT_FALSE(enc.write(synthetic_frame(kW, kH, 128, 1), &why)) << "a failed encoder keeps failing";
    EXPECT_FALSE(closed) << "depth " << depth;
    EXPECT_FALSE(close_why.empty());
    EXPECT_FALSE(fs::exists(path));
    EXPECT_FALSE(fs::exists(path + ".partial"));
  }
  std::signal(SIGXFSZ, old_handler);
}

TEST(SnapshotTest, PngHasTheFrameSize) {
  Renderer r;
  std::string why;
  ASSERT_TRUE(r.init(robot(), small(true), &why)) << why;
  ASSERT_TRUE(r.render(row_at(1.0), "", &why)) << why;
  const std::string path = temp_path("snap.png").string();
  ASSERT_TRUE(hexplorer::render::write_png(path, r.frame(), &why)) << why;
  int w = 0, h = 0;
  ASSERT_TRUE(png_size(path, w, h));
  EXPECT_EQ(w, kW);
  EXPECT_EQ(h, kH);
  fs::remove(path);
}

#ifdef HEXPLORER_SIM_APP
TEST(SnapshotTest, SimAppWritesVideoAndSnapshot) {
  const fs::path video = temp_path("app.mp4"), png = temp_path("app.png");
  const fs::path scratch = video.parent_path();
  const std::string app = HEXPLORER_SIM_APP;
  std::string out;
  ASSERT_EQ(run_app(app, {"--backend", "kinematic", "--vx", "0.02", "--duration", "2", "--size", "320x240", "--fps", "25",
                          "--video", video.string(), "--snapshot", "1.5:" + png.string(), "--quiet"},
                    scratch, out),
            0)
      << out;
  int w = 0, h = 0;
  ASSERT_TRUE(png_size(png.string(), w, h));
  EXPECT_EQ(w, 320);
  EXPECT_EQ(h, 240);
  const VideoProbe p = probe(video.string());
  ASSERT_TRUE(p.error.empty()) << p.error;
  EXPECT_EQ(p.codec, AV_CODEC_ID_H264);
  EXPECT_EQ(p.width, 320);
  EXPECT_EQ(p.height, 240);
  EXPECT_EQ(p.decoded, 50);  // duration × fps
  fs::remove(video);
  fs::remove(png);
  // A bad size and a snapshot after the end are refused, naming the option, and leave no file.
  EXPECT_EQ(run_app(app, {"--backend", "kinematic", "--vx", "0.02", "--duration", "1", "--size", "321x240", "--video",
                          video.string(), "--quiet"},
                    scratch, out),
            2);
  EXPECT_NE(out.find("--size"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(video));
  EXPECT_EQ(run_app(app, {"--backend", "kinematic", "--vx", "0.02", "--duration", "1", "--size", "64x48", "--snapshot",
                          "5:" + png.string(), "--quiet"},
                    scratch, out),
            2);
  EXPECT_NE(out.find("--snapshot"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(png));
}
#endif

}  // namespace
