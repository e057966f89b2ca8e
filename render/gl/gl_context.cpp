#include "render/gl/gl_context.h"

#include <cstdlib>
#include <stdexcept>

namespace sg::render {

const char* gl_platform_name(GlPlatform p) {
  switch (p) {
    case GlPlatform::Auto: return "auto";
    case GlPlatform::EglDevice: return "egl-device";
    case GlPlatform::EglSurfaceless: return "egl-surfaceless";
    case GlPlatform::OsMesa: return "osmesa";
    case GlPlatform::GlfwWindow: return "glfw-window";
  }
  return "?";
}

GlPlatform parse_gl_platform(const std::string& name, const std::string& what) {
  for (GlPlatform p : {GlPlatform::Auto, GlPlatform::EglDevice, GlPlatform::EglSurfaceless, GlPlatform::OsMesa})
    if (name == gl_platform_name(p)) return p;
  throw std::invalid_argument(what + " = \"" + name + "\": unknown OpenGL platform; one of auto, egl-device, "
                              "egl-surfaceless, osmesa");
}

namespace {

std::unique_ptr<GlContext> create_on(GlPlatform p, int cuda_device) {
  switch (p) {
    case GlPlatform::EglDevice: return create_egl_device_context(cuda_device);
    case GlPlatform::EglSurfaceless: return create_egl_surfaceless_context();
    case GlPlatform::OsMesa: return create_osmesa_context();
    case GlPlatform::Auto:
    case GlPlatform::GlfwWindow: break;  // windows are the GUI's (gui/glfw_window_context.h)
  }
  throw std::logic_error("create_on(Auto)");
}

}  // namespace

std::unique_ptr<GlContext> create_gl_context(const GlContextRequest& request) {
  GlPlatform chosen = request.platform;
  if (chosen == GlPlatform::Auto)
    if (const char* env = std::getenv("SANDGLASS_GL"); env && *env) chosen = parse_gl_platform(env, "SANDGLASS_GL");

  std::vector<GlPlatform> order;
  if (chosen == GlPlatform::Auto) order = {GlPlatform::EglDevice, GlPlatform::EglSurfaceless, GlPlatform::OsMesa};
  else order = {chosen};

  std::string failures;
  for (GlPlatform p : order) {
    try {
      return create_on(p, request.cuda_device);
    } catch (const std::exception& e) {
      failures += std::string("\n  ") + gl_platform_name(p) + ": " + e.what();
    }
  }
  throw GlContextError("no OpenGL 4.5 core context (set SANDGLASS_GL or --gl to choose a platform); tried:" +
                       failures);
}

void finish_gl_context(GlProcLoader loader, const std::string& platform_name, GlApi& api, std::string& description) {
  const std::string missing = load_gl_api(loader, api);
  if (!missing.empty()) throw std::runtime_error("the context lacks OpenGL functions: " + missing);
  GLint major = 0, minor = 0;
  api.GetIntegerv(GL_MAJOR_VERSION, &major);
  api.GetIntegerv(GL_MINOR_VERSION, &minor);
  const auto str = [&api](GLenum e) {
    const auto* s = reinterpret_cast<const char*>(api.GetString(e));
    return std::string(s ? s : "?");
  };
  if (major * 10 + minor < 45)
    throw std::runtime_error("the driver (" + str(GL_RENDERER) + ") offers OpenGL " + std::to_string(major) + "." +
                             std::to_string(minor) + ", 4.5 core is needed");
  description = platform_name + ": " + str(GL_RENDERER) + ", " + str(GL_VERSION);
}

#ifndef SANDGLASS_WITH_OSMESA
std::unique_ptr<GlContext> create_osmesa_context() {
  throw std::runtime_error("this build has no OSMesa support (configure with -DSANDGLASS_OSMESA=ON)");
}
#endif

}  // namespace sg::render
