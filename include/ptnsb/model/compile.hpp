#pragma once
/// The one way to a valid Model, as MuJoCo compiles an mjModel: the scene loader and the Box2D
/// plug-in both describe a run as a ModelDef and call compile(), so every Model that reaches the
/// controller, the checks or a plant has passed the same checks.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ptnsb/model/model.hpp"
#include "ptnsb/model/model_error.hpp"

namespace ptnsb {

/// A run as described, before any check. Fields as in Model; formulas left null mean "0", and
/// followers left unnamed are named by their 1-based position, as in a scene.
struct ModelDef {
  std::string name = "model";
  std::string source = "<ModelDef>";
  Parameters params;
  std::vector<Follower> followers;
  std::vector<Edge> edges;
  Vec2 leader_start{0, 0};
  VectorExpression leader_input;  ///< u_L(t); null components mean 0
  VectorExpression disturbance;   ///< scene-wide w_i(t); null components mean 0
  /// A recorded leader path (p_L(t0) is then its position at t0, whatever leader_start says).
  std::shared_ptr<const RecordedPath> leader_path;
  /// Every follower's delta_i(t) as a schedule of shapes; then no follower has offset formulas,
  /// and compile() sets each follower's offset to delta_i(t0).
  OffsetSchedule offset_schedule;
  double dt = 1e-3;
  double duration = 0;
  /// Static obstacles; compile() checks them and turns clockwise polygons counter-clockwise.
  std::vector<Obstacle> obstacles;
  /// The `network:` section, if the scene has one (docs/imperfect-information.md).
  std::optional<NetworkDef> network;
  /// `sensing:` (docs/imperfect-information.md); default: (7) reads the true position.
  Sensing sensing;
  /// `actuation:` (docs/imperfect-information.md); default: every command carried out exactly.
  Actuation actuation;
};

/// The most static obstacles a model may have, explicit and generated together. Measured with
/// `ptnsb run` of 2 followers among generated pillars for 2 steps (docs/bounds.md): 1e4 obstacles
/// take 0.36 s and 67 MB, 1e5 take 3.1 s and 133 MB, 1e6 took 173 s and 571 MB (the check alone
/// 15 s): about 520 to 730 bytes per obstacle, and the time grows faster than the count.
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
inline constexpr std::size_t kMaxObstacles = 500;  // no fuzz input needs seconds to load
#else
inline constexpr std::size_t kMaxObstacles = 100000;
#endif

/// Checks `def` and builds the Model; throws ModelError naming the first element at fault.
Model compile(ModelDef def);

/// Throws ModelError (`followers[i].name`) at the first name that an earlier follower has: the
/// part of validate() a scene loader needs before it resolves names in the graph.
void check_unique_names(const std::vector<Follower>& followers);

/// The checks compile() makes, for a Model built another way (public entry points call it):
/// at least one follower; unique names; radii, coordinates, dt, duration and every parameter
/// within their bounds (parameter_table()); `sensing:` (check_sensing()); at most 1e9 steps; a
/// graph of N followers; formulas present; no two followers starting with overlapping bodies;
/// obstacles finite, non-degenerate, convex polygons counter-clockwise, the obstacle index built
/// for them, and no follower starting inside or touching an obstacle (`obstacles[k]`,
/// `followers[i].start`). Throws ModelError.
void validate(const Model& model);

/// The checks validate() makes of one obstacle, `path` naming it in errors (`obstacles[3]`, or
/// `obstacle_geometry[3]` of a summary.json read back): finite numbers; a circle's radius > 0; a
/// segment of 2 distinct points; a polygon of at least 3 points, convex, with a non-zero area,
/// counter-clockwise. Throws ModelError (`PATH.points: expected at least 3 points, got 0`).
void check_obstacle(const Obstacle& obstacle, const std::string& path);

/// The `network:` section resolved on `model`'s graph and dt: every link's delay in steps and
/// loss, the broadcast period. Throws ModelError (`network.loss`, `network.edges[k]`, ...) for a
/// value out of its bounds or an override of an edge the graph does not have.
NetworkModel compile_network(const NetworkDef& def, const Model& model);

/// The side of the obstacle index's cells compile() uses: the larger of R and a follower's reach.
double obstacle_cell_size(const Model& model);

}  // namespace ptnsb
