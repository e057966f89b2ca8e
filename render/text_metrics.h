// The width of a line of text as the renderer draws it — DejaVu Sans (Debian's fonts-dejavu-core), laid
// out by Dear ImGui as gl/text_pass.h draws it — measured without OpenGL, so that the GL-free stage sizes
// the boxes behind its labels from the text itself.
#pragma once

#include <string>

struct ImFont;
struct ImFontAtlas;

namespace sg::render {

// Width of `utf8` drawn `size_px` high, px (one line; 0 for empty text).
double text_width(const std::string& utf8, double size_px);

// The font file. Without it ImGui's built-in font stands in, for drawing and measuring alike.
const char* font_path();

// Adds the renderer's font `pixels` high to `atlas` — the file with Latin-1 (±, °, ², ³), Greek (ε, ρ,
// μ) and general punctuation (–, —, …, ′), else ImGui's built-in font — and returns it.
ImFont* add_renderer_font(ImFontAtlas& atlas, float pixels);

}  // namespace sg::render
