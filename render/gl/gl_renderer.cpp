#include "render/gl/gl_renderer.h"

#include <cstring>
#include <stdexcept>
#include <string>

#include "render/gl/gl_uniforms.h"
#include "render/gl/shaders.h"
#include "render/gl/text_pass.h"
#include "render/overlay_geometry.h"

namespace sg::render {

namespace {
// Whether `now` holds the same vertices as `before` (the buffer need not be uploaded again).
template <class Vertex>
bool same_vertices(const std::vector<Vertex>& before, const std::vector<Vertex>& now) {
  return before.size() == now.size() &&
         (now.empty() || std::memcmp(before.data(), now.data(), now.size() * sizeof(Vertex)) == 0);
}

}  // namespace

GlRenderer::GlRenderer(GlContext& context) : context_(context), gl_(context.gl()) {
  grain_program_ = build_program(gl_, "grain", kGrainVertexShader, kGrainFragmentShader, "#define GRAIN_POINTS 0\n");
  point_program_ = build_program(gl_, "grain point", kGrainVertexShader, kGrainFragmentShader,
                                 "#define GRAIN_POINTS 1\n");
  GLint sizes[2] = {1, 1};
  gl_.GetIntegerv(GL_POINT_SIZE_RANGE, sizes);
  max_point_px_ = sizes[1];
  mesh_program_ = build_program(gl_, "wall", kMeshVertexShader, kMeshFragmentShader);
  heat_program_ = build_program(gl_, "heat map", kHeatMapVertexShader, kHeatMapFragmentShader);
  overlay_program_ = build_program(gl_, "overlay", kOverlayVertexShader, kOverlayFragmentShader);

  // Grains: two vec4 attributes from the 32-byte GrainInstance, per instance (quads) or per vertex (points).
  gl_.GenVertexArrays(1, &grain_vao_);
  gl_.GenVertexArrays(1, &point_vao_);
  gl_.GenBuffers(1, &instance_vbo_);
  instance_buffer(1024);

  // Walls: position, normal, RGBA8 colour.
  gl_.GenVertexArrays(1, &mesh_vao_);
  gl_.GenBuffers(1, &mesh_vbo_);
  gl_.BindVertexArray(mesh_vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, mesh_vbo_);
  const auto mesh_stride = GLsizei(sizeof(MeshVertex));
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, mesh_stride, reinterpret_cast<void*>(offsetof(MeshVertex, x)));
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, mesh_stride, reinterpret_cast<void*>(offsetof(MeshVertex, nx)));
  gl_.EnableVertexAttribArray(2);
  gl_.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, mesh_stride,
                          reinterpret_cast<void*>(offsetof(MeshVertex, colour)));

  // Overlay: pixel position and RGBA8 colour (no texture coordinates: u_textured is off).
  gl_.GenVertexArrays(1, &overlay_vao_);
  gl_.GenBuffers(1, &overlay_vbo_);
  gl_.BindVertexArray(overlay_vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, overlay_vbo_);
  const auto overlay_stride = GLsizei(sizeof(OverlayVertex));
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, overlay_stride,
                          reinterpret_cast<void*>(offsetof(OverlayVertex, x)));
  gl_.EnableVertexAttribArray(2);
  gl_.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, overlay_stride,
                          reinterpret_cast<void*>(offsetof(OverlayVertex, colour)));

  gl_.GenVertexArrays(1, &empty_vao_);  // the heat map's corners come from gl_VertexID
  gl_.BindVertexArray(0);
  gl_.GenTextures(1, &colour_map_texture_);
  gl_.GenTextures(1, &heat_texture_);
  text_ = std::make_unique<TextPass>(gl_);
  check_gl_error(gl_, "renderer set-up");
}

GlRenderer::~GlRenderer() {
  text_.reset();
  timeline_.reset();
  const GLuint buffers[] = {instance_vbo_, mesh_vbo_, overlay_vbo_};
  gl_.DeleteBuffers(3, buffers);
  const GLuint arrays[] = {grain_vao_, point_vao_, mesh_vao_, empty_vao_, overlay_vao_};
  gl_.DeleteVertexArrays(5, arrays);
  const GLuint textures[] = {colour_map_texture_, heat_texture_};
  gl_.DeleteTextures(2, textures);
  for (GLuint p : {grain_program_, point_program_, mesh_program_, heat_program_, overlay_program_})
    gl_.DeleteProgram(p);
  delete_framebuffers();
}

void GlRenderer::delete_framebuffers() {
  const GLuint fbos[] = {draw_fbo_, resolve_fbo_, readback_fbo_};
  gl_.DeleteFramebuffers(3, fbos);
  const GLuint rbs[] = {draw_colour_, draw_depth_, resolve_colour_, readback_colour_};
  gl_.DeleteRenderbuffers(4, rbs);
}

void GlRenderer::set_gpu_timing(bool on) {
  if (on && !timeline_) timeline_ = std::make_unique<GpuTimeline>(gl_);
  if (!on) timeline_.reset();
}

unsigned GlRenderer::instance_buffer(std::size_t count) {
  if (count <= instance_capacity_) return instance_vbo_;
  const std::size_t capacity = std::max(count, 2 * instance_capacity_);
  // A new buffer object (not just new storage), so that a CUDA registration of the old one stays valid
  // until its owner re-registers.
  gl_.DeleteBuffers(1, &instance_vbo_);
  gl_.GenBuffers(1, &instance_vbo_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
  gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(capacity * sizeof(GrainInstance)), nullptr, GL_DYNAMIC_DRAW);
  const auto stride = GLsizei(sizeof(GrainInstance));
  for (GLuint vao : {grain_vao_, point_vao_}) {
    gl_.BindVertexArray(vao);
    for (GLuint a = 0; a < 2; ++a) {
      gl_.EnableVertexAttribArray(a);
      gl_.VertexAttribPointer(a, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(std::size_t(a) * 16));
      gl_.VertexAttribDivisor(a, vao == grain_vao_ ? 1 : 0);
    }
  }
  gl_.BindVertexArray(0);
  instance_capacity_ = capacity;
  check_gl_error(gl_, "instance buffer allocation");
  return instance_vbo_;
}

void GlRenderer::upload_instances(const GrainInstance* grains, std::size_t count) {
  instance_buffer(count);
  gl_.BindBuffer(GL_ARRAY_BUFFER, instance_vbo_);
  if (count) gl_.BufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(count * sizeof(GrainInstance)), grains);
}

void GlRenderer::ensure_framebuffers(int width, int height, int samples) {
  if (width == fb_width_ && height == fb_height_ && samples == fb_samples_) return;
  if (draw_fbo_) delete_framebuffers();
  const auto attach = [&](GLuint fbo, GLuint& rb, GLenum format, GLenum attachment, int s) {
    gl_.GenRenderbuffers(1, &rb);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, rb);
    gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, s, format, width, height);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
  };
  gl_.GenFramebuffers(1, &draw_fbo_);
  gl_.GenFramebuffers(1, &resolve_fbo_);
  gl_.GenFramebuffers(1, &readback_fbo_);
  const int s = samples > 1 ? samples : 0;
  attach(draw_fbo_, draw_colour_, GL_RGBA8, GL_COLOR_ATTACHMENT0, s);
  attach(draw_fbo_, draw_depth_, GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT, s);
  if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("the driver cannot make a " + std::to_string(width) + "x" + std::to_string(height) +
                             " framebuffer with " + std::to_string(samples) + " samples");
  attach(resolve_fbo_, resolve_colour_, GL_RGBA8, GL_COLOR_ATTACHMENT0, 0);
  if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("the driver cannot make the resolve framebuffer");
  attach(readback_fbo_, readback_colour_, GL_RGBA8, GL_COLOR_ATTACHMENT0, 0);
  if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("the driver cannot make the readback framebuffer");
  fb_width_ = width, fb_height_ = height, fb_samples_ = samples;
}

void GlRenderer::draw(const RenderScene& s, std::size_t count) {
  ensure_framebuffers(s.width, s.height, s.samples);
  if (timeline_) timeline_->begin_frame();
  gl_.BindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
  gl_.Viewport(0, 0, s.width, s.height);
  gl_.ClearColor(s.background.r, s.background.g, s.background.b, 1.0f);
  gl_.ClearDepth(1.0);
  gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl_.Enable(GL_DEPTH_TEST);
  gl_.DepthFunc(GL_LESS);
  gl_.DepthMask(GL_TRUE);
  gl_.Disable(GL_BLEND);
  draw_walls(s, s.camera);
  mark_gpu_time(GpuPhase::Scene);
  draw_grains(s, count, s.camera);
  mark_gpu_time(GpuPhase::Grains);
  draw_heat_map(s, s.camera);  // over the grains: the packed bed is where the fields tell most
  // Each inset: the same grains through its own camera, inside its rectangle (pixel y runs down, GL's up).
  for (const RenderScene::Inset& in : s.insets) {
    gl_.Enable(GL_SCISSOR_TEST);
    gl_.Scissor(GLint(in.rect.x), GLint(s.height - in.rect.y - in.rect.height), GLsizei(in.rect.width),
                GLsizei(in.rect.height));
    gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    draw_walls(s, in.camera);
    draw_grains(s, count, in.camera);
    draw_heat_map(s, in.camera);
    gl_.Disable(GL_SCISSOR_TEST);
  }
  draw_overlay(s);
  mark_gpu_time(GpuPhase::Overlay);
  check_gl_error(gl_, "drawing a frame");
}

void GlRenderer::draw_walls(const RenderScene& s, const Camera& camera) {
  if (s.wall_triangles.empty()) return;
  gl_.UseProgram(mesh_program_);
  set_matrix(gl_, mesh_program_, "u_view", camera.view);
  set_matrix(gl_, mesh_program_, "u_projection", camera.projection);
  gl_.Uniform1i(uniform(gl_, mesh_program_, "u_orthographic"), camera.orthographic);
  gl_.BindVertexArray(mesh_vao_);
  if (!same_vertices(walls_uploaded_, s.wall_triangles)) {  // the walls change only with the view or the gate
    gl_.BindBuffer(GL_ARRAY_BUFFER, mesh_vbo_);
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(s.wall_triangles.size() * sizeof(MeshVertex)), s.wall_triangles.data(),
                   GL_DYNAMIC_DRAW);
    walls_uploaded_ = s.wall_triangles;
  }
  gl_.DrawArrays(GL_TRIANGLES, 0, GLsizei(s.wall_triangles.size()));
}

void GlRenderer::draw_heat_map(const RenderScene& s, const Camera& camera) {
  if (!s.heat_map || s.heat_map->nx <= 0 || s.heat_map->nz <= 0) return;
  const HeatMapLayer& h = *s.heat_map;
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.BindTexture(GL_TEXTURE_2D, heat_texture_);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, h.nx, h.nz, 0, GL_RGBA, GL_UNSIGNED_BYTE, h.texels.data());
  gl_.UseProgram(heat_program_);
  set_matrix(gl_, heat_program_, "u_view", camera.view);
  set_matrix(gl_, heat_program_, "u_projection", camera.projection);
  gl_.Uniform3f(uniform(gl_, heat_program_, "u_origin"), h.origin.x, h.origin.y, h.origin.z);
  gl_.Uniform3f(uniform(gl_, heat_program_, "u_edge_u"), h.edge_u.x, h.edge_u.y, h.edge_u.z);
  gl_.Uniform3f(uniform(gl_, heat_program_, "u_edge_v"), h.edge_v.x, h.edge_v.y, h.edge_v.z);
  gl_.Uniform1i(uniform(gl_, heat_program_, "u_field"), 0);
  gl_.Enable(GL_BLEND);
  gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl_.Disable(GL_DEPTH_TEST);
  gl_.BindVertexArray(empty_vao_);
  gl_.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  gl_.Enable(GL_DEPTH_TEST);
  gl_.Disable(GL_BLEND);
}

void GlRenderer::draw_overlay(const RenderScene& s) {
  gl_.Disable(GL_DEPTH_TEST);
  gl_.Enable(GL_BLEND);
  gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl_.UseProgram(overlay_program_);
  gl_.Uniform2f(uniform(gl_, overlay_program_, "u_size"), float(s.width), float(s.height));
  gl_.Uniform1i(uniform(gl_, overlay_program_, "u_textured"), 0);
  // The overlay's triangles, then the panels behind the text as two triangles each.
  std::vector<OverlayVertex>& overlay = overlay_scratch_;
  overlay.assign(s.overlay_triangles.begin(), s.overlay_triangles.end());
  for (const TextPanel& p : s.panels) append_rect(p.rect, p.colour, overlay);
  if (!overlay.empty()) {
    gl_.BindVertexArray(overlay_vao_);
    if (!same_vertices(overlay_uploaded_, overlay)) {  // colour bar, HUD panel: mostly the same
      gl_.BindBuffer(GL_ARRAY_BUFFER, overlay_vbo_);
      gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(overlay.size() * sizeof(OverlayVertex)), overlay.data(),
                     GL_DYNAMIC_DRAW);
      overlay_uploaded_ = overlay;
    }
    gl_.DrawArrays(GL_TRIANGLES, 0, GLsizei(overlay.size()));
  }
  text_->draw(s.labels, s.width, s.height, overlay_program_);
  gl_.Disable(GL_BLEND);
}

void GlRenderer::resolve() {
  if (!draw_fbo_) throw std::logic_error("GlRenderer: no frame drawn yet");
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_);
  gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
  gl_.BlitFramebuffer(0, 0, fb_width_, fb_height_, 0, 0, fb_width_, fb_height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

GLuint GlRenderer::readback_framebuffer() {
  if (!draw_fbo_) throw std::logic_error("GlRenderer: no frame drawn yet");
  // A mirrored blit of the same size copies every pixel exactly (nearest), row y to row height − 1 − y.
  const auto mirror_into_readback = [&](GLuint source) {
    gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, source);
    gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, readback_fbo_);
    gl_.BlitFramebuffer(0, 0, fb_width_, fb_height_, 0, fb_height_, fb_width_, 0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  };
  bool done = false;
  if (fb_samples_ > 1 && mirrored_resolve_ != Support::No) {
    // Resolve and mirror in one blit: desktop GL asks only that the rectangles have the same size. A
    // driver that refuses (GL_INVALID_OPERATION) gets the resolve and the mirror as two blits from then on.
    mirror_into_readback(draw_fbo_);
    if (mirrored_resolve_ == Support::Unknown)
      mirrored_resolve_ = gl_.GetError() == GL_NO_ERROR ? Support::Yes : Support::No;
    done = mirrored_resolve_ == Support::Yes;
  }
  if (!done) {
    if (fb_samples_ > 1) resolve();
    mirror_into_readback(fb_samples_ > 1 ? resolve_fbo_ : draw_fbo_);  // single-sampled: straight from it
  }
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, readback_fbo_);
  mark_gpu_time(GpuPhase::Resolve);
  return readback_fbo_;
}

RgbaImage GlRenderer::read_pixels() {
  RgbaImage img;
  read_pixels(img);
  return img;
}

void GlRenderer::read_pixels(RgbaImage& img) {
  readback_framebuffer();
  img.width = fb_width_, img.height = fb_height_;
  img.pixels.resize(std::size_t(fb_width_) * fb_height_ * 4);
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl_.ReadPixels(0, 0, fb_width_, fb_height_, GL_RGBA, GL_UNSIGNED_BYTE, img.pixels.data());
  mark_gpu_time(GpuPhase::Readback);
  check_gl_error(gl_, "reading the frame back");
}

void GlRenderer::present(GLuint target_fbo, int x, int y) {
  resolve();
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, target_fbo);
  gl_.BlitFramebuffer(0, 0, fb_width_, fb_height_, x, y, x + fb_width_, y + fb_height_, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, target_fbo);
  check_gl_error(gl_, "copying the frame to the window");
}

RgbaImage read_framebuffer(const GlApi& gl, GLuint fbo, int width, int height) {
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  RgbaImage img;
  img.width = width, img.height = height;
  img.pixels.resize(std::size_t(width) * height * 4);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, img.pixels.data());
  check_gl_error(gl, "reading the frame back");
  // GL's rows start at the bottom; images here start at the top.
  const std::size_t row = std::size_t(width) * 4;
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < height / 2; ++y) {
    std::uint8_t* a = &img.pixels[std::size_t(y) * row];
    std::uint8_t* b = &img.pixels[std::size_t(height - 1 - y) * row];
    std::copy(a, a + row, tmp.data());
    std::copy(b, b + row, a);
    std::copy(tmp.data(), tmp.data() + row, b);
  }
  return img;
}

}  // namespace sg::render
