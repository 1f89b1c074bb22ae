#pragma once
/// \file image.hpp
/// The frame the renderer draws into and the encoder and PNG writer read: 8-bit BGRX
/// (byte order B, G, R, X in memory; the X byte is ignored), top row first, tightly packed
/// (stride = 4 × width).  This is Cairo's CAIRO_FORMAT_RGB24 on a little-endian machine
/// and FFmpeg's AV_PIX_FMT_BGR0, so the text overlay, the PNG writer and the video
/// encoder's YUV conversion all use the buffer as it is, with no conversion or copy.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hexplorer::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> bgrx;  ///< 4 × width × height bytes

  int stride() const { return 4 * width; }
  bool empty() const { return width <= 0 || height <= 0; }
  /// (R, G, B) of pixel (x, y), y = 0 the top row.
  std::array<std::uint8_t, 3> rgb(int x, int y) const {
    const std::size_t i = 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                               static_cast<std::size_t>(x));
    return {bgrx[i + 2], bgrx[i + 1], bgrx[i]};
  }
  /// The pixels as packed RGB, top row first (3 × width × height bytes).
  std::vector<std::uint8_t> to_rgb() const {
    std::vector<std::uint8_t> out(3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    for (std::size_t p = 0, n = out.size() / 3; p < n; ++p) {
      out[3 * p] = bgrx[4 * p + 2];
      out[3 * p + 1] = bgrx[4 * p + 1];
      out[3 * p + 2] = bgrx[4 * p];
    }
    return out;
  }
};

}  // namespace hexplorer::render
