#pragma once
// The renderer's text overlay (renderer.hpp), drawn with Cairo over the finished 3-D
// frame: t, the command, β, α and S_M at the top left, the legend at the bottom left.
// Private to sim/render/.
#include <string>

#include <cairo.h>

#include "hexplorer/render/renderer.hpp"
#include "hexplorer/sim/telemetry.hpp"

namespace hexplorer::render {

/// Draws the overlay of `row` onto `surface` (the frame's pixels); `command` is the
/// command text (empty: the row's filtered command).
void draw_overlay(cairo_surface_t* surface, const RenderOptions& opt, const sim::TelemetryRow& row,
                  const std::string& command);

}  // namespace hexplorer::render
