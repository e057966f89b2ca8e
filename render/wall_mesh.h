// Walls as lit triangles for the renderer (no OpenGL). Infinite planes and cylinders are cut to the
// scene's bounds; walls that stand between the camera and the grains (a plane whose inside faces away
// from the camera, the near half of a cylinder) are left out so that the grains stay visible; plates
// and edge-on planes are drawn as slabs of a chosen thickness so that they show in a front view.
#pragma once

#include <vector>

#include "core/physics/wall.h"
#include "render/camera.h"
#include "render/render_scene.h"

namespace sg::render {

struct WallStyle {
  Rgba8 wall{150, 154, 165, 255};     // edge-on walls and plates
  Rgba8 panel{38, 41, 50, 255};       // a plane facing the camera (the back wall of a front view)
  Rgba8 gate{214, 96, 60, 255};       // a closed outlet slot or hole
  double thickness = 0;               // slab thickness, m (0: 1 % of the bounds' diagonal)
  int segments = 64;                  // facets around a cylinder or disc
};

// Appends the triangles of `wall` (3 vertices each) to `out`. `to_camera` is the unit vector from the
// scene towards the camera (for an orthographic front view (0, −1, 0)).
void append_wall_mesh(const Wall<double>& wall, const Bounds3& bounds, const glm::dvec3& to_camera,
                      const WallStyle& style, std::vector<MeshVertex>& out);

// A box with corner `corner`, edges `a`, `b` (the face) and `c` (the thickness): 12 triangles.
void append_box(const glm::dvec3& corner, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, Rgba8 colour,
                std::vector<MeshVertex>& out);

}  // namespace sg::render
