#pragma once
/// The Models of a batch's worlds (ptnsb/runner/batch.hpp): one scene, each world with overrides
/// and a seed of its own, compiled by the loader exactly as `ptnsb run --set` compiles a run's.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "ptnsb/model/model.hpp"
#include "ptnsb/scene/scene.hpp"

namespace ptnsb {

/// A batch's scene and what each of its worlds changes in it.
///
/// A world's seed s stands for the overrides `generate.seed=s`, `network.seed=s`, `sensing.seed=s`
/// and `actuation.seed=s`, each for the sections of these four the scene has (in its text or
/// through an override of a key in it): every random number of a run (the procedural scene's
/// starts, shuffles and radii; the links' losses and delays; the sensed positions' noise; the
/// bodies' velocity errors) then comes from s, each on a stream of its own
/// (base/counter_random.hpp), and a section the scene lacks is not added. They are applied after
/// the world's own overrides, so a seed wins over an override of one of those keys. A scene
/// without any of the four sections is deterministic: its seed changes nothing.
struct WorldsDef {
  /// A scene file or shipped name, as load_scene() takes it; when `text` is given, the name that
  /// text is known by in errors (load_scene_text()'s `source`).
  std::string source;
  /// YAML text of the scene (a scene made in code); empty: `source` names a file or shipped scene.
  std::string text;
  /// Applied to every world, before the world's own (the overrides the scene was loaded with).
  std::vector<Override> overrides;
  /// Number of worlds, >= 1.
  int worlds = 1;
  /// Each world's overrides after `overrides`: empty (none), or one list per world.
  std::vector<std::vector<Override>> world_overrides;
  /// Each world's seed (see above): empty (the scene's own seeds, in every world), or one per
  /// world.
  std::vector<std::uint64_t> seeds;
};

/// The seed keys `seed` sets in a world of `def` (above): `generate.seed=seed`, ... for the
/// sections the scene (its YAML text) or one of `overrides` has. Throws SceneError as the loader
/// does for a scene that cannot be found or parsed.
std::vector<Override> seed_overrides(const WorldsDef& def, std::span<const Override> overrides,
                                     std::uint64_t seed);

/// One Model per world, in world order; worlds whose overrides (with their seeds) are the same
/// share one Model (a Model is immutable). Every world has the scene's follower count. Throws
/// std::invalid_argument for worlds < 1 or a world_overrides or seeds list of another length
/// than `worlds`; SceneError for a world's overrides that do not compile, with the loader's path
/// of the key and file "world K: " + the loader's file (`world 3: --set gama=x`), and for a world
/// with another follower count than world 0's (path `followers`).
std::vector<std::shared_ptr<const Model>> compile_worlds(const WorldsDef& def);

}  // namespace ptnsb
