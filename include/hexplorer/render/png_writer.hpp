#pragma once
/// \file png_writer.hpp
/// Writes a frame as an 8-bit RGB PNG with Cairo's PNG writer, whole or not at all
/// (cli::OutputFile: a regular file through a temporary renamed into place; a FIFO, a
/// device or "-" directly).
#include <string>

#include "hexplorer/render/image.hpp"

namespace hexplorer::render {

bool write_png(const std::string& path, const render::Image& image, std::string* why);

}  // namespace hexplorer::render
