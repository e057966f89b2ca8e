// OSMesa (Mesa's off-screen library), for machines with Mesa but no usable EGL. Built only with
// SANDGLASS_OSMESA. OSMesa needs a client colour buffer to make a context current; the renderer draws
// into its own framebuffer objects, so a 1×1 buffer is enough.
// gl_context.h first: its <GL/glcorearb.h> must come before the <GL/gl.h> that osmesa.h pulls in.
#include "render/gl/gl_context.h"

#include <GL/osmesa.h>

#include <stdexcept>

namespace sg::render {

namespace {

void* osmesa_gl_loader(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

class OsMesaContext : public GlContext {
 public:
  OsMesaContext() {
    platform_ = GlPlatform::OsMesa;
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 4, OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!context_) throw std::runtime_error("OSMesaCreateContextAttribs (OpenGL 4.5 core) failed");
    make_current();
    finish_gl_context(&osmesa_gl_loader, "osmesa", gl_, description_);
  }
  ~OsMesaContext() override { OSMesaDestroyContext(context_); }
  std::string description() const override { return description_; }
  void make_current() override {
    if (!OSMesaMakeCurrent(context_, pixel_, GL_UNSIGNED_BYTE, 1, 1))
      throw std::runtime_error("OSMesaMakeCurrent failed");
  }

 private:
  OSMesaContext context_ = nullptr;
  unsigned char pixel_[4] = {0, 0, 0, 0};
  std::string description_;
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context() { return std::make_unique<OsMesaContext>(); }

}  // namespace sg::render
