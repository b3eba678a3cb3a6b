#pragma once
/// Sweep files: a base scene, axes of `--set` values, repeats over a seed key (docs/sweeps.md).
///
/// Read as strictly as scene files: unknown keys, wrong types and empty axes are errors, and every
/// error is a SceneError "file:line:column: path: message". The runs are the cartesian product of
/// the axes, the first axis slowest, then `repeat` runs per point with the seed key fastest.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "ptnsb/scene/scene.hpp"

namespace ptnsb {

/// The most runs one sweep may have: each run is a process and a directory.
inline constexpr long kMaxSweepRuns = 1000000;

/// Where a value was written in the sweep file (1-based; 0 when unknown).
struct SweepLocation {
  int line = 0, column = 0;
};

/// One axis: a `--set` key and the values it takes, as the text `--set key=value` gets.
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
  bool log = false;                      ///< spaced logarithmically (plots use a log scale)
  std::vector<SweepLocation> locations;  ///< one per value (all the axis's own for ranges)
};

struct SweepSpec {
  std::string source;  ///< the sweep file, as given
  std::string name;
  /// The base scene: a path (made absolute, relative to the sweep file) or a built-in name.
  std::string scene;
  SweepLocation scene_location;
  std::vector<Override> fixed;  ///< `set:`, applied to every run before the axes
  std::vector<SweepLocation> fixed_locations;
  std::vector<SweepAxis> axes;
  long repeat = 1;
  std::string seed_key;  ///< set to first_seed + r for repeat r; empty when repeat is 1
  long first_seed = 1;
  SweepLocation seed_location;
  bool keep_trajectory = false, keep_figures = false, keep_video = false;
  /// `options:`, more flags of every `ptnsb run`: --fail-on-contact, --strict, --every=K,
  /// --threads=N (the outputs are chosen by `keep:`, the directory by the sweep).
  std::vector<std::string> run_options;

  /// Product of the axes' sizes times `repeat`.
  long run_count() const;
  /// The value of each axis (and of the seed key last, when repeating) for run `index`.
  std::vector<std::string> run_values(long index) const;
  /// The column names matching run_values: the axes' keys, then the seed key.
  std::vector<std::string> columns() const;
  /// Every override of run `index`: `set:`, then the axes, then the seed.
  std::vector<Override> run_overrides(long index) const;
};

/// Parses a sweep file's text; `source` names it in errors, and relative scene paths are resolved
/// against `base_dir`.
SweepSpec parse_sweep_text(std::string_view yaml, const std::string& source,
                           const std::filesystem::path& base_dir);
/// Reads and parses a sweep file.
SweepSpec load_sweep_file(const std::filesystem::path& path);

/// Loads the base scene with `set:` and each axis value on its own (and the first seed), so that a
/// wrong key or value fails before any run starts, pointing at the value in the sweep file.
/// Throws SceneError.
void validate_sweep(const SweepSpec& spec);

}  // namespace ptnsb
