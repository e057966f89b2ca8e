#include "gui/glfw_window_context.h"

#include <GLFW/glfw3.h>

#include <cstdlib>

namespace sg::gui {

namespace {

std::string glfw_error_text;  // the last error GLFW reported (GLFW calls back on the calling thread)

void on_glfw_error(int code, const char* text) {
  glfw_error_text = std::string(text ? text : "?") + " (GLFW error " + std::to_string(code) + ")";
}

void* glfw_gl_loader(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }

}  // namespace

std::string missing_display_reason() {
  const char* x11 = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((x11 && *x11) || (wayland && *wayland)) return "";
  return "no display: neither DISPLAY nor WAYLAND_DISPLAY is set";
}

GlfwWindowContext::GlfwWindowContext(int width, int height, const std::string& title) {
  platform_ = render::GlPlatform::GlfwWindow;
  glfwSetErrorCallback(&on_glfw_error);
  if (!glfwInit()) throw NoDisplayError("glfwInit failed: " + glfw_error_text);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string why = glfw_error_text;
    glfwTerminate();
    throw NoDisplayError("no OpenGL 4.5 core window: " + why);
  }
  make_current();
  glfwSwapInterval(1);
  try {
    render::finish_gl_context(&glfw_gl_loader, "glfw-window", gl_, description_);
  } catch (const std::exception& e) {
    glfwDestroyWindow(window_);
    glfwTerminate();
    throw NoDisplayError(e.what());
  }
}

GlfwWindowContext::~GlfwWindowContext() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void GlfwWindowContext::make_current() { glfwMakeContextCurrent(window_); }
bool GlfwWindowContext::should_close() const { return glfwWindowShouldClose(window_) != 0; }
void GlfwWindowContext::swap_buffers() { glfwSwapBuffers(window_); }
void GlfwWindowContext::framebuffer_size(int& width, int& height) const { glfwGetFramebufferSize(window_, &width, &height); }

}  // namespace sg::gui
