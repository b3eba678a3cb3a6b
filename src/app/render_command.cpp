// `ptnsb render DIR`: the video, frames, figures and viewer of an existing run folder.
#include <cstdio>

#include "commands.hpp"
#include "workflow/render_folder.hpp"

namespace ptnsb::app {

int render(const RenderCommand& c) {
  workflow::RenderFolderDef def;
  def.dir = c.dir;
  def.render = c.render;
  def.video = c.video;
  def.frames = c.frames;
  def.figures = c.figures;
  def.viewer = c.viewer;
  if (!c.video && !c.frames && !c.figures && !c.viewer) def.viewer = true;  // the default
  try {
    const std::vector<std::string> written = workflow::render_run_folder(def);
    std::string list;
    for (const std::string& name : written) list += (list.empty() ? "" : ", ") + name;
    if (!c.quiet) std::fprintf(stderr, "ptnsb: wrote in %s: %s\n", c.dir.c_str(), list.c_str());
    return 0;
  } catch (const workflow::RenderFolderError& e) {
    std::fprintf(stderr, "ptnsb: %s\n", e.what());
    return e.bad_input ? 2 : 1;
  }
}

}  // namespace ptnsb::app
