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

void build_overlay(const FrameScene& scene, const FrameState& state, int width, int height,
                   Mesh& mesh) {
  const double scale = std::max(1.0, std::round(height / 360.0));
  const double line = 12 * scale;  // stb_easy_font's line height is 12 font pixels
  const double pad = 8 * scale;
  const Colour panel{255, 255, 255, 215};
  const Colour frame_line{60, 60, 60, 160};

  // Top-left panel: title, time, error, contacts.
  std::vector<std::string> lines;
  if (!scene.title.empty()) lines.push_back(scene.title);
  lines.push_back(format("t = %.3f s", state.time));
  lines.push_back(format("max |p_i - p_L - delta_i| = %.4f m", state.max_formation_error));
  lines.push_back("contacts: " + std::to_string(state.contact_count));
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

  // Top-right legend: one swatch per follower (first 12), then the leader and the targets.
  {
    const int shown = std::min(scene.follower_count(), 12);
    std::vector<std::string> labels;
    for (int i = 0; i < shown; ++i)
      labels.push_back("follower " + scene.names[static_cast<std::size_t>(i)]);
    if (scene.follower_count() > shown)
      labels.push_back(format("+%.0f more", scene.follower_count() - shown));
    labels.push_back("leader");
    labels.push_back("target p_L + delta_i");
    double w = 0;
    for (const auto& l : labels) w = std::max(w, text_width(l, scale));
    const double swatch = 8 * scale;
    const double box_w = w + swatch + 4 * pad;
    const Vec2 q0(width - pad - box_w, pad);
    const Vec2 q1(width - pad, pad + static_cast<double>(labels.size()) * line + pad);
    mesh.quad(q0, Vec2(q1.x(), q0.y()), q1, Vec2(q0.x(), q1.y()), panel);
    for (std::size_t k = 0; k < labels.size(); ++k) {
      const double y = q0.y() + 0.6 * pad + static_cast<double>(k) * line;
      const Vec2 c(q0.x() + pad + 0.5 * swatch, y + 0.45 * line);
      if (k < static_cast<std::size_t>(shown)) {
        mesh.disc(c, 0.5 * swatch, follower_colour(static_cast<int>(k)));
      } else if (labels[k] == "leader") {
        const double h = 0.6 * swatch;
        mesh.quad(c + Vec2(0, -h), c + Vec2(h, 0), c + Vec2(0, h), c + Vec2(-h, 0), kLeaderColour);
      } else if (k + 1 == labels.size()) {
        const double h = 0.45 * swatch;
        mesh.line(c - Vec2(h, h), c + Vec2(h, h), scale, kTextColour);
        mesh.line(c - Vec2(h, -h), c + Vec2(h, -h), scale, kTextColour);
      }
      draw_text(mesh, labels[k], q0.x() + 2 * pad + swatch, y + 0.3 * scale, scale, kTextColour);
    }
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
