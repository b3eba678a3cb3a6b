#include "ptnsb/render/offscreen_context.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "ptnsb/render/render_error.hpp"

namespace ptnsb::render {
namespace {

// libOSMesa exports the OpenGL entry points itself, so the GL 2-3 functions are called directly.

constexpr const char* kCoreVertexShader = R"(#version 330 core
layout(location = 0) in vec2 position;
layout(location = 1) in vec4 colour;
uniform vec2 viewport;
out vec4 v_colour;
void main() {
  v_colour = colour;
  // Pixel row 0 (top of the image) goes to NDC y = -1, the first row of OSMesa's buffer, so
  // the buffer is already in PNG order (top row first).
  gl_Position = vec4(position / viewport * 2.0 - 1.0, 0.0, 1.0);
}
)";
constexpr const char* kCoreFragmentShader = R"(#version 330 core
in vec4 v_colour;
out vec4 fragment;
void main() { fragment = v_colour; }
)";
constexpr const char* kLegacyVertexShader = R"(#version 120
attribute vec2 position;
attribute vec4 colour;
uniform vec2 viewport;
varying vec4 v_colour;
void main() {
  v_colour = colour;
  gl_Position = vec4(position / viewport * 2.0 - 1.0, 0.0, 1.0);
}
)";
constexpr const char* kLegacyFragmentShader = R"(#version 120
varying vec4 v_colour;
void main() { gl_FragColor = v_colour; }
)";

GLuint compile(GLenum kind, const char* source) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw RenderError(std::string("render: OpenGL shader does not compile: ") + log);
  }
  return shader;
}

}  // namespace

struct OffscreenContext::Impl {
  int width = 0, height = 0;
  std::vector<std::uint8_t> buffer;
  OSMesaContext context = nullptr;
  bool core = false;
  GLuint program = 0, vertex_array = 0, vertex_buffer = 0;
  GLuint framebuffer = 0, colour_buffer = 0;  // multisampled target, 0 if none
  GLint viewport_location = -1;
  int samples = 0;
  std::string description;

  ~Impl() {
    if (context) {
      if (program) glDeleteProgram(program);
      if (vertex_buffer) glDeleteBuffers(1, &vertex_buffer);
      if (vertex_array) glDeleteVertexArrays(1, &vertex_array);
      if (colour_buffer) glDeleteRenderbuffers(1, &colour_buffer);
      if (framebuffer) glDeleteFramebuffers(1, &framebuffer);
      OSMesaDestroyContext(context);
    }
  }

  void create_context() {
    const int core_attributes[] = {OSMESA_FORMAT,
                                   OSMESA_RGBA,
                                   OSMESA_DEPTH_BITS,
                                   0,
                                   OSMESA_STENCIL_BITS,
                                   0,
                                   OSMESA_ACCUM_BITS,
                                   0,
                                   OSMESA_PROFILE,
                                   OSMESA_CORE_PROFILE,
                                   OSMESA_CONTEXT_MAJOR_VERSION,
                                   3,
                                   OSMESA_CONTEXT_MINOR_VERSION,
                                   3,
                                   0};
    context = OSMesaCreateContextAttribs(core_attributes, nullptr);
    core = context != nullptr;
    if (!context) context = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (!context)
      throw RenderError(
          "render: cannot create an OSMesa context (neither OpenGL 3.3 core nor legacy); is "
          "libosmesa6 (Mesa llvmpipe) installed?");
    buffer.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height))
      throw RenderError("render: OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" +
                        std::to_string(height) + " RGBA buffer");
  }

  void create_program() {
    const GLuint vs = compile(GL_VERTEX_SHADER, core ? kCoreVertexShader : kLegacyVertexShader);
    const GLuint fs =
        compile(GL_FRAGMENT_SHADER, core ? kCoreFragmentShader : kLegacyFragmentShader);
    program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glBindAttribLocation(program, 0, "position");
    glBindAttribLocation(program, 1, "colour");
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) throw RenderError("render: OpenGL shader program does not link");
    viewport_location = glGetUniformLocation(program, "viewport");
    if (core) glGenVertexArrays(1, &vertex_array);
    glGenBuffers(1, &vertex_buffer);
  }

  /// A multisampled colour target; returns the samples obtained (0 if refused).
  int create_multisample_target(int requested) {
    if (requested <= 0) return 0;
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (max_samples <= 1) return 0;
    const int count = std::min(requested, static_cast<int>(max_samples));
    glGenFramebuffers(1, &framebuffer);
    glGenRenderbuffers(1, &colour_buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, colour_buffer);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, count, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_buffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE ||
        glGetError() != GL_NO_ERROR) {
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glDeleteRenderbuffers(1, &colour_buffer);
      glDeleteFramebuffers(1, &framebuffer);
      colour_buffer = framebuffer = 0;
      return 0;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return count;
  }
};

OffscreenContext::OffscreenContext(int width, int height, int msaa_samples)
    : impl_(std::make_unique<Impl>()) {
  impl_->width = width;
  impl_->height = height;
  impl_->create_context();
  impl_->create_program();
  const int samples = impl_->samples = impl_->create_multisample_target(msaa_samples);
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  impl_->description = std::string("OpenGL ") + (version ? version : "?") + ", " +
                       (renderer ? renderer : "?") + (impl_->core ? ", core" : ", legacy") +
                       (samples ? ", " + std::to_string(samples) + "x MSAA" : ", no MSAA");
}

OffscreenContext::~OffscreenContext() = default;

void OffscreenContext::draw(const Mesh& mesh, Colour background) {
  Impl& g = *impl_;
  glBindFramebuffer(GL_FRAMEBUFFER, g.framebuffer);
  glViewport(0, 0, g.width, g.height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glClearColor(background.r / 255.0f, background.g / 255.0f, background.b / 255.0f,
               background.a / 255.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  if (!mesh.vertices.empty()) {
    glUseProgram(g.program);
    glUniform2f(g.viewport_location, static_cast<float>(g.width), static_cast<float>(g.height));
    if (g.core) glBindVertexArray(g.vertex_array);
    glBindBuffer(GL_ARRAY_BUFFER, g.vertex_buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(Vertex)),
                 mesh.vertices.data(), GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<const void*>(offsetof(Vertex, x)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                          reinterpret_cast<const void*>(offsetof(Vertex, colour)));
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(mesh.vertices.size()));
  }
  if (g.framebuffer) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g.framebuffer);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, g.width, g.height, 0, 0, g.width, g.height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  }
  glFinish();
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR)
    throw RenderError("render: OpenGL error " + std::to_string(error) + " while drawing a frame");
}

const std::uint8_t* OffscreenContext::pixels() const {
  return impl_->buffer.data();
}
int OffscreenContext::width() const {
  return impl_->width;
}
int OffscreenContext::height() const {
  return impl_->height;
}
int OffscreenContext::samples() const {
  return impl_->samples;
}
const std::string& OffscreenContext::description() const {
  return impl_->description;
}

}  // namespace ptnsb::render
