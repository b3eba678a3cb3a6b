#pragma once
/// Colours of the renderer: one per follower (a colour map by index beyond 20) and the fixed
/// scene colours.
#include <array>
#include <cstdint>

namespace ptnsb::render {

/// An 8-bit RGBA colour (straight, not premultiplied alpha).
struct Colour {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  constexpr Colour with_alpha(std::uint8_t alpha) const { return {r, g, b, alpha}; }
  constexpr bool operator==(const Colour&) const = default;
};

/// Twenty well-separated colours: the first ten are Tableau 10 (the red slot moved last so that
/// red stays the contact colour for small N), the next ten dark and saturated hues that differ
/// from those (navy, maroon, teal, lime, magenta, gold, indigo, salmon, dark green, lavender).
/// Followers 1..20 of a scene of at most 20 followers each get their own (tested: no two closer
/// than a CIE76 distance of 20).
inline constexpr std::array<Colour, 20> kFollowerPalette{{
    {31, 119, 180, 255},   // blue
    {255, 127, 14, 255},   // orange
    {44, 160, 44, 255},    // green
    {148, 103, 189, 255},  // purple
    {140, 86, 75, 255},    // brown
    {227, 119, 194, 255},  // pink
    {127, 127, 127, 255},  // grey
    {188, 189, 34, 255},   // olive
    {23, 190, 207, 255},   // cyan
    {214, 39, 40, 255},    // red
    {0, 0, 117, 255},      // navy
    {128, 0, 0, 255},      // maroon
    {70, 153, 144, 255},   // teal
    {150, 230, 40, 255},   // lime
    {240, 50, 230, 255},   // magenta
    {255, 205, 0, 255},    // gold
    {90, 60, 160, 255},    // indigo
    {250, 150, 130, 255},  // salmon
    {0, 100, 0, 255},      // dark green
    {195, 160, 255, 255},  // lavender
}};

/// Anchors of the colour map used beyond kFollowerPalette's size (a turbo-like rainbow, dark blue
/// to dark red, without the pale ends that vanish on the light background).
inline constexpr std::array<Colour, 7> kFollowerColourMap{{
    {48, 18, 59, 255},
    {65, 125, 240, 255},
    {25, 200, 170, 255},
    {130, 210, 40, 255},
    {240, 170, 40, 255},
    {225, 70, 10, 255},
    {122, 4, 3, 255},
}};

/// The colour map at x in [0, 1], linear between its anchors.
inline constexpr Colour colour_map(double x) {
  const double clamped = x < 0 ? 0 : (x > 1 ? 1 : x);
  const double at = clamped * static_cast<double>(kFollowerColourMap.size() - 1);
  const auto k = static_cast<std::size_t>(at);
  if (k + 1 >= kFollowerColourMap.size()) return kFollowerColourMap.back();
  const double f = at - static_cast<double>(k);
  const Colour a = kFollowerColourMap[k], b = kFollowerColourMap[k + 1];
  auto mix = [f](std::uint8_t u, std::uint8_t v) {
    return static_cast<std::uint8_t>(u + (v - u) * f + 0.5);
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), 255};
}

/// Whether a scene of `follower_count` followers colours them from the palette (one colour each)
/// or by index on the colour map.
inline constexpr bool uses_palette(int follower_count) {
  return follower_count <= static_cast<int>(kFollowerPalette.size());
}

/// The colour of follower `follower` (0-based) in a scene of `follower_count` followers: its own
/// palette colour for up to 20 followers, else the colour map at follower / (count - 1), so that
/// colour follows the index and the legend can show it as one bar. A count of 0 (unknown) uses
/// the palette, cycling.
inline constexpr Colour follower_colour(int follower, int follower_count = 0) {
  if (uses_palette(follower_count))
    return kFollowerPalette[static_cast<std::size_t>(follower) % kFollowerPalette.size()];
  return colour_map(static_cast<double>(follower) / static_cast<double>(follower_count - 1));
}

inline constexpr Colour kBackground{250, 250, 247, 255};
inline constexpr Colour kLeaderColour{20, 20, 20, 255};
inline constexpr Colour kEdgeColour{90, 90, 110, 110};
inline constexpr Colour kContactColour{230, 0, 0, 255};
/// The nose of a robot that turns (its heading, from the disc's centre to the rim) and the ring of
/// the dot at its controlled point: near-black, partly transparent, so that it reads on every
/// follower colour without hiding it.
inline constexpr Colour kNoseColour{15, 15, 20, 170};
inline constexpr Colour kTextColour{25, 25, 25, 255};
/// Static obstacles: a dark slate, distinct from every follower colour and from the leader.
inline constexpr Colour kObstacleColour{72, 84, 104, 255};
/// The scale bar and the axes' ticks and labels.
inline constexpr Colour kScaleBarColour{40, 40, 40, 255};
inline constexpr Colour kAxisColour{215, 215, 210, 255};

}  // namespace ptnsb::render
