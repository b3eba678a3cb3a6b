#pragma once
/// Colours of the renderer: one per follower (cycling for large N) and the fixed scene colours.
#include <array>
#include <cstdint>

namespace ptnsb::render {

/// An 8-bit RGBA colour (straight, not premultiplied alpha).
struct Colour {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  constexpr Colour with_alpha(std::uint8_t alpha) const { return {r, g, b, alpha}; }
  constexpr bool operator==(const Colour&) const = default;
};

/// Ten well-separated colours (Tableau 10 order, the red slot moved last so that red stays the
/// contact colour for small N). Follower i gets follower_colour(i).
inline constexpr std::array<Colour, 10> kFollowerPalette{{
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
}};

inline constexpr Colour follower_colour(int follower) {
  return kFollowerPalette[static_cast<std::size_t>(follower) % kFollowerPalette.size()];
}

inline constexpr Colour kBackground{250, 250, 247, 255};
inline constexpr Colour kLeaderColour{20, 20, 20, 255};
inline constexpr Colour kEdgeColour{90, 90, 110, 110};
inline constexpr Colour kContactColour{230, 0, 0, 255};
inline constexpr Colour kTextColour{25, 25, 25, 255};
/// Static obstacles: a dark slate, distinct from every follower colour and from the leader.
inline constexpr Colour kObstacleColour{72, 84, 104, 255};

}  // namespace ptnsb::render
