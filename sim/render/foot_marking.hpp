#pragma once
// The one rule that decides which feet the renderer shows as bearing the robot
// (RenderOptions::feet): the scene colours the feet and builds the support polygon from
// it, the overlay's legend names it, so a red foot is always a corner (or inside) of the
// drawn polygon and a blue one never counts toward it.  Private to sim/render/.
#include "hexplorer/render/renderer.hpp"
#include "hexplorer/sim/telemetry.hpp"

namespace hexplorer::render {

/// True if `leg` bears the robot under `marking`: drawn red, and one of the feet the
/// support polygon is the convex hull of.
inline bool bears_the_robot(FootMarking marking, const sim::LegTelemetry& leg) {
  return marking == FootMarking::kContact ? leg.contact : leg.support;
}

/// The legend's words for the red feet, the blue feet and the polygon.
struct FootLegend {
  const char* bearing;
  const char* not_bearing;
  const char* polygon;
};

inline FootLegend foot_legend(FootMarking marking) {
  if (marking == FootMarking::kContact) return {"foot in contact", "foot in the air", "polygon of feet in contact"};
  return {"support phase", "transfer phase", "polygon of support-phase feet"};
}

}  // namespace hexplorer::render
