#include "render/text_metrics.h"

#include <imgui.h>

#include <fstream>

namespace sg::render {

namespace {
// 0-terminated pairs of the glyphs baked (add_renderer_font).
const ImWchar kGlyphRanges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2010, 0x2044, 0x2212, 0x2212, 0};
}  // namespace

const char* font_path() { return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"; }

ImFont* add_renderer_font(ImFontAtlas& atlas, float pixels) {
  ImFontConfig config;
  config.OversampleH = 2;
  if (std::ifstream(font_path()).good()) return atlas.AddFontFromFileTTF(font_path(), pixels, &config, kGlyphRanges);
  config.SizePixels = pixels;
  return atlas.AddFontDefault(&config);
}

double text_width(const std::string& utf8, double size_px) {
  if (utf8.empty()) return 0;
  // Glyph advances scale with the size (no hinting, no pixel snapping), so one atlas measures every size.
  static ImFontAtlas* const atlas = [] {
    auto* a = new ImFontAtlas();  // kept for the process: measuring never ends before exit
    add_renderer_font(*a, 64.0f);
    a->Build();
    return a;
  }();
  return atlas->Fonts[0]->CalcTextSizeA(float(size_px), 1e9f, 0.0f, utf8.c_str(), utf8.c_str() + utf8.size()).x;
}

}  // namespace sg::render
