#pragma once
/// The one exception type of the renderer and figure writer.
#include <stdexcept>
#include <string>

namespace ptnsb::render {

/// Thrown for invalid options, a missing program (ffmpeg, gnuplot), an OpenGL context that cannot
/// be created, or an output file that cannot be written. The message names the cause and, where
/// it helps, what was expected; it starts with "render:" or "figures:".
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ptnsb::render
