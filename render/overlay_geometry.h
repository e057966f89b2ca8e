// 2D overlay geometry in pixels (origin top-left, y down), as triangles: filled rectangles, the colour
// bar's gradient and thick polylines (contours drawn as geometry, so their width does not depend on the
// driver's line support).
#pragma once

#include <vector>

#include "render/camera.h"
#include "render/colour_map.h"
#include "render/render_scene.h"

namespace sg::render {

struct PixelPoint {
  double x = 0, y = 0;  // px
};

void append_rect(const PixelRect& r, Rgba8 colour, std::vector<OverlayVertex>& out);

// A vertical gradient of `map` over `r`, t = 0 at the bottom edge and 1 at the top, in `segments`
// bands whose vertex colours are the map at the band edges.
void append_colour_bar(const PixelRect& r, ColourMap map, int segments, std::vector<OverlayVertex>& out);
// The same, horizontal: t = 0 at the left edge and 1 at the right.
void append_horizontal_colour_bar(const PixelRect& r, ColourMap map, int segments, std::vector<OverlayVertex>& out);

// A polyline `width` px wide centred on the points, with mitred joins (miters longer than 2 × width
// are cut to that length) and butt ends; `closed` joins the last point to the first.
void append_thick_polyline(const std::vector<PixelPoint>& points, double width, bool closed, Rgba8 colour,
                           std::vector<OverlayVertex>& out);

// The parts of an open polyline inside `r` (Liang–Barsky, segment by segment): one polyline per run of
// the line that stays inside, in order; none if it never enters.
std::vector<std::vector<PixelPoint>> clip_polyline(const std::vector<PixelPoint>& points, const PixelRect& r);

}  // namespace sg::render
