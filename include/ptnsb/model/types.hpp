#pragma once
/// Basic types shared by every part of ptnsb above the geometry layer.
#include "ptnsb/geometry/vec2.hpp"

namespace ptnsb {

/// Box2D 2.4's b2_maxTranslation: the largest move of a body in one step, in metres; Box2D clips
/// larger moves silently. Stated here so the checks need not depend on Box2D; the plant
/// static_asserts that it matches.
inline constexpr double kMaxTranslationPerStep = 2.0;

/// Box2D 2.4's b2_maxRotation: the largest turn of a body in one step, in radians (a quarter
/// turn); Box2D clips a larger one silently (the plant static_asserts that it matches).
inline constexpr double kMaxRotationPerStep = 0.5 * 3.14159265359;

/// Box2D 2.4's b2_polygonRadius: the skin around polygon and edge shapes, in metres. A circle
/// touches a polygon or a segment obstacle when its surface comes within this of the obstacle's,
/// so the controller and the safety layer keep it as part of the distance (the plant
/// static_asserts that it matches).
inline constexpr double kPolygonSkin = 0.01;

/// Index of the leader where a follower index is expected (edges, contacts): followers are 0..N-1.
inline constexpr int kLeader = -1;

}  // namespace ptnsb
