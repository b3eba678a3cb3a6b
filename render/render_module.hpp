#pragma once
/// The render module's interface: what the program and the module `ptnsb_render.so` share.
///
/// Everything that needs OpenGL (OSMesa, and through it LLVM: about 60 ms and 50 MB to load) lives
/// in the module, which the program loads with dlopen the first time a frame is asked for
/// (render_loader.hpp), so that a headless run, `check` and `--version` never load it. The module
/// exports one C function, kRenderModuleEntry, returning a RenderModuleV1: a version, the build it
/// belongs to, and function pointers. The types crossing it (Model, Snapshot, RenderOptions,
/// std::string) are C++ types, so the module must come from the same build as the program:
/// `build` carries the version, the git commit and the sizes of those types, and the loader
/// refuses a module whose `build` differs from its own.
#include <cstdint>
#include <string>

#include "ptnsb/base/version.hpp"
#include "ptnsb/model/model.hpp"
#include "ptnsb/render/render_options.hpp"
#include "ptnsb/sim/monitor.hpp"

namespace ptnsb::render {

/// Raised when RenderModuleV1 changes incompatibly (a field removed, reordered or retyped).
inline constexpr std::uint32_t kRenderModuleAbiVersion = 1;

/// The module's file name, in the program's directory (build tree) or in
/// <prefix>/<libdir>/ptnsb/ (installed).
inline constexpr const char* kRenderModuleFile = "ptnsb_render.so";

/// The name of the module's one exported function, of type RenderModuleEntry.
inline constexpr const char* kRenderModuleEntry = "ptnsb_render_module_v1";

/// The module's table. No function throws: each reports failure through its `error` argument.
struct RenderModuleV1 {
  std::uint32_t abi_version = kRenderModuleAbiVersion;
  std::uint32_t size = sizeof(RenderModuleV1);  ///< of the module's struct: fields are only added
  const char* build = nullptr;                  ///< render_module_build() of the module

  /// A new render::FrameRecorder for `model` (its constructor's checks and start: the OpenGL
  /// context, ffmpeg), or nullptr with *error set. Free it with destroy_frame_recorder.
  Monitor* (*create_frame_recorder)(const Model& model, const RenderOptions& options,
                                    std::string* error) noexcept = nullptr;
  void (*destroy_frame_recorder)(Monitor* recorder) noexcept = nullptr;
  /// The recorder's first error ("" if none; final after finish), into *error.
  void (*frame_recorder_error)(const Monitor* recorder, std::string* error) noexcept = nullptr;
  /// FrameRecorder::finish(): waits for the queued frames and the video; its error into *error.
  void (*finish_frame_recorder)(Monitor* recorder, std::string* error) noexcept = nullptr;
};

/// The type of the exported kRenderModuleEntry function.
using RenderModuleEntry = const RenderModuleV1* (*)();

/// What identifies a build for the module's check: "ptnsb 0.1.0 (commit ...) abi 1 layout
/// <sizes of the types that cross the interface>". The program and the module each compute it
/// from their own copy of this header and of ptnsb_base.
inline std::string render_module_build() {
  return version_line() + " abi " + std::to_string(kRenderModuleAbiVersion) + " layout " +
         std::to_string(sizeof(Model)) + "." + std::to_string(sizeof(State)) + "." +
         std::to_string(sizeof(Snapshot)) + "." + std::to_string(sizeof(RenderOptions)) + "." +
         std::to_string(sizeof(RenderModuleV1));
}

}  // namespace ptnsb::render
