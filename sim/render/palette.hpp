#pragma once
// The renderer's colours, shared by the 3-D scene (scene.cpp) and the overlay's legend
// (overlay.cpp).  Private to sim/render/.

namespace hexplorer::render {

struct Rgb {
  double r, g, b;
};
// Palette (thesis Fig. 4.6 in colour).
inline constexpr Rgb kSky{0.80, 0.85, 0.91};
inline constexpr Rgb kGround{0.90, 0.90, 0.87};
inline constexpr Rgb kGridFine{0.78, 0.78, 0.76};
inline constexpr Rgb kGridMetre{0.55, 0.55, 0.53};
inline constexpr Rgb kRing{0.72, 0.74, 0.78};
inline constexpr Rgb kBox{0.30, 0.33, 0.38};
inline constexpr Rgb kBracket{0.50, 0.52, 0.55};
inline constexpr Rgb kLink{0.20, 0.38, 0.70};
inline constexpr Rgb kCoupler{0.12, 0.25, 0.50};
inline constexpr Rgb kScrew{0.90, 0.68, 0.15};
inline constexpr Rgb kBearingFoot{0.85, 0.10, 0.10};
inline constexpr Rgb kFreeFoot{0.10, 0.45, 0.95};
inline constexpr Rgb kPolygon{0.90, 0.20, 0.20};
inline constexpr Rgb kCom{0.10, 0.10, 0.10};
/// The leg the five-leg degraded mode parks: links, coupler and foot (docs/gait.md).
inline constexpr Rgb kParkedLeg{0.62, 0.40, 0.72};

}  // namespace hexplorer::render
