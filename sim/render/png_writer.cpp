#include "hexplorer/render/png_writer.hpp"

#include <cstdio>

#include <cairo.h>

namespace hexplorer::render {

bool write_png(const std::string& path, const render::Image& image, std::string* why) {
  const auto bad = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (image.empty() || image.bgrx.size() < 4 * static_cast<std::size_t>(image.width) *
                                               static_cast<std::size_t>(image.height))
    return bad("write_png: empty image");
  if (cairo_format_stride_for_width(CAIRO_FORMAT_RGB24, image.width) != image.stride())
    return bad("write_png: unexpected stride");
  // Cairo does not write through the pointer when saving; the cast only satisfies its API.
  cairo_surface_t* s = cairo_image_surface_create_for_data(
      const_cast<unsigned char*>(image.bgrx.data()), CAIRO_FORMAT_RGB24, image.width, image.height,
      image.stride());
  const std::string partial = path + ".partial";
  cairo_status_t st = cairo_surface_status(s);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_write_to_png(s, partial.c_str());
  cairo_surface_destroy(s);
  if (st != CAIRO_STATUS_SUCCESS) {
    std::remove(partial.c_str());
    return bad("cannot write " + path + ": " + cairo_status_to_string(st));
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    return bad("cannot rename " + partial + " to " + path);
  }
  return true;
}

}  // namespace hexplorer::render
