#pragma once
/// The text and timeline overlay, drawn with stb_easy_font quads.
#include <string>
#include <string_view>
#include <vector>

#include "ptnsb/render/frame.hpp"
#include "ptnsb/render/frame_geometry.hpp"

namespace ptnsb::render {

/// Appends `text` at pixel (x, y) (top-left of the first line), each font pixel `scale` pixels.
/// Returns the width of the text in pixels.
double draw_text(Mesh& mesh, std::string_view text, double x, double y, double scale,
                 Colour colour);
/// Width in pixels of the widest line of `text` at `scale`.
double text_width(std::string_view text, double scale);

/// A label of a timeline tick: its text and the x of its left edge, in pixels.
struct TimelineLabel {
  std::string text;
  double x = 0;
};
/// Labels for the ticks at t0+T, t0+2T, t0+3T, whose x are `tick_x` (in order; the ticks inside
/// the run only), that never overlap: the full names ("t0+2T") centred on their ticks when they
/// fit, else short ones ("2T"), else one label ("t0+T, 2T, 3T") that starts at the first tick.
/// In a long run the ticks crowd together at the left of the bar.
std::vector<TimelineLabel> timeline_labels(const std::vector<double>& tick_x, double scale);

/// The scale bar of a frame: `metres` long (1, 2 or 5 x 10^k, the longest that fits in a sixth
/// of the image width), from pixel x0 to x1 = x0 + metres * camera.scale on row y (its centre
/// line), `thickness` pixels high.
struct ScaleBar {
  double metres = 1;
  double x0 = 0, x1 = 0, y = 0, thickness = 0;
  std::string label;  ///< "1 m", "50 cm", "2 km"...
};
ScaleBar scale_bar(const Camera& camera);

/// The grid step of the axes: the scale bar's length.
double axis_step(const Camera& camera);

/// Appends the optional axes, under the world layer: light grid lines every axis_step metres,
/// the x coordinate of each labelled along the top of the timeline panel, the y along the left.
void build_axes(const Camera& camera, Mesh& mesh);

/// A rectangle in pixels, y down.
struct PixelBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
/// Where the info panel and the legend go, and the camera that leaves them clear of the scene.
struct PanelPlacement {
  Camera camera;
  PixelBox info, legend;  ///< the info panel at its widest over the run, and the legend
  bool column = false;    ///< both down the left side (FrameScene::panels_in_column)
};
/// The panels in the top corners when they miss the scene's box `bounds` as `fitted` shows it;
/// else both stacked down the left side, and the camera refitted into the width beside them
/// (robotarium-arena, whose walls span the frame's height, had both over its top wall); the
/// corners again when the column would not fit above the timeline.
/// `margin` is the one Camera::fit gave `fitted`, kept on every side of the refitted scene.
PanelPlacement place_panels(const FrameScene& scene, const Bounds& bounds, const Camera& fitted,
                            double margin);

/// Appends the overlay: top-left panel (title, sim time, max formation error, contacts), the
/// legend (one swatch per follower up to 20, in two columns above 10; beyond, the colour map by
/// index as one bar from the first follower to the last), the scale bar, and the timeline bar
/// at the bottom with ticks at t0+T, t0+2T, t0+3T and a cursor at the current time. Font scale
/// grows with the image height (2 at 720 rows).
void build_overlay(const FrameScene& scene, const FrameState& state, const Camera& camera,
                   bool show_scale_bar, Mesh& mesh);

}  // namespace ptnsb::render
