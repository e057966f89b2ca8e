// Text for the HUD and the colour bar: Dear ImGui lays out the glyphs (font atlas and draw lists)
// and this pass draws its draw data with the overlay program. The font is DejaVu Sans from Debian's
// fonts-dejavu-core (render/text_metrics.h), baked at each of the frame's label sizes.
#pragma once

#include <string>
#include <vector>

#include "render/gl/gl_api.h"
#include "render/render_scene.h"

struct ImGuiContext;

namespace sg::render {

class TextPass {
 public:
  explicit TextPass(const GlApi& gl);
  ~TextPass();
  // Draws `labels` with the currently bound overlay program (u_textured, u_size set by the caller's
  // state; this pass sets u_textured itself) into a `width` × `height` framebuffer.
  void draw(const std::vector<TextLabel>& labels, int width, int height, GLuint program);

 private:
  void bake_fonts(const std::vector<float>& sizes);  // px, ascending

  const GlApi& gl_;
  ImGuiContext* imgui_ = nullptr;
  GLuint font_texture_ = 0, vao_ = 0, vbo_ = 0, ibo_ = 0;
  std::vector<float> baked_sizes_;  // px, ascending: io.Fonts->Fonts in this order
};

}  // namespace sg::render
