// Uniform helpers of the renderer's passes (gl_renderer.cpp, grain_pass.cpp).
#pragma once

#include <glm/gtc/type_ptr.hpp>

#include "render/gl/gl_api.h"

namespace sg::render {

inline void set_matrix(const GlApi& gl, GLuint program, const char* name, const glm::dmat4& m) {
  const glm::mat4 f(m);
  gl.UniformMatrix4fv(gl.GetUniformLocation(program, name), 1, GL_FALSE, glm::value_ptr(f));
}
inline GLint uniform(const GlApi& gl, GLuint program, const char* name) { return gl.GetUniformLocation(program, name); }

}  // namespace sg::render
