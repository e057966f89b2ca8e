// EGL without a window system: the device platform (EGL_EXT_platform_device, one EGLDevice per GPU)
// and Mesa's surfaceless platform. The context renders into framebuffer objects only, so it is made
// current with no surface (EGL_KHR_surfaceless_context).
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "render/gl/gl_context.h"

namespace sg::render {

namespace {

std::string egl_error_text(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", eglGetError());
  return std::string(what) + " failed (EGL error " + code + ")";
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

template <class F>
F egl_proc(const char* name) {
  auto f = reinterpret_cast<F>(eglGetProcAddress(name));
  if (!f) throw std::runtime_error(std::string("the EGL library lacks ") + name);
  return f;
}

void* egl_gl_loader(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

class EglContext : public GlContext {
 public:
  // Initialises `display`, creates a 4.5 core context on it and makes it current. Owns the display's
  // initialisation from then on.
  EglContext(EGLDisplay display, GlPlatform platform, const std::string& detail) : display_(display) {
    platform_ = platform;
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) throw std::runtime_error(egl_error_text("eglInitialize"));
    initialised_ = true;
    if (!has_extension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context"))
      throw std::runtime_error("the EGL display lacks EGL_KHR_surfaceless_context");
    if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error(egl_error_text("eglBindAPI(EGL_OPENGL_API)"));

    const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!eglChooseConfig(display_, config_attribs, &config, 1, &configs) || configs < 1) config = nullptr;
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_NONE};
    // No config needed for surfaceless rendering (EGL_KHR_no_config_context) if none matches.
    context_ = eglCreateContext(display_, config ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, context_attribs);
    if (context_ == EGL_NO_CONTEXT) throw std::runtime_error(egl_error_text("eglCreateContext (OpenGL 4.5 core)"));
    make_current();
    finish_gl_context(&egl_gl_loader, std::string(gl_platform_name(platform)) + detail, gl_, description_);
  }
  ~EglContext() override {
    if (context_ != EGL_NO_CONTEXT) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
    }
    if (initialised_) eglTerminate(display_);
  }
  std::string description() const override { return description_; }
  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw std::runtime_error(egl_error_text("eglMakeCurrent"));
  }

 private:
  EGLDisplay display_;
  EGLContext context_ = EGL_NO_CONTEXT;
  bool initialised_ = false;
  std::string description_;
};

}  // namespace

std::unique_ptr<GlContext> create_egl_device_context(int cuda_device) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  for (const char* ext : {"EGL_EXT_device_enumeration", "EGL_EXT_platform_device"})
    if (!has_extension(client, ext)) throw std::runtime_error(std::string("EGL lacks ") + ext);
  auto query_devices = egl_proc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  auto query_attrib = egl_proc<PFNEGLQUERYDEVICEATTRIBEXTPROC>("eglQueryDeviceAttribEXT");
  auto query_string = egl_proc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
  auto platform_display = egl_proc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");

  EGLDeviceEXT devices[32];
  EGLint count = 0;
  if (!query_devices(32, devices, &count)) throw std::runtime_error(egl_error_text("eglQueryDevicesEXT"));
  // The device whose EGL_CUDA_DEVICE_NV is the CUDA ordinal in use: device 0 of EGL is not CUDA's device 0.
  std::string seen;
  for (EGLint i = 0; i < count; ++i) {
    EGLAttrib ordinal = -1;
    const char* ext = query_string(devices[i], EGL_EXTENSIONS);
    const bool nv = has_extension(ext, "EGL_NV_device_cuda") && query_attrib(devices[i], EGL_CUDA_DEVICE_NV, &ordinal);
    seen += " #" + std::to_string(i) + (nv ? " (CUDA device " + std::to_string(ordinal) + ")" : " (not a CUDA device)");
    if (!nv || ordinal != cuda_device) continue;
    EGLDisplay display = platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (display == EGL_NO_DISPLAY) throw std::runtime_error(egl_error_text("eglGetPlatformDisplayEXT(device)"));
    return std::make_unique<EglContext>(display, GlPlatform::EglDevice,
                                        " (EGL device " + std::to_string(i) + " = CUDA device " +
                                            std::to_string(cuda_device) + ")");
  }
  throw std::runtime_error("no EGL device is CUDA device " + std::to_string(cuda_device) + "; " +
                           std::to_string(count) + " EGL device(s):" + (seen.empty() ? " none" : seen));
}

std::unique_ptr<GlContext> create_egl_surfaceless_context() {
  if (!has_extension(eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS), "EGL_MESA_platform_surfaceless"))
    throw std::runtime_error("EGL lacks EGL_MESA_platform_surfaceless (install libegl-mesa0)");
  auto platform_display = egl_proc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  EGLDisplay display = platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) throw std::runtime_error(egl_error_text("eglGetPlatformDisplayEXT(surfaceless)"));
  return std::make_unique<EglContext>(display, GlPlatform::EglSurfaceless, "");
}

}  // namespace sg::render
