// What a frame says in 2D besides the scene, in pixels (part of the frame description, no OpenGL): the
// HUD, the speed colour bar and its free-fall key, the heat map's bar, the arch with its label. Every
// box behind text is as wide as its text measures (text_metrics.h). Used by scene_builder.cpp and
// inset_view.cpp.
#pragma once

#include <string>
#include <vector>

#include "render/render_scene.h"
#include "render/scene_builder.h"

namespace sg::render {

extern const Rgba8 kTextColour;  // labels

// The HUD's lines: scene, time, grains in the hopper, flow rate, and why there is no arch (if so).
std::vector<std::string> hud_lines(const SceneGeometry& geometry, const FrameInfo& frame);
// The HUD's panel in the top-left corner for `lines`, px.
PixelRect hud_rect(const ViewOptions& options, const std::vector<std::string>& lines);
// The part of the frame the layout keeps for the HUD: the panel of the widest lines a run of this
// scene shows (all five, with the longest numbers), so that every frame of a run is framed alike and
// the scene and the inset's magnification do not jump when a line comes or goes.
PixelRect hud_layout_rect(const ViewOptions& options, const SceneGeometry& geometry, const FrameInfo& frame);
void add_hud(const ViewOptions& options, const std::vector<std::string>& lines, RenderScene& rs);

// The speed colour bar right of the scene; `over`: some grains are faster than the range (or may be).
void add_colour_bar(const ViewOptions& options, const GrainStyle& style, bool over, RenderScene& rs);

// The heat map's horizontal bar below the scene area `area`.
void add_heat_bar(const ViewOptions& options, const PixelRect& area, const FrameInfo& frame, RenderScene& rs);
// The room below the scene that the heat map's bar takes, px.
double heat_bar_room(const ViewOptions& options);

// The arch of `frame` in the main view (the x–z plane through y, m), in its definition's colour, with
// its name and h/D0 above its apex.
void add_arch(const SceneGeometry& geometry, const ViewOptions& options, const FrameInfo& frame, double y,
              RenderScene& rs);

// A translucent panel behind `lines` of text `size` px high from (x, y), `line` px apart: the panel
// and its labels into `rs`.
void add_text_block(double x, double y, double size, double line, const std::vector<std::string>& lines,
                    const std::vector<Rgba8>& colours, RenderScene& rs);

}  // namespace sg::render
