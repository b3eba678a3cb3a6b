#include "render_loader.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <system_error>

#include "ptnsb/render/render_error.hpp"

namespace fs = std::filesystem;

// The install's module directory relative to its program directory ("../lib/ptnsb"), from
// render/CMakeLists.txt.
#ifndef PTNSB_RENDER_MODULE_FROM_BINDIR
#define PTNSB_RENDER_MODULE_FROM_BINDIR "../lib/ptnsb"
#endif

namespace ptnsb::render {
namespace {

// The directory of the object (program or shared library) this code was linked into.
fs::path directory_of_this_object() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&render_module_candidates), &info) == 0 ||
      info.dli_fname == nullptr || info.dli_fname[0] != '/') {
    return {};
  }
  std::error_code ec;
  const fs::path object = fs::canonical(info.dli_fname, ec);
  return ec ? fs::path() : object.parent_path();
}

struct LoadResult {
  const RenderModuleV1* table = nullptr;
  std::string error;
};

LoadResult load() {
  LoadResult result;
  std::string tried;
  for (const fs::path& candidate : render_module_candidates()) {
    std::error_code ec;
    if (!fs::exists(candidate, ec)) {
      tried += "; " + candidate.string() + ": not found";
      continue;
    }
    const std::string where = "render: the render module " + candidate.string();
    // RTLD_LOCAL: nothing of the module's (its own copies of the ptnsb libraries, OSMesa) is
    // visible to the program or to later libraries.
    void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      result.error = where + " cannot be loaded: " + dlerror();
      return result;
    }
    auto* entry = reinterpret_cast<RenderModuleEntry>(dlsym(handle, kRenderModuleEntry));
    if (entry == nullptr) {
      result.error = where + " is not a ptnsb render module: " + dlerror();
      return result;
    }
    const RenderModuleV1* table = entry();
    if (table == nullptr || table->abi_version != kRenderModuleAbiVersion ||
        table->size < sizeof(RenderModuleV1)) {
      result.error = where + " has interface version " +
                     (table != nullptr ? std::to_string(table->abi_version) : "(none)") +
                     ", this program needs version " + std::to_string(kRenderModuleAbiVersion) +
                     ": rebuild or reinstall ptnsb so that both come from one build";
      return result;
    }
    const std::string program_build = render_module_build();
    if (table->build == nullptr || program_build != table->build) {
      result.error = where + " is of another build: it is '" +
                     (table->build != nullptr ? table->build : "") + "', this program '" +
                     program_build +
                     "': rebuild or reinstall ptnsb so that both come from one build";
      return result;
    }
    result.table = table;
    return result;
  }
  result.error = std::string("render: cannot find the render module ") + kRenderModuleFile +
                 ", which draws the video and frames (searched" + tried.substr(1) +
                 "); build the target ptnsb_render_module, or reinstall ptnsb";
  return result;
}

}  // namespace

std::vector<fs::path> render_module_candidates() {
  std::vector<fs::path> directories;
  const auto add = [&](const fs::path& directory) {
    if (directory.empty()) return;
    for (const fs::path& d : {directory, directory / PTNSB_RENDER_MODULE_FROM_BINDIR}) {
      const fs::path normal = d.lexically_normal();
      if (std::find(directories.begin(), directories.end(), normal) == directories.end()) {
        directories.push_back(normal);
      }
    }
  };
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) add(program.parent_path());
  add(directory_of_this_object());
  std::vector<fs::path> candidates;
  for (const fs::path& d : directories) candidates.push_back(d / kRenderModuleFile);
  return candidates;
}

const RenderModuleV1& load_render_module() {
  static const LoadResult loaded = load();
  if (loaded.table == nullptr) throw RenderError(loaded.error);
  return *loaded.table;
}

ModuleFrameRecorder::ModuleFrameRecorder(const Model& model, const RenderOptions& options)
    : module_(&load_render_module()) {
  std::string error;
  recorder_ = module_->create_frame_recorder(model, options, &error);
  if (recorder_ == nullptr) throw RenderError(error);
}

ModuleFrameRecorder::~ModuleFrameRecorder() {
  module_->destroy_frame_recorder(recorder_);
}

std::string ModuleFrameRecorder::on_step(const Snapshot& snapshot) {
  return recorder_->on_step(snapshot);
}

void ModuleFrameRecorder::on_end(const Snapshot& final_snapshot, const RunEnd& end) {
  recorder_->on_end(final_snapshot, end);
}

std::string ModuleFrameRecorder::finish() {
  std::string error;
  module_->finish_frame_recorder(recorder_, &error);
  return error;
}

std::string ModuleFrameRecorder::error() const {
  std::string error;
  module_->frame_recorder_error(recorder_, &error);
  return error;
}

}  // namespace ptnsb::render
