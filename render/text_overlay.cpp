#include "text_overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace ptnsb::render {
namespace {

/// stb_easy_font's vertex layout: x, y, z floats and 4 colour bytes.
struct EasyFontVertex {
  float x, y, z;
  unsigned char colour[4];
};
static_assert(sizeof(EasyFontVertex) == 16);

std::string format(const char* pattern, double value) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

}  // namespace

double text_width(std::string_view text, double scale) {
  std::string copy(text);
  return stb_easy_font_width(copy.data()) * scale;
}

double draw_text(Mesh& mesh, std::string_view text, double x, double y, double scale,
                 Colour colour) {
  std::string copy(text);
  // About 270 bytes of vertices per character at most; size the buffer from the text.
  std::vector<EasyFontVertex> buffer(copy.size() * 70 + 64);
  unsigned char rgba[4] = {colour.r, colour.g, colour.b, colour.a};
  const int quads = stb_easy_font_print(0, 0, copy.data(), rgba, buffer.data(),
                                        static_cast<int>(buffer.size() * sizeof(EasyFontVertex)));
  for (int q = 0; q < quads; ++q) {
    Vec2 corner[4];
    for (int k = 0; k < 4; ++k) {
      const EasyFontVertex& v = buffer[static_cast<std::size_t>(4 * q + k)];
      corner[k] = Vec2(x + scale * v.x, y + scale * v.y);
    }
    mesh.quad(corner[0], corner[1], corner[2], corner[3], colour);
  }
  return text_width(text, scale);
}

std::vector<TimelineLabel> timeline_labels(const std::vector<double>& tick_x, double scale) {
  const double gap = 0.5 * text_width("0", scale);
  for (const auto& names : {std::vector<std::string>{"t0+T", "t0+2T", "t0+3T"},
                            std::vector<std::string>{"T", "2T", "3T"}}) {
    std::vector<TimelineLabel> labels;
    double right = -1e300;  // right edge of the previous label
    for (std::size_t k = 0; k < tick_x.size(); ++k) {
      const double w = text_width(names[k], scale);
      const double x = tick_x[k] - 0.5 * w;
      if (x < right + gap) break;
      labels.push_back({names[k], x});
      right = x + w;
    }
    if (labels.size() == tick_x.size()) return labels;
  }
  const char* all[3] = {"t0+T", "t0+T, 2T", "t0+T, 2T, 3T"};
  return {{all[tick_x.size() - 1], tick_x.front() - 0.5 * text_width("t0+T", scale)}};
}

namespace {

double font_scale(int height) {
  return std::max(1.0, std::round(height / 360.0));
}

/// Top of the timeline panel (and the bottom of the space above it), in pixels.
double timeline_top(int height) {
  const double line = 12 * font_scale(height);
  return height - 2.2 * line - 1.6 * line;
}

/// 1, 2 or 5 x 10^k: the largest not above `limit`.
double nice_length(double limit) {
  const double decade = std::pow(10.0, std::floor(std::log10(limit)));
  for (const double m : {5.0, 2.0, 1.0})
    if (m * decade <= limit * (1 + 1e-9)) return m * decade;
  return decade;
}

std::string length_label(double metres) {
  char text[32];
  if (metres >= 1000) {
    std::snprintf(text, sizeof text, "%g km", metres / 1000);
  } else if (metres >= 1) {
    std::snprintf(text, sizeof text, "%g m", metres);
  } else if (metres >= 0.01) {
    std::snprintf(text, sizeof text, "%g cm", std::round(metres * 1e4) / 100);
  } else {
    std::snprintf(text, sizeof text, "%g mm", std::round(metres * 1e6) / 1000);
  }
  return text;
}

}  // namespace

ScaleBar scale_bar(const Camera& camera) {
  const double scale = font_scale(camera.height);
  const double pad = 8 * scale;
  ScaleBar bar;
  bar.metres = axis_step(camera);
  bar.x0 = std::round(3 * pad);
  bar.x1 = bar.x0 + bar.metres * camera.scale;
  bar.thickness = std::round(2 * scale);
  bar.y = std::round(timeline_top(camera.height) - 1.5 * pad) - 0.5 * bar.thickness;
  bar.label = length_label(bar.metres);
  return bar;
}

double axis_step(const Camera& camera) {
  return nice_length(camera.width / 6.0 / camera.scale);
}

void build_axes(const Camera& camera, Mesh& mesh) {
  const double scale = font_scale(camera.height);
  const double step = axis_step(camera);
  const Vec2 low = camera.to_world(Vec2(0, camera.height));
  const Vec2 high = camera.to_world(Vec2(camera.width, 0));
  const double label_y = timeline_top(camera.height) - 14 * scale;
  const Colour label_colour{120, 120, 120, 255};
  char text[32];
  for (double x = std::ceil(low.x() / step) * step; x <= high.x(); x += step) {
    const double px = camera.to_pixel(Vec2(x, 0)).x();
    mesh.quad(Vec2(px - 0.5, 0), Vec2(px + 0.5, 0), Vec2(px + 0.5, camera.height),
              Vec2(px - 0.5, camera.height), kAxisColour);
    // Labels clear of the scale bar's corner.
    if (px < scale_bar(camera).x1 + 16 * scale) continue;
    std::snprintf(text, sizeof text, "%g", std::abs(x) < 1e-9 * step ? 0.0 : x);
    draw_text(mesh, text, px + 2 * scale, label_y, scale, label_colour);
  }
  for (double y = std::ceil(low.y() / step) * step; y <= high.y(); y += step) {
    const double py = camera.to_pixel(Vec2(0, y)).y();
    mesh.quad(Vec2(0, py - 0.5), Vec2(camera.width, py - 0.5), Vec2(camera.width, py + 0.5),
              Vec2(0, py + 0.5), kAxisColour);
    if (py > label_y - 24 * scale) continue;  // above the scale bar and the timeline
    std::snprintf(text, sizeof text, "%g", std::abs(y) < 1e-9 * step ? 0.0 : y);
    draw_text(mesh, text, 2 * scale, py - 10 * scale, scale, label_colour);
  }
}

namespace {

// The info panel's lines: title, time, error, contacts.
std::vector<std::string> info_lines(const FrameScene& scene, const FrameState& state) {
  std::vector<std::string> lines;
  if (!scene.title.empty()) lines.push_back(scene.title);
  lines.push_back(format("t = %.3f s", state.time));
  // With robots that turn the error is of the controlled point q_i, not of the body p_i drawn.
  const bool turning =
      std::any_of(scene.lookaheads.begin(), scene.lookaheads.end(), [](double l) { return l > 0; });
  lines.push_back(
      format(turning ? "max |q_i - p_L - delta_i| = %.4f m" : "max |p_i - p_L - delta_i| = %.4f m",
             state.max_formation_error));
  lines.push_back("contacts: " + std::to_string(state.contact_count));
  return lines;
}

// The legend's rows: one per follower up to 20 (two columns above 10), else the colour bar's
// two, then the leader and the target.
struct LegendShape {
  bool palette = true;
  int columns = 1, rows = 0, bar_rows = 0;
  double column_w = 0, box_w = 0, box_h = 0;
};
// The rows after the followers': the leader, the targets, and the planned way when one is drawn.
std::vector<std::string> legend_tail(const FrameScene& scene) {
  std::vector<std::string> tail = {"leader", "target p_L + delta_i"};
  if (scene.way_follower >= 0 && scene.way_follower < scene.follower_count()) {
    tail.push_back("planned way of follower " +
                   scene.names[static_cast<std::size_t>(scene.way_follower)]);
  }
  return tail;
}

LegendShape legend_shape(const FrameScene& scene, double scale) {
  const double line = 12 * scale, pad = 8 * scale, swatch = 8 * scale;
  const int n = scene.follower_count();
  LegendShape shape;
  shape.palette = uses_palette(n);
  shape.columns = shape.palette && n > 10 ? 2 : 1;
  shape.rows = shape.palette ? (n + shape.columns - 1) / shape.columns : 0;
  shape.bar_rows = shape.palette ? 0 : 2;
  if (shape.palette) {
    for (int i = 0; i < n; ++i)
      shape.column_w =
          std::max(shape.column_w,
                   text_width("follower " + scene.names[static_cast<std::size_t>(i)], scale));
  }
  shape.column_w += swatch + 2 * pad;
  double w = shape.columns * shape.column_w;
  const std::vector<std::string> tail = legend_tail(scene);
  for (const auto& l : tail) w = std::max(w, text_width(l, scale) + swatch + 2 * pad);
  if (!shape.palette && n > 0) {
    w = std::max(w, text_width("followers by index (" + std::to_string(n) + "):", scale));
    w = std::max(w, 120 * scale + 2 * pad + text_width(scene.names.front(), scale) +
                        text_width(scene.names.back(), scale));
  }
  shape.box_w = w + 2 * pad;
  shape.box_h =
      static_cast<double>(shape.rows + shape.bar_rows + static_cast<int>(tail.size())) * line + pad;
  return shape;
}

// The info panel about as wide as it gets over a run: the last time's digits, an error below
// 100 m, up to 999 contacts (a wider line widens the panel rightwards, away from the scene).
Vec2 info_size(const FrameScene& scene, double scale) {
  FrameState wide;
  wide.time = -(scene.t0 + scene.duration);  // the last time's digits and a sign
  wide.max_formation_error = 99.9999;
  wide.contact_count = 999;
  double w = 0;
  const std::vector<std::string> lines = info_lines(scene, wide);
  for (const auto& l : lines) w = std::max(w, text_width(l, scale));
  const double pad = 8 * scale;
  return {w + 2 * pad, static_cast<double>(lines.size()) * 12 * scale + pad};
}

bool overlaps(const PixelBox& a, const PixelBox& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

}  // namespace

PanelPlacement place_panels(const FrameScene& scene, const Bounds& bounds, const Camera& fitted,
                            double margin) {
  const double scale = font_scale(fitted.height), pad = 8 * scale;
  const Vec2 info = info_size(scene, scale);
  const LegendShape legend = legend_shape(scene, scale);
  auto scene_box = [&](const Camera& camera) {
    const Vec2 a = camera.to_pixel(bounds.min), b = camera.to_pixel(bounds.max);
    return PixelBox{std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.x(), b.x()),
                    std::max(a.y(), b.y())};
  };
  PanelPlacement corners;
  corners.camera = fitted;
  corners.info = {pad, pad, pad + info.x(), pad + info.y()};
  corners.legend = {fitted.width - pad - legend.box_w, pad, fitted.width - pad, pad + legend.box_h};
  if (bounds.empty()) return corners;
  const PixelBox box = scene_box(fitted);
  if (!overlaps(box, corners.info) && !overlaps(box, corners.legend)) return corners;
  // Both panels down the left side, the scene fitted into the rest of the width (with the fit's
  // margin on its right): for a scene as tall as the frame (robotarium-arena's walls) the side
  // strips are too narrow for either panel, but one column of both costs it little.
  const double column = std::max(info.x(), legend.box_w) + 2 * pad;
  const double bottom = fitted.height - 4 * 12 * scale;  // the timeline panel's top
  if (pad + info.y() + pad + legend.box_h > bottom - pad) return corners;
  // The fit's margin above and below, a pad beside: the scene's centre right of the column.
  const Vec2 size = (bounds.max - bounds.min).cwiseMax(Vec2(1e-6, 1e-6));
  Camera camera = fitted;
  camera.scale = std::min((fitted.width - column - 2 * pad) / size.x(),
                          std::max(1.0, fitted.height - 2 * margin) / size.y());
  camera.centre = 0.5 * (bounds.min + bounds.max);
  camera.centre.x() -= 0.5 * column / camera.scale;
  PanelPlacement placed;
  placed.camera = camera;
  placed.info = {pad, pad, pad + info.x(), pad + info.y()};
  placed.legend = {pad, placed.info.y1 + pad, pad + legend.box_w,
                   placed.info.y1 + pad + legend.box_h};
  placed.column = true;
  return placed;
}

void build_overlay(const FrameScene& scene, const FrameState& state, const Camera& camera,
                   bool show_scale_bar, Mesh& mesh) {
  const int width = camera.width, height = camera.height;
  const double scale = font_scale(height);
  const double line = 12 * scale;  // stb_easy_font's line height is 12 font pixels
  const double pad = 8 * scale;
  const Colour panel{255, 255, 255, 215};
  const Colour frame_line{60, 60, 60, 160};

  // Top-left panel: title, time, error, contacts.
  const std::vector<std::string> lines = info_lines(scene, state);
  double panel_w = 0;
  for (const auto& l : lines) panel_w = std::max(panel_w, text_width(l, scale));
  const Vec2 p0(pad, pad);
  const Vec2 p1(pad + panel_w + 2 * pad, pad + static_cast<double>(lines.size()) * line + pad);
  mesh.quad(p0, Vec2(p1.x(), p0.y()), p1, Vec2(p0.x(), p1.y()), panel);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const Colour c =
        (k == lines.size() - 1 && state.contact_count > 0) ? kContactColour : kTextColour;
    draw_text(mesh, lines[k], 2 * pad, 1.6 * pad + static_cast<double>(k) * line, scale, c);
  }

  // Top-right legend. Up to 20 followers: one swatch each (two columns above 10), every colour
  // its own. Beyond: the colour map by index, one bar from the first follower to the last. Then
  // the leader and the targets.
  {
    const int n = scene.follower_count();
    const double swatch = 8 * scale;
    struct Entry {
      std::string label;
      int follower = -1;  // its swatch; -1: none (the leader, the target, the colour bar)
    };
    std::vector<Entry> followers;  // the follower rows, column by column
    const bool palette = uses_palette(n);
    if (palette) {
      for (int i = 0; i < n; ++i)
        followers.push_back({"follower " + scene.names[static_cast<std::size_t>(i)], i});
    }
    const int columns = palette && n > 10 ? 2 : 1;
    const int rows = palette ? (n + columns - 1) / columns : 0;
    std::string bar_title, bar_first, bar_last;
    if (!palette) {
      bar_title = "followers by index (" + std::to_string(n) + "):";
      bar_first = scene.names.front();
      bar_last = scene.names.back();
    }
    const std::vector<std::string> tail = legend_tail(scene);
    double column_w = 0;
    for (const Entry& e : followers) column_w = std::max(column_w, text_width(e.label, scale));
    column_w += swatch + 2 * pad;
    double w = columns * column_w;
    for (const auto& l : tail) w = std::max(w, text_width(l, scale) + swatch + 2 * pad);
    const double bar_w = 120 * scale;
    if (!palette) {
      w = std::max(w, text_width(bar_title, scale));
      w = std::max(w, bar_w + 2 * pad + text_width(bar_first, scale) + text_width(bar_last, scale));
    }
    const int bar_rows = palette ? 0 : 2;
    const double box_w = w + 2 * pad;
    const double box_h =
        static_cast<double>(rows + bar_rows + static_cast<int>(tail.size())) * line + pad;
    // Top right, or below the info panel down the left side (place_panels()).
    const Vec2 q0 = scene.panels_in_column ? Vec2(pad, pad + info_size(scene, scale).y() + pad)
                                           : Vec2(width - pad - box_w, pad);
    const Vec2 q1 = q0 + Vec2(box_w, box_h);
    mesh.quad(q0, Vec2(q1.x(), q0.y()), q1, Vec2(q0.x(), q1.y()), panel);
    auto row_y = [&](int row) { return q0.y() + 0.6 * pad + static_cast<double>(row) * line; };
    for (std::size_t k = 0; k < followers.size(); ++k) {
      const int column = static_cast<int>(k) / std::max(rows, 1);
      const int row = static_cast<int>(k) % std::max(rows, 1);
      const double x = q0.x() + pad + column * column_w;
      const double y = row_y(row);
      mesh.disc(Vec2(x + 0.5 * swatch, y + 0.45 * line), 0.5 * swatch,
                follower_colour(followers[k].follower, n));
      draw_text(mesh, followers[k].label, x + pad + swatch, y + 0.3 * scale, scale, kTextColour);
    }
    if (!palette) {
      const double x = q0.x() + pad;
      draw_text(mesh, bar_title, x, row_y(0) + 0.3 * scale, scale, kTextColour);
      const double y = row_y(1);
      const double first_w = text_width(bar_first, scale);
      draw_text(mesh, bar_first, x, y + 0.3 * scale, scale, kTextColour);
      const double b0 = x + first_w + pad;
      const int pieces = 64;
      for (int k = 0; k < pieces; ++k) {
        const double a = b0 + bar_w * k / pieces, b = b0 + bar_w * (k + 1) / pieces;
        mesh.quad(Vec2(a, y + 0.1 * line), Vec2(b, y + 0.1 * line), Vec2(b, y + 0.8 * line),
                  Vec2(a, y + 0.8 * line), colour_map((k + 0.5) / pieces));
      }
      draw_text(mesh, bar_last, b0 + bar_w + pad, y + 0.3 * scale, scale, kTextColour);
    }
    for (std::size_t k = 0; k < tail.size(); ++k) {
      const double y = row_y(rows + bar_rows + static_cast<int>(k));
      const Vec2 c(q0.x() + pad + 0.5 * swatch, y + 0.45 * line);
      if (k == 0) {
        const double h = 0.6 * swatch;
        mesh.quad(c + Vec2(0, -h), c + Vec2(h, 0), c + Vec2(0, h), c + Vec2(-h, 0), kLeaderColour);
      } else if (k == 1) {
        const double h = 0.45 * swatch;
        mesh.line(c - Vec2(h, h), c + Vec2(h, h), scale, kTextColour);
        mesh.line(c - Vec2(h, -h), c + Vec2(h, -h), scale, kTextColour);
      } else {  // the planned way: two dashes in the follower's colour
        const Colour colour = follower_colour(scene.way_follower, n).with_alpha(230);
        const double h = 0.7 * swatch;
        mesh.line(c - Vec2(h, 0), c - Vec2(0.15 * h, 0), 1.5 * scale, colour);
        mesh.line(c + Vec2(0.15 * h, 0), c + Vec2(h, 0), 1.5 * scale, colour);
      }
      draw_text(mesh, tail[k], q0.x() + 2 * pad + swatch, y + 0.3 * scale, scale, kTextColour);
    }
  }

  // Scale bar, bottom left above the timeline: a bar of bar.metres at the camera's scale, with
  // end ticks and its length written above it, on a light panel.
  if (show_scale_bar) {
    const ScaleBar bar = scale_bar(camera);
    const double label_w = text_width(bar.label, scale);
    const double top = bar.y - 0.5 * bar.thickness - line - 0.5 * pad;
    const double right = std::max(bar.x1, bar.x0 + label_w) + pad;
    mesh.quad(Vec2(bar.x0 - pad, top - 0.5 * pad), Vec2(right, top - 0.5 * pad),
              Vec2(right, bar.y + 0.5 * bar.thickness + 0.5 * pad),
              Vec2(bar.x0 - pad, bar.y + 0.5 * bar.thickness + 0.5 * pad), panel);
    const double h = 0.5 * bar.thickness;
    mesh.quad(Vec2(bar.x0, bar.y - h), Vec2(bar.x1, bar.y - h), Vec2(bar.x1, bar.y + h),
              Vec2(bar.x0, bar.y + h), kScaleBarColour);
    for (const double x : {bar.x0, bar.x1 - scale})  // end ticks, inside the bar's length
      mesh.quad(Vec2(x, bar.y - 3 * h), Vec2(x + scale, bar.y - 3 * h), Vec2(x + scale, bar.y - h),
                Vec2(x, bar.y - h), kScaleBarColour);
    draw_text(mesh, bar.label, bar.x0, top, scale, kTextColour);
  }

  // Bottom timeline: [t0, t0 + duration], ticks at t0 + lT, cursor at the current time.
  if (scene.duration > 0) {
    const double x0 = 4 * pad + text_width("0.00 s", scale);
    const double x1 = width - 4 * pad - text_width("00.00 s", scale);
    const double y = height - 2.2 * line;
    const double bar = 3 * scale;
    auto x_of = [&](double t) {
      return x0 + (x1 - x0) * std::clamp((t - scene.t0) / scene.duration, 0.0, 1.0);
    };
    const Vec2 b0(x0 - pad, y - 1.6 * line), b1(x1 + 6 * pad, height - 0.3 * line);
    mesh.quad(Vec2(pad, b0.y()), Vec2(width - pad, b0.y()), Vec2(width - pad, b1.y()),
              Vec2(pad, b1.y()), panel);
    mesh.quad(Vec2(x0, y - bar), Vec2(x1, y - bar), Vec2(x1, y + bar), Vec2(x0, y + bar),
              Colour{205, 205, 205, 255});
    const double xc = x_of(state.time);
    mesh.quad(Vec2(x0, y - bar), Vec2(xc, y - bar), Vec2(xc, y + bar), Vec2(x0, y + bar),
              Colour{110, 150, 200, 255});
    draw_text(mesh, format("%.2f s", scene.t0), pad + pad, y - 0.4 * line, scale, kTextColour);
    draw_text(mesh, format("%.2f s", scene.t0 + scene.duration), x1 + 2 * pad, y - 0.4 * line,
              scale, kTextColour);
    const Colour passed_colour{30, 120, 50, 255};
    std::vector<double> tick_x;
    for (int l = 1; l <= 3; ++l) {
      const double t = scene.t0 + l * scene.T;
      if (t > scene.t0 + scene.duration + 1e-12) break;
      const double x = x_of(t);
      tick_x.push_back(x);
      const Colour c = state.time >= t ? passed_colour : frame_line;
      mesh.quad(Vec2(x - 0.75 * scale, y - 2.5 * bar), Vec2(x + 0.75 * scale, y - 2.5 * bar),
                Vec2(x + 0.75 * scale, y + 2.5 * bar), Vec2(x - 0.75 * scale, y + 2.5 * bar), c);
    }
    const std::vector<TimelineLabel> labels = timeline_labels(tick_x, scale);
    for (std::size_t k = 0; k < labels.size(); ++k) {
      // A label is green once its tick is passed; the one combined label once t0+T is.
      const bool passed = state.time >= scene.t0 + static_cast<double>(k + 1) * scene.T;
      draw_text(mesh, labels[k].text, labels[k].x, y - 1.45 * line, scale,
                passed ? passed_colour : kTextColour);
    }
    // Cursor: a dark triangle pointing at the bar and a line through it.
    mesh.quad(Vec2(xc - scale, y - 2 * bar), Vec2(xc + scale, y - 2 * bar),
              Vec2(xc + scale, y + 2 * bar), Vec2(xc - scale, y + 2 * bar), kTextColour);
    mesh.triangle(Vec2(xc, y + 2 * bar), Vec2(xc - 3 * bar, y + 4 * bar),
                  Vec2(xc + 3 * bar, y + 4 * bar), kTextColour);
  }
}

}  // namespace ptnsb::render
