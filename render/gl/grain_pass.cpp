// GlRenderer's grain pass: sphere impostors as point sprites where the largest fits the GL's largest
// point, else as instanced quads (shaders.cpp).
#include <cmath>
#include <stdexcept>
#include <vector>

#include "render/colour_map.h"
#include "render/gl/gl_renderer.h"
#include "render/gl/gl_uniforms.h"

namespace sg::render {

void GlRenderer::draw_grains(const RenderScene& s, std::size_t count, const Camera& camera) {
  if (count == 0) return;
  if (count > instance_capacity_)
    throw std::logic_error("GlRenderer::draw: more grains than the instance buffer holds");
  const GrainStyle& g = s.grains;
  if (colour_map_loaded_ != int(g.colour_map)) {
    const std::vector<unsigned char> lut = colour_map_rgba8(g.colour_map, 256);
    gl_.ActiveTexture(GL_TEXTURE0);
    gl_.BindTexture(GL_TEXTURE_2D, colour_map_texture_);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 256, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, lut.data());
    colour_map_loaded_ = int(g.colour_map);
  }
  const float sprite_px = point_sprite_px(s, camera);
  const bool points = sprite_px > 0;
  const GLuint p = points ? point_program_ : grain_program_;
  gl_.UseProgram(p);
  set_matrix(gl_, p, "u_view", camera.view);
  set_matrix(gl_, p, "u_projection", camera.projection);
  gl_.Uniform1i(uniform(gl_, p, "u_orthographic"), camera.orthographic);
  gl_.Uniform2f(uniform(gl_, p, "u_speed_range"), float(g.speed_range.min), float(g.speed_range.max));
  gl_.Uniform1i(uniform(gl_, p, "u_highlight"), g.highlight_free_fall);
  gl_.Uniform1f(uniform(gl_, p, "u_epsilon"), g.free_fall_epsilon);
  gl_.Uniform3f(uniform(gl_, p, "u_highlight_colour"), g.highlight.r, g.highlight.g, g.highlight.b);
  gl_.Uniform1f(uniform(gl_, p, "u_dim_below"), g.dim_below_z);
  gl_.Uniform1f(uniform(gl_, p, "u_dim_free_above"), g.dim_free_above_z);
  gl_.Uniform4f(uniform(gl_, p, "u_light"), g.ambient, g.diffuse, g.specular, g.shininess);
  gl_.Uniform1i(uniform(gl_, p, "u_colour_map"), 0);
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.BindTexture(GL_TEXTURE_2D, colour_map_texture_);
  if (!points) {
    gl_.BindVertexArray(grain_vao_);
    gl_.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(count));
    return;
  }
  const int guard = int(std::ceil(0.5 * sprite_px)) + 1;
  gl_.Uniform2f(uniform(gl_, p, "u_frame_px"), float(s.width), float(s.height));
  gl_.Uniform1f(uniform(gl_, p, "u_guard_px"), float(guard));
  gl_.Viewport(-guard, -guard, s.width + 2 * guard, s.height + 2 * guard);
  gl_.Enable(GL_PROGRAM_POINT_SIZE);
  gl_.BindVertexArray(point_vao_);
  gl_.DrawArrays(GL_POINTS, 0, GLsizei(count));
  gl_.Disable(GL_PROGRAM_POINT_SIZE);
  gl_.Viewport(0, 0, s.width, s.height);
}

float GlRenderer::point_sprite_px(const RenderScene& s, const Camera& camera) const {
  // Orthographic: the pixels per metre are the same at every depth; perspective: at the framed box's
  // nearest point, less the largest grain's radius (the billboard lies at a sphere's front).
  if (!(s.grains.largest_radius > 0)) return 0;
  const double depth = s.grains.nearest_depth - s.grains.largest_radius;
  if (!camera.orthographic && !(depth > 0)) return 0;
  const double px_per_m = camera.projection[1][1] * 0.5 * s.height / (camera.orthographic ? 1.0 : depth);
  const double px = 2.0 * s.grains.largest_radius * 1.05 * px_per_m + 1.0;  // as the grain vertex shader sizes it
  return px <= max_point_px_ ? float(px) : 0.0f;
}

}  // namespace sg::render
