// Stage 2 of the renderer: draws a RenderScene and the grains' GrainInstance records into an offscreen
// framebuffer (multisampled or not) and reads it back as RGBA8, top row first. The context must be
// current on the calling thread.
#pragma once

#include <cstddef>
#include <memory>

#include "core/state/grain_instance.h"
#include "render/gl/gl_context.h"
#include "render/image.h"
#include "render/render_scene.h"

namespace sg::render {

class TextPass;

class GlRenderer {
 public:
  explicit GlRenderer(GlContext& context);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  // Copies `count` host records into the instance buffer (the CPU backend's path).
  void upload_instances(const GrainInstance* grains, std::size_t count);
  // The GL name of an instance buffer that holds at least `count` records (for CUDA–GL interop). The
  // buffer is reallocated only when it grows, and then its name changes: re-register it.
  unsigned instance_buffer(std::size_t count);

  // Draws the scene and the first `count` records of the instance buffer.
  void draw(const RenderScene& scene, std::size_t count);
  // The last drawn frame.
  RgbaImage read_pixels();
  // Copies the last drawn frame into framebuffer `target_fbo` (0: a window's) with its lower-left
  // corner at (x, y) px of that framebuffer (GL's y up), and leaves `target_fbo` bound.
  void present(GLuint target_fbo, int x, int y);

  const GlContext& context() const { return context_; }

 private:
  void resolve();  // multisampled → single-sampled framebuffer
  void ensure_framebuffers(int width, int height, int samples);
  void draw_walls(const RenderScene& s);
  void draw_heat_map(const RenderScene& s);
  void draw_grains(const RenderScene& s, std::size_t count);
  void draw_overlay(const RenderScene& s);

  GlContext& context_;
  const GlApi& gl_;
  GLuint grain_program_ = 0, mesh_program_ = 0, heat_program_ = 0, overlay_program_ = 0;
  GLuint grain_vao_ = 0, mesh_vao_ = 0, empty_vao_ = 0, overlay_vao_ = 0;
  GLuint instance_vbo_ = 0, mesh_vbo_ = 0, overlay_vbo_ = 0;
  std::size_t instance_capacity_ = 0;  // records
  GLuint colour_map_texture_ = 0, heat_texture_ = 0;
  int colour_map_loaded_ = -1;  // ColourMap in the texture
  // Multisampled framebuffer drawn into, and the single-sampled one it resolves to for readback.
  GLuint draw_fbo_ = 0, draw_colour_ = 0, draw_depth_ = 0, resolve_fbo_ = 0, resolve_colour_ = 0;
  int fb_width_ = 0, fb_height_ = 0, fb_samples_ = 0;
  std::unique_ptr<TextPass> text_;
};

// Reads framebuffer `fbo` (0: a window's back buffer) as RGBA8, top row first.
RgbaImage read_framebuffer(const GlApi& gl, GLuint fbo, int width, int height);

}  // namespace sg::render
