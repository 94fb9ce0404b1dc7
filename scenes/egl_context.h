#pragma once
// An OpenGL ES 3 context on an EGL display with no surface at all: the renderer draws into
// its own framebuffer objects. Displays are shared between contexts of the same backend and
// terminated when the last context using them goes.
#include <memory>
#include <string>

#include "scenes/renderer.h"

namespace heli::scenes {

struct EglDisplay;

/// One EGL context (GLES 3.0, surfaceless). Throws RenderError when it cannot be made.
class EglContext {
 public:
  /// Opens (or shares) the backend's display and creates a context on it.
  explicit EglContext(RenderBackend backend);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes this context current on the calling thread (no-op when it already is).
  void MakeCurrent();
  /// GL_RENDERER, read once at creation.
  const std::string& gl_renderer() const { return gl_renderer_; }

 private:
  std::shared_ptr<EglDisplay> display_;
  void* context_{nullptr};  // EGLContext, kept opaque so EGL headers stay out of users
  std::string gl_renderer_;
};

}  // namespace heli::scenes
