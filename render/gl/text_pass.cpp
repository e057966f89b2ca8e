#include "render/gl/text_pass.h"

#include "render/text_metrics.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>

namespace sg::render {

TextPass::TextPass(const GlApi& gl) : gl_(gl) {
  imgui_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(imgui_);
  ImGui::GetIO().IniFilename = nullptr;  // never write imgui.ini
  gl_.GenVertexArrays(1, &vao_);
  gl_.GenBuffers(1, &vbo_);
  gl_.GenBuffers(1, &ibo_);
  gl_.BindVertexArray(vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  const auto stride = GLsizei(sizeof(ImDrawVert));
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(ImDrawVert, pos)));
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(ImDrawVert, uv)));
  gl_.EnableVertexAttribArray(2);
  gl_.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride, reinterpret_cast<void*>(offsetof(ImDrawVert, col)));
  gl_.BindVertexArray(0);
}

TextPass::~TextPass() {
  gl_.DeleteTextures(1, &font_texture_);
  gl_.DeleteBuffers(1, &vbo_);
  gl_.DeleteBuffers(1, &ibo_);
  gl_.DeleteVertexArrays(1, &vao_);
  ImGui::DestroyContext(imgui_);
}

void TextPass::bake_fonts(const std::vector<float>& sizes) {
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  if (!std::ifstream(font_path()).good()) {
    static bool warned = false;
    if (!warned)
      std::fprintf(stderr, "warning: %s is missing (install fonts-dejavu-core); using ImGui's built-in font\n",
                   font_path());
    warned = true;
  }
  for (float px : sizes) add_renderer_font(*io.Fonts, px);
  unsigned char* texels = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsRGBA32(&texels, &w, &h);
  if (!font_texture_) gl_.GenTextures(1, &font_texture_);
  gl_.BindTexture(GL_TEXTURE_2D, font_texture_);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, texels);
  io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(font_texture_)));
  baked_sizes_ = sizes;
}

void TextPass::draw(const std::vector<TextLabel>& labels, int width, int height, GLuint program) {
  if (labels.empty()) return;
  ImGui::SetCurrentContext(imgui_);
  // One font per size in whole pixels, so that small text is drawn from its own glyphs, not a larger
  // font's scaled down (blurred); baked again only when the frame's sizes change.
  std::vector<float> sizes;
  for (const auto& l : labels) sizes.push_back(std::round(l.size));
  std::sort(sizes.begin(), sizes.end());
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  if (sizes != baked_sizes_) bake_fonts(sizes);

  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(float(width), float(height));
  io.DeltaTime = 1.0f / 60.0f;
  ImGui::NewFrame();
  ImDrawList* list = ImGui::GetForegroundDrawList();
  for (const auto& l : labels) {
    const auto it = std::lower_bound(baked_sizes_.begin(), baked_sizes_.end(), std::round(l.size));
    ImFont* font = io.Fonts->Fonts[int(it - baked_sizes_.begin())];
    const ImVec2 size = font->CalcTextSizeA(l.size, 1e9f, 0, l.text.c_str());
    float x = l.x;
    if (l.anchor == TextLabel::Anchor::Right) x -= size.x;
    if (l.anchor == TextLabel::Anchor::Centre) x -= 0.5f * size.x;
    list->AddText(font, l.size, ImVec2(std::round(x), std::round(l.y)),
                  IM_COL32(l.colour.r, l.colour.g, l.colour.b, l.colour.a), l.text.c_str());
  }
  ImGui::Render();
  const ImDrawData* data = ImGui::GetDrawData();

  gl_.UseProgram(program);
  gl_.Uniform1i(gl_.GetUniformLocation(program, "u_textured"), 1);
  gl_.Uniform1i(gl_.GetUniformLocation(program, "u_texture"), 0);
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.BindVertexArray(vao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_);
  gl_.Enable(GL_SCISSOR_TEST);
  for (int n = 0; n < data->CmdListsCount; ++n) {
    const ImDrawList* cmds = data->CmdLists[n];
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(cmds->VtxBuffer.Size * sizeof(ImDrawVert)), cmds->VtxBuffer.Data,
                   GL_STREAM_DRAW);
    gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(cmds->IdxBuffer.Size * sizeof(ImDrawIdx)), cmds->IdxBuffer.Data,
                   GL_STREAM_DRAW);
    for (const ImDrawCmd& cmd : cmds->CmdBuffer) {
      // Clip rectangles are top-left based; GL's scissor is bottom-left based.
      const int x0 = int(cmd.ClipRect.x), y0 = int(cmd.ClipRect.y), x1 = int(cmd.ClipRect.z), y1 = int(cmd.ClipRect.w);
      if (x1 <= x0 || y1 <= y0) continue;
      gl_.Scissor(x0, height - y1, x1 - x0, y1 - y0);
      gl_.BindTexture(GL_TEXTURE_2D, GLuint(reinterpret_cast<std::uintptr_t>(cmd.GetTexID())));
      gl_.DrawElements(GL_TRIANGLES, GLsizei(cmd.ElemCount),
                       sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT,
                       reinterpret_cast<void*>(cmd.IdxOffset * sizeof(ImDrawIdx)));
    }
  }
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.BindVertexArray(0);
}

}  // namespace sg::render
