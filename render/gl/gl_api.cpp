#include "render/gl/gl_api.h"

#include <cstdio>
#include <stdexcept>

namespace sg::render {

std::string load_gl_api(GlProcLoader loader, GlApi& api) {
  std::string missing;
#define SG_GL_LOAD(type, name)                                                   \
  api.name = reinterpret_cast<type>(loader("gl" #name));                          \
  if (!api.name) missing += (missing.empty() ? "gl" : ", gl") + std::string(#name);
  SG_GL_FUNCTIONS(SG_GL_LOAD)
#undef SG_GL_LOAD
  return missing;
}

void check_gl_error(const GlApi& gl, const char* what) {
  const GLenum e = gl.GetError();
  if (e == GL_NO_ERROR) return;
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", e);
  throw std::runtime_error(std::string("OpenGL error ") + code + " in " + what);
}

}  // namespace sg::render
