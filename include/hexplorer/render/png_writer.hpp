#pragma once
/// \file png_writer.hpp
/// Writes a frame as an 8-bit RGB PNG with Cairo's PNG writer (via `path.partial`,
/// renamed into place).
#include <string>

#include "hexplorer/render/image.hpp"

namespace hexplorer::render {

bool write_png(const std::string& path, const render::Image& image, std::string* why);

}  // namespace hexplorer::render
