// GLSL 4.50 core sources of the renderer's passes and a small program builder.
#pragma once

#include <string>

#include "render/gl/gl_api.h"

namespace sg::render {

// Grains: instanced billboards (4-vertex strips) that ray-cast a sphere per fragment and write its depth.
extern const char* const kGrainVertexShader;
extern const char* const kGrainFragmentShader;
// Walls: lit triangles in the scene frame.
extern const char* const kMeshVertexShader;
extern const char* const kMeshFragmentShader;
// Heat map: one textured rectangle in the scene frame.
extern const char* const kHeatMapVertexShader;
extern const char* const kHeatMapFragmentShader;
// 2D overlay and text: pixel positions, vertex colours, optionally times a texture (the font atlas).
extern const char* const kOverlayVertexShader;
extern const char* const kOverlayFragmentShader;

// Compiles and links; throws std::runtime_error with `name` and the driver's log on failure.
// `defines` ("#define NAME VALUE\n" lines) go after each source's #version line.
GLuint build_program(const GlApi& gl, const char* name, const char* vertex_source, const char* fragment_source,
                     const std::string& defines = "");

}  // namespace sg::render
