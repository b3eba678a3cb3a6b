#pragma once
/// Scene files: YAML that compiles into an immutable Model (MuJoCo's mjModel from MJCF).
///
/// Every error names the file, the line and column, and the key path of the element at fault
/// (`followers[2].offset`), and says what was expected. The format is described in docs/scenes.md.
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ptnsb/model/model.hpp"

namespace ptnsb {

/// A scene that cannot be compiled. what() is "file:line:column: path: message".
class SceneError : public std::runtime_error {
 public:
  /// What was wrong: a value, or a key (unknown or misspelt, required and missing, or an index
  /// beyond a sequence). Python raises the second as ptnsb.SceneKeyError, a KeyError.
  enum class Kind { value, key };
  SceneError(std::string file, int line, int column, std::string path, std::string message,
             Kind kind = Kind::value);
  const std::string& file() const { return file_; }
  int line() const { return line_; }      ///< 1-based; 0 if unknown (e.g. a --set override)
  int column() const { return column_; }  ///< 1-based; 0 if unknown
  const std::string& path() const { return path_; }
  const std::string& message() const { return message_; }
  Kind kind() const { return kind_; }

 private:
  std::string file_, path_, message_;
  int line_, column_;
  Kind kind_;
};

/// A `--set key=value` override, applied to the YAML tree before it is compiled, so it is checked
/// exactly like the file. `key` is a dotted path (`parameters.gamma`, `time.dt`), a top-level key
/// (`disturbance`, `graph`), or a bare name of `parameters` or `time` (`gamma`, `dt`). A sequence
/// in the scene is indexed from 0, `followers[2].radius`, or all at once, `followers[*].radius`
/// (also `followers[0].offset[1]`, `obstacles[*].radius`, `graph.edges[0].weight`); an index names
/// an item the scene has. A mapping value given where the scene has a mapping merges into it key
/// by key (`parameters={gamma: 7}` sets gamma and keeps every other parameter); any other value
/// replaces what was there.
struct Override {
  std::string key;
  std::string value;
};
/// Parses "key=value"; throws SceneError (file "--set") if there is no '='.
Override parse_override(std::string_view text);
/// The dotted path an override's key names, bare names completed as the loader completes them:
/// `gamma` is `parameters.gamma`, `dt` is `time.dt`, `parameters.gamma` and `followers[2].radius`
/// stay. Two overrides set the same value exactly when their canonical keys are equal. Throws
/// SceneError for an empty key component or a malformed index.
std::string canonical_override_key(const Override& o);

/// The largest scene text the loader reads, 16 MiB: yaml-cpp's tree takes about 110 bytes of
/// memory per byte of text (1.8 GB at this size), and a swarm needs no long file (`generate:`).
inline constexpr std::size_t kMaxSceneBytes = std::size_t{16} << 20;

/// Compiles a scene from YAML text; `source` names it in errors.
Model load_scene_text(std::string_view yaml, const std::string& source,
                      std::span<const Override> overrides = {});
/// Reads and compiles a scene file.
Model load_scene_file(const std::filesystem::path& path, std::span<const Override> overrides = {});

/// The shipped scenes, every scenes/*.yaml and scenes/liveness/*.yaml of the source tree compiled
/// into the library by the file's stem (so a name works the same in the build tree, an install
/// and the Python module): name -> YAML text, sorted by name. `cmake --install` also copies the
/// files to share/ptnsb/scenes (and its liveness/).
struct EmbeddedScene {
  std::string_view name;
  std::string_view yaml;
  std::string_view file;  ///< the file it was made from, under scenes/: "liveness/u-trap.yaml"
};
std::span<const EmbeddedScene> embedded_scenes();
/// The data files shipped beside the scenes (every scenes/*.csv, compiled in as the scenes are):
/// what a shipped scene's `leader.path.file` names. Sorted by name.
struct EmbeddedSceneFile {
  std::string_view name;  ///< the file name, e.g. "leader-from-data.csv"
  std::string_view text;
};
std::span<const EmbeddedSceneFile> embedded_scene_files();
/// The shipped scene called `name`, with or without ".yaml"; nullptr if there is none.
const EmbeddedScene* find_embedded_scene(std::string_view name);
/// Why `name` is no shipped scene: "not a shipped scene; did you mean 'doorway'? (shipped:
/// corridor, ...; `ptnsb scene --list` describes them)". A path whose file's stem is a shipped
/// scene's name (`scenes/doorway.yaml` run from another directory) suggests that name.
std::string unknown_scene_message(std::string_view name);
/// The scene `ptnsb run` uses when none is given.
inline constexpr std::string_view kDefaultScene = "paper-corrected";

/// Resolves a user's SCENE argument, in this order: a file, if `name_or_path` exists (and is
/// not a directory with a shipped scene's name, such as a run folder `doorway`); else a shipped
/// scene of that name (with or without ".yaml"); else SceneError (Kind::key) with
/// unknown_scene_message.
Model load_scene(const std::string& name_or_path, std::span<const Override> overrides = {});

/// The scene `name_or_path` names (as load_scene resolves it) with `overrides` applied, as YAML
/// text that load_scene_text compiles to the same Model: the file's tree after the --set
/// overrides, re-emitted (comments dropped; `header` is put first, each line as a `# ` comment).
/// A scene without `name` gets the name it had (its source), so a rerun keeps it. Meant for a
/// scene that load_scene compiled with the same overrides (it is not compiled again); throws
/// SceneError if the scene cannot be found or parsed or an override cannot be applied.
std::string effective_scene_yaml(const std::string& name_or_path,
                                 std::span<const Override> overrides, std::string_view header = {});

/// Writes effective_scene_yaml(...) to `path` atomically (base/atomic_file.hpp): the scene.yaml of
/// a run folder, from which `ptnsb run DIR/scene.yaml` reproduces the run. A scene whose leader
/// replays a recorded path (leader.path) gets a copy of its file beside `path`, as
/// `leader-path.csv` (written atomically too), and scene.yaml names that copy, so that the folder
/// reruns on its own. Throws SceneError or std::runtime_error (I/O).
void write_effective_scene(const std::filesystem::path& path, const std::string& name_or_path,
                           std::span<const Override> overrides, std::string_view header = {});

/// The `description` of a scene's YAML text, "" when it has none (or the text is not a mapping).
std::string scene_description(std::string_view yaml);

}  // namespace ptnsb
