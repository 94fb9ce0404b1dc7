#include "scenes/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <array>
#include <cstring>
#include <mutex>
#include <sstream>
#include <string_view>

namespace heli::scenes {

/// An initialized EGL display, terminated when its last user goes.
struct EglDisplay {
  EGLDisplay handle{EGL_NO_DISPLAY};
  std::string extensions;
  ~EglDisplay() { eglTerminate(handle); }
};

namespace {

constexpr const char* kNoDisplay =
    "EGL: no display could be initialized (surfaceless Mesa: is libegl-mesa0 installed?)";

bool HasExtension(const char* list, std::string_view name) {
  if (list == nullptr) return false;
  std::string_view rest(list);
  while (!rest.empty()) {
    const size_t end = rest.find(' ');
    if (rest.substr(0, end) == name) return true;
    if (end == std::string_view::npos) break;
    rest.remove_prefix(end + 1);
  }
  return false;
}

std::string ErrorCode() {
  std::ostringstream os;
  os << "EGL error 0x" << std::hex << eglGetError();
  return os.str();
}

template <class Fn>
Fn Proc(const char* name) {
  return reinterpret_cast<Fn>(eglGetProcAddress(name));
}

const char* ClientExtensions() {
  // Null (with EGL_BAD_DISPLAY) when EGL_EXT_client_extensions is missing: an old EGL.
  const char* ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (ext == nullptr) eglGetError();
  return ext;
}

bool TryInitialize(EGLDisplay handle) {
  EGLint major = 0, minor = 0;
  return handle != EGL_NO_DISPLAY && eglInitialize(handle, &major, &minor) == EGL_TRUE;
}

std::shared_ptr<EglDisplay> Own(EGLDisplay initialized) {
  auto display = std::make_shared<EglDisplay>();
  display->handle = initialized;
  const char* ext = eglQueryString(initialized, EGL_EXTENSIONS);
  display->extensions = ext ? ext : "";
  return display;
}

// `what` names the display for the message.
std::shared_ptr<EglDisplay> Initialize(EGLDisplay handle, const std::string& what) {
  if (!TryInitialize(handle)) {
    throw RenderError(std::string(kNoDisplay) + ": " + what + " failed (" + ErrorCode() + ")",
                      true);
  }
  return Own(handle);
}

std::shared_ptr<EglDisplay> OpenSurfaceless() {
  const auto get_platform_display = Proc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (HasExtension(ClientExtensions(), "EGL_MESA_platform_surfaceless") && get_platform_display) {
    return Initialize(get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                      "the surfaceless Mesa platform");
  }
  return Initialize(eglGetDisplay(EGL_DEFAULT_DISPLAY),
                    "EGL_DEFAULT_DISPLAY (EGL_MESA_platform_surfaceless is not offered)");
}

// The first EGL device that is not Mesa's software rasterizer.
std::shared_ptr<EglDisplay> OpenDevice() {
  const char* client = ClientExtensions();
  const auto query_devices = Proc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  const auto query_string = Proc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
  const auto get_platform_display = Proc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (!HasExtension(client, "EGL_EXT_device_enumeration") ||
      !HasExtension(client, "EGL_EXT_platform_device") || !query_devices || !query_string ||
      !get_platform_display) {
    throw RenderError("EGL device requested but EGL_EXT_device_enumeration and "
                      "EGL_EXT_platform_device are not offered", true);
  }
  std::array<EGLDeviceEXT, 16> devices{};
  EGLint count = 0;
  if (query_devices(static_cast<EGLint>(devices.size()), devices.data(), &count) != EGL_TRUE) count = 0;
  for (EGLint i = 0; i < count; ++i) {
    if (HasExtension(query_string(devices[i], EGL_EXTENSIONS), "EGL_MESA_device_software")) continue;
    const EGLDisplay handle = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (TryInitialize(handle)) return Own(handle);
  }
  throw RenderError("EGL device requested but none found (" + std::to_string(count) +
                    " EGL devices, none of them a GPU that initializes)", true);
}

// One display per backend, shared while any context uses it.
std::shared_ptr<EglDisplay> SharedDisplay(RenderBackend backend) {
  static std::mutex mutex;
  static std::array<std::weak_ptr<EglDisplay>, 2> displays;
  const std::lock_guard<std::mutex> lock(mutex);
  std::weak_ptr<EglDisplay>& slot = displays[static_cast<size_t>(backend)];
  if (auto display = slot.lock()) return display;
  auto display = backend == RenderBackend::kDevice ? OpenDevice() : OpenSurfaceless();
  slot = display;
  return display;
}

EGLConfig ChooseConfig(const EglDisplay& display) {
  if (HasExtension(display.extensions.c_str(), "EGL_KHR_no_config_context")) return EGL_NO_CONFIG_KHR;
  const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE, EGL_DONT_CARE,
                            EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(display.handle, attribs, &config, 1, &count) != EGL_TRUE || count < 1) {
    throw RenderError("EGL: no config supports OpenGL ES 3 (" + ErrorCode() + ")", true);
  }
  return config;
}

}  // namespace

EglContext::EglContext(RenderBackend backend) : display_(SharedDisplay(backend)) {
  if (!HasExtension(display_->extensions.c_str(), "EGL_KHR_surfaceless_context")) {
    throw RenderError("EGL: the display lacks EGL_KHR_surfaceless_context", true);
  }
  if (eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE) {
    throw RenderError("EGL: OpenGL ES is not supported (" + ErrorCode() + ")", true);
  }
  // EGL_CONTEXT_CLIENT_VERSION: understood by EGL 1.4 and 1.5 alike.
  const EGLint attribs[] = {EGL_CONTEXT_CLIENT_VERSION, 3, EGL_NONE};
  context_ = eglCreateContext(display_->handle, ChooseConfig(*display_), EGL_NO_CONTEXT, attribs);
  if (context_ == EGL_NO_CONTEXT) {
    throw RenderError("EGL: no OpenGL ES 3 context could be created (" + ErrorCode() + ")", true);
  }
  try {
    MakeCurrent();
  } catch (const RenderError&) {
    eglDestroyContext(display_->handle, context_);
    throw;
  }
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  gl_renderer_ = renderer ? renderer : "unknown";
}

EglContext::~EglContext() {
  if (eglGetCurrentContext() == context_) {
    eglMakeCurrent(display_->handle, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(display_->handle, context_);
}

void EglContext::MakeCurrent() {
  if (eglGetCurrentContext() == context_) return;
  if (eglMakeCurrent(display_->handle, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
    throw RenderError("EGL: eglMakeCurrent failed (" + ErrorCode() + ")", false);
  }
}

}  // namespace heli::scenes
