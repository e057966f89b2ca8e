// The inset of `--inset` (ViewOptions::inset): a magnified view of the outlet region, 6 D0 × 3 D0, drawn
// through a second camera into its own rectangle, with every arch, the ideal semicircle and their h/D0.
// Part of the frame description (scene_builder.cpp); no OpenGL.
#pragma once

#include "render/render_scene.h"
#include "render/scene_builder.h"

namespace sg::render {

// Where the inset goes: beside the scene where the frame leaves at least a third of its width free
// (`area`, the scene's, then shrinks to what the scene needs), else over the top of the scene.
PixelRect inset_rect(const SceneGeometry& geometry, const ViewOptions& options, PixelRect& area);

// The inset's camera and rectangle into `rs.insets`, its frame, arches, semicircle and legend into the
// overlays; `rs.camera` (the main view's) gives the magnification.
void add_inset(const SceneGeometry& geometry, const ViewOptions& options, const PixelRect& rect, const FrameInfo& frame,
               RenderScene& rs);

}  // namespace sg::render
