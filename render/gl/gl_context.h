// Headless OpenGL 4.5 core contexts behind one small interface (after Dear ImGui's interchangeable
// platform backends): the EGL device platform (NVIDIA, the EGL device of the CUDA device in use), EGL
// surfaceless (Mesa llvmpipe) and, when built with SANDGLASS_OSMESA, OSMesa. These render only into
// framebuffer objects. The fourth backend, a GLFW window (gui/glfw_window_context.h, library
// sandglass_gui), has a window: the interactive front end draws into it with the same renderer.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/gl/gl_api.h"

namespace sg::render {

enum class GlPlatform { Auto, EglDevice, EglSurfaceless, OsMesa, GlfwWindow };

// "auto", "egl-device", "egl-surfaceless", "osmesa" (the names of the CLI flag --gl and of SANDGLASS_GL),
// "glfw-window" (made only by the GUI).
const char* gl_platform_name(GlPlatform p);
// Parses one of the names above; throws std::invalid_argument naming `what` (the flag or variable)
// and the allowed values otherwise.
GlPlatform parse_gl_platform(const std::string& name, const std::string& what);

struct GlContextRequest {
  GlPlatform platform = GlPlatform::Auto;  // Auto: SANDGLASS_GL if set, else egl-device, egl-surfaceless, osmesa
  int cuda_device = 0;                     // CUDA device ordinal in use; egl-device picks its EGL device
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  // The platform and the driver, e.g. "egl-surfaceless: Mesa llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6".
  virtual std::string description() const = 0;
  // Makes the context current on the calling thread (creation already does this).
  virtual void make_current() = 0;
  const GlApi& gl() const { return gl_; }
  GlPlatform platform() const { return platform_; }

 protected:
  GlApi gl_;
  GlPlatform platform_ = GlPlatform::Auto;
};

// Thrown when no platform gave a context; what() lists each platform tried and why it failed.
class GlContextError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Creates a context, current on the calling thread. With Auto the platforms are tried in order;
// an explicit platform (request or SANDGLASS_GL) is the only one tried.
std::unique_ptr<GlContext> create_gl_context(const GlContextRequest& request);

// The platforms themselves (gl_context.cpp chooses among them). Each throws std::runtime_error with
// the reason it cannot make a context.
std::unique_ptr<GlContext> create_egl_device_context(int cuda_device);
std::unique_ptr<GlContext> create_egl_surfaceless_context();
std::unique_ptr<GlContext> create_osmesa_context();

// Loads the GL table through `loader`, checks for 4.5 core and fills `description`; shared by the
// platforms. Throws std::runtime_error when functions are missing or the version is below 4.5.
void finish_gl_context(GlProcLoader loader, const std::string& platform_name, GlApi& api, std::string& description);

}  // namespace sg::render
