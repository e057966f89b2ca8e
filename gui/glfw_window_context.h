// The GLFW-window backend of the renderer's GlContext interface (render/gl/gl_context.h): an OpenGL
// 4.5 core context of a window, so that the headless renderer draws the grains into the window.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "render/gl/gl_context.h"

struct GLFWwindow;

namespace sg::gui {

// No display, or glfwInit / the 4.5 core window failed. what() says why.
class NoDisplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Why a window cannot be opened here before trying ("" if DISPLAY or WAYLAND_DISPLAY is set).
std::string missing_display_reason();

class GlfwWindowContext : public render::GlContext {
 public:
  // Opens a width × height px window titled `title` with a 4.5 core context, current on this thread,
  // swap interval 1 (vsync). Throws NoDisplayError when there is no display or no such context.
  GlfwWindowContext(int width, int height, const std::string& title);
  ~GlfwWindowContext() override;
  GlfwWindowContext(const GlfwWindowContext&) = delete;
  GlfwWindowContext& operator=(const GlfwWindowContext&) = delete;

  std::string description() const override { return description_; }
  void make_current() override;

  GLFWwindow* window() const { return window_; }
  bool should_close() const;
  void swap_buffers();
  // The drawable size in pixels (may differ from the window size on high-DPI screens).
  void framebuffer_size(int& width, int& height) const;

 private:
  GLFWwindow* window_ = nullptr;
  std::string description_;
};

}  // namespace sg::gui
