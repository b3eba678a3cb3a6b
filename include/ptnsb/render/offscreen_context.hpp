#pragma once
/// An OSMesa (Mesa llvmpipe, CPU only) OpenGL context rendering into memory: no X, no GPU.
#include <cstdint>
#include <memory>
#include <string>

#include "ptnsb/render/frame_geometry.hpp"

namespace ptnsb::render {

/// Owns an OSMesa context, its RGBA colour buffer, and one shader program that draws a Mesh.
/// Asks for an OpenGL 3.3 core context and falls back to a legacy (2.1, GLSL 1.20) context.
/// With msaa_samples > 0 it draws into a multisampled framebuffer and resolves into the colour
/// buffer; if that is refused it draws without multisampling.
///
/// Thread affinity: an OpenGL context is current in one thread. Construct, draw and destroy it
/// on the same thread (AsyncFrameWriter's worker does all three).
class OffscreenContext {
 public:
  /// Throws RenderError if no context can be created.
  OffscreenContext(int width, int height, int msaa_samples);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  /// Clears to `background`, draws `mesh` (pixel coordinates, see Camera) with alpha blending
  /// and waits for the result. Afterwards pixels() holds the image.
  void draw(const Mesh& mesh, Colour background);
  /// width * height RGBA pixels, row 0 = top row of the image (PNG order), 4 bytes per pixel.
  const std::uint8_t* pixels() const;
  int width() const;
  int height() const;
  /// Multisample count in use (0: none).
  int samples() const;
  /// E.g. "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits), 4x MSAA".
  const std::string& description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptnsb::render
