// The plain description of one frame that the GL renderer draws (stage 2 of 2, after MuJoCo): cameras,
// wall triangles, colouring rules for the grains, a heat-map layer and 2D overlays in pixels. Nothing
// here touches OpenGL, so stage 1 (scene_builder.h) is tested without a GPU. The grains themselves are
// not in it: they come as GrainInstance records, from host memory or filled straight into GPU memory.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/colour_map.h"

namespace sg::render {

struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};
Rgba8 to_rgba8(const Rgb& c, float alpha = 1.0f);

// A lit triangle vertex in the scene frame (walls).
struct MeshVertex {
  float x, y, z;     // m
  float nx, ny, nz;  // unit normal, for the headlight
  Rgba8 colour;
};

// A vertex of the 2D overlay (colour bar, contour, HUD panel), in pixels from the top-left corner.
struct OverlayVertex {
  float x, y;  // px
  Rgba8 colour;
};

// A translucent box behind text (the HUD, an arch's label, the inset's legend), as wide as its text
// measures (text_metrics.h) plus padding.
struct TextPanel {
  PixelRect rect;  // px
  Rgba8 colour{0, 0, 0, 150};
};

struct TextLabel {
  enum class Anchor { Left, Right, Centre } anchor = Anchor::Left;  // which side of the text x is
  float x = 0, y = 0;                                               // anchor point: the top of the text, px
  float size = 16;                                                  // font height, px
  Rgba8 colour{255, 255, 255, 255};
  std::string text;  // UTF-8
};

// How grains are coloured: speed |v| through a colour map over `speed_range`, or the highlight colour
// for free-falling grains (GrainInstance::free_fall_deviation < free_fall_epsilon, as in the statistics).
struct GrainStyle {
  ColourMap colour_map = ColourMap::Viridis;
  ColourRange speed_range{0, 1};  // m/s
  bool highlight_free_fall = true;
  float free_fall_epsilon = 0.1f;    // ε of the free-fall test
  Rgb highlight{1.0f, 0.1f, 0.75f};  // magenta: in neither viridis nor turbo
  float dim_below_z = -3.0e38f;      // m: grains with a lower centre (discharged ones) drawn at 30 %,
  float dim_free_above_z = 3.0e38f;  // and free-falling grains with a higher one (recycled, in flight)
  // Headlight shading: colour × (ambient + diffuse n·l) + specular (n·l)^shininess, white.
  float ambient = 0.35f, diffuse = 0.65f, specular = 0.2f, shininess = 24.0f;
  float largest_radius = 0;  // m: no grain is larger (0: unknown); sizes the point sprites
  float nearest_depth = 0;   // m: perspective, how far in front of the eye the framed box begins (0: unknown)
};

// A field drawn as a textured rectangle over the grains (blended, no depth test), one texel per grid
// cell (RGBA8, rows from the bottom of the rectangle up). Alpha 0: nothing drawn (outside the field);
// alpha kHatchAlpha: a cell with too few samples, drawn hatched.
constexpr std::uint8_t kHatchAlpha = 1;
struct HeatMapLayer {
  glm::vec3 origin{0.0f};  // lower-left corner of cell (0, 0), m
  glm::vec3 edge_u{0.0f};  // the whole grid's extent along x, m
  glm::vec3 edge_v{0.0f};  // and along z, m
  int nx = 0, nz = 0;
  std::vector<std::uint8_t> texels;  // nz × nx × 4
};

struct RenderScene {
  int width = 1280, height = 720;  // px
  int samples = 4;                 // multisampling (1: none)
  Rgb background{0.07f, 0.075f, 0.09f};
  Camera camera;
  GrainStyle grains;
  std::vector<MeshVertex> wall_triangles;  // 3 per triangle
  std::optional<HeatMapLayer> heat_map;
  std::vector<OverlayVertex> overlay_triangles;  // 3 per triangle, drawn over everything in order
  std::vector<TextPanel> panels;                 // drawn over the overlay triangles, under the labels
  std::vector<TextLabel> labels;                 // drawn last
  // Magnified views drawn over the main one before the overlays: the walls, grains and heat map again
  // through their own camera, which frames their part of the scene into `rect`.
  struct Inset {
    Camera camera;
    PixelRect rect;  // px
  };
  std::vector<Inset> insets;
};

}  // namespace sg::render
