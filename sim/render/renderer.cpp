// OSMesa off-screen renderer of the walking robot (renderer.hpp): the 3-D scene
// (scene.hpp), then the text overlay (overlay.hpp) on the same frame.
#include "hexplorer/render/renderer.hpp"

#include <string>

#include <cairo.h>

#include "overlay.hpp"
#include "scene.hpp"

namespace hexplorer::render {

struct Renderer::Impl {
  Scene scene;
  cairo_surface_t* surface = nullptr;  // the overlay's view of scene.frame's pixels

  ~Impl() {
    if (surface) cairo_surface_destroy(surface);
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;

const Image& Renderer::frame() const { return impl_->scene.frame; }
std::string Renderer::gl_renderer() const { return impl_->scene.renderer; }
std::string Renderer::gl_version() const { return impl_->scene.version; }
const RenderOptions& Renderer::options() const { return impl_->scene.opt; }

bool Renderer::init(const RobotModel& robot, const RenderOptions& options, std::string* why) {
  const auto bad = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (options.width < 16 || options.height < 16 || options.width > 8192 || options.height > 8192)
    return bad("render size out of range (16..8192)");
  Impl& d = *impl_;
  if (d.surface) cairo_surface_destroy(d.surface);
  d.surface = nullptr;
  if (!d.scene.create_context(robot, options, why)) return false;
  d.surface = cairo_image_surface_create_for_data(d.scene.frame.bgrx.data(), CAIRO_FORMAT_RGB24, options.width,
                                                  options.height, d.scene.frame.stride());
  if (cairo_surface_status(d.surface) != CAIRO_STATUS_SUCCESS) return bad("cairo surface failed");
  d.scene.prepare();
  return true;
}

bool Renderer::render(const sim::TelemetryRow& row, const std::string& command, std::string* why) {
  Impl& d = *impl_;
  if (!d.scene.ctx) {
    if (why) *why = "renderer not initialized";
    return false;
  }
  if (!d.scene.draw(row, why)) return false;
  if (d.scene.opt.overlay) draw_overlay(d.surface, d.scene.opt, row, command);
  return true;
}

}  // namespace hexplorer::render
