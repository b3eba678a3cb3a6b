#pragma once
/// The text and timeline overlay, drawn with stb_easy_font quads.
#include <string_view>

#include "ptnsb/render/frame.hpp"
#include "ptnsb/render/frame_geometry.hpp"

namespace ptnsb::render {

/// Appends `text` at pixel (x, y) (top-left of the first line), each font pixel `scale` pixels.
/// Returns the width of the text in pixels.
double draw_text(Mesh& mesh, std::string_view text, double x, double y, double scale,
                 Colour colour);
/// Width in pixels of the widest line of `text` at `scale`.
double text_width(std::string_view text, double scale);

/// Appends the overlay: top-left panel (title, sim time, max formation error, contacts),
/// follower legend, and the timeline bar at the bottom with ticks at t0+T, t0+2T, t0+3T and a
/// cursor at the current time. Font scale grows with the image height (2 at 720 rows).
void build_overlay(const FrameScene& scene, const FrameState& state, int width, int height,
                   Mesh& mesh);

}  // namespace ptnsb::render
