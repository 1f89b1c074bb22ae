#include "hexplorer/render/png_writer.hpp"

#include <cstdio>

#include <cairo.h>

#include "hexplorer/cli/output_file.hpp"

namespace hexplorer::render {

namespace {

/// Cairo's PNG bytes into the output file's stream.
cairo_status_t write_bytes(void* closure, const unsigned char* data, unsigned int length) {
  std::FILE* f = static_cast<std::FILE*>(closure);
  return std::fwrite(data, 1, length, f) == length ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

}  // namespace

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
  cli::OutputFile out;
  if (!out.open(path, "PNG", why)) return false;
  // Cairo does not write through the pointer when saving; the cast only satisfies its API.
  cairo_surface_t* s = cairo_image_surface_create_for_data(
      const_cast<unsigned char*>(image.bgrx.data()), CAIRO_FORMAT_RGB24, image.width, image.height,
      image.stride());
  cairo_status_t st = cairo_surface_status(s);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_write_to_png_stream(s, &write_bytes, out.stream());
  cairo_surface_destroy(s);
  if (st != CAIRO_STATUS_SUCCESS) return bad("cannot write " + path + ": " + cairo_status_to_string(st));
  return out.commit(why);
}

}  // namespace hexplorer::render
