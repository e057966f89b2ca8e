// Stage 2 of the renderer: draws a RenderScene and the grains' GrainInstance records into an offscreen
// framebuffer (multisampled or not), resolves it and flips it on the GPU into a readback framebuffer
// whose rows come top first, and reads that back as RGBA8 (here synchronously; FrameReadback in
// frame_readback.h pipelines it through pixel-pack buffers). The context must be current on the
// calling thread.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "core/state/grain_instance.h"
#include "render/gl/gl_context.h"
#include "render/gl/gpu_timeline.h"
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
  // The last drawn frame, read synchronously (the CPU waits for the GPU), rows top first.
  RgbaImage read_pixels();
  void read_pixels(RgbaImage& into);  // the same into `into`, whose storage is reused
  // Resolves the last drawn frame and copies it, upside down, into the readback framebuffer, whose
  // rows therefore lie top first in memory: glReadPixels of it needs no flip. Returns its GL name,
  // bound as GL_READ_FRAMEBUFFER. frame_width() × frame_height() pixels.
  GLuint readback_framebuffer();
  int frame_width() const { return fb_width_; }
  int frame_height() const { return fb_height_; }
  // Copies the last drawn frame into framebuffer `target_fbo` (0: a window's) with its lower-left
  // corner at (x, y) px of that framebuffer (GL's y up), and leaves `target_fbo` bound.
  void present(GLuint target_fbo, int x, int y);

  const GlContext& context() const { return context_; }

  // GPU time of each frame's phases (GL timestamp queries), off by default; null while off.
  void set_gpu_timing(bool on);
  GpuTimeline* gpu_timeline() { return timeline_.get(); }
  void mark_gpu_time(GpuPhase phase) {
    if (timeline_) timeline_->mark(phase);
  }

  // The side in px of the point sprite of the largest grain through `camera`, or 0 where grains are
  // drawn as instanced quads: an unknown largest radius, a perspective eye inside the framed box, or
  // sprites larger than the GL's largest point. Points cost the GPU's front end a quarter of the quads' vertices and no
  // instancing (a million grains at 1080p: 5.8 ms a frame instead of 7.1 on an H200).
  float point_sprite_px(const RenderScene& s, const Camera& camera) const;

 private:
  void resolve();  // multisampled → single-sampled framebuffer
  void ensure_framebuffers(int width, int height, int samples);
  void delete_framebuffers();  // the draw, resolve and readback framebuffers and their renderbuffers
  void draw_walls(const RenderScene& s, const Camera& camera);
  void draw_heat_map(const RenderScene& s, const Camera& camera);
  void draw_grains(const RenderScene& s, std::size_t count, const Camera& camera);

  void draw_overlay(const RenderScene& s);

  GlContext& context_;
  const GlApi& gl_;
  GLuint grain_program_ = 0, point_program_ = 0, mesh_program_ = 0, heat_program_ = 0, overlay_program_ = 0;
  GLuint grain_vao_ = 0, point_vao_ = 0, mesh_vao_ = 0, empty_vao_ = 0, overlay_vao_ = 0;
  int max_point_px_ = 1;  // GL_POINT_SIZE_RANGE's top
  GLuint instance_vbo_ = 0, mesh_vbo_ = 0, overlay_vbo_ = 0;
  std::size_t instance_capacity_ = 0;  // records
  // What the wall and overlay buffers hold: uploaded again only when a frame's triangles differ.
  std::vector<MeshVertex> walls_uploaded_;
  std::vector<OverlayVertex> overlay_uploaded_;
  std::vector<OverlayVertex> overlay_scratch_;  // this frame's overlay triangles and panels
  GLuint colour_map_texture_ = 0, heat_texture_ = 0;
  int colour_map_loaded_ = -1;  // ColourMap in the texture
  // Multisampled framebuffer drawn into, the single-sampled one it resolves to (for present()), and the
  // flipped copy that is read back.
  GLuint draw_fbo_ = 0, draw_colour_ = 0, draw_depth_ = 0, resolve_fbo_ = 0, resolve_colour_ = 0;
  GLuint readback_fbo_ = 0, readback_colour_ = 0;
  int fb_width_ = 0, fb_height_ = 0, fb_samples_ = 0;
  enum class Support { Unknown, Yes, No } mirrored_resolve_ = Support::Unknown;  // a resolving blit that also flips
  std::unique_ptr<TextPass> text_;
  std::unique_ptr<GpuTimeline> timeline_;
};

// Reads framebuffer `fbo` (0: a window's back buffer) as RGBA8, top row first (flipped on the CPU).
RgbaImage read_framebuffer(const GlApi& gl, GLuint fbo, int width, int height);

}  // namespace sg::render
