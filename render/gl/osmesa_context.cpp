// OSMesa (Mesa's off-screen library), for machines with Mesa but no usable EGL. Built only with
// SANDGLASS_OSMESA. OSMesa needs a client colour buffer to make a context current; the renderer draws
// into its own framebuffer objects, so a 1×1 buffer is enough.
// libOSMesa is opened at run time (dlopen) when this platform is chosen, not linked: a fallback must not
// be a dependency of every run (it pulls in LLVM, ~140 MB, which GPU servers need not have).
// gl_context.h first: its <GL/glcorearb.h> must come before the <GL/gl.h> that osmesa.h pulls in.
#include "render/gl/gl_context.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <stdexcept>
#include <string>

namespace sg::render {

namespace {

// The four entry points used, from libOSMesa.so.8 (Debian's libosmesa6).
struct OsMesaApi {
  decltype(&::OSMesaCreateContextAttribs) create = nullptr;
  decltype(&::OSMesaDestroyContext) destroy = nullptr;
  decltype(&::OSMesaMakeCurrent) make_current = nullptr;
  decltype(&::OSMesaGetProcAddress) get_proc = nullptr;
};

const OsMesaApi& osmesa() {
  static const OsMesaApi api = [] {
    void* lib = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
    if (!lib) lib = dlopen("libOSMesa.so", RTLD_NOW | RTLD_LOCAL);
    if (!lib)
      throw std::runtime_error(std::string("cannot load libOSMesa (Debian: libosmesa6): ") + dlerror());
    OsMesaApi a;
    a.create = reinterpret_cast<decltype(a.create)>(dlsym(lib, "OSMesaCreateContextAttribs"));
    a.destroy = reinterpret_cast<decltype(a.destroy)>(dlsym(lib, "OSMesaDestroyContext"));
    a.make_current = reinterpret_cast<decltype(a.make_current)>(dlsym(lib, "OSMesaMakeCurrent"));
    a.get_proc = reinterpret_cast<decltype(a.get_proc)>(dlsym(lib, "OSMesaGetProcAddress"));
    if (!a.create || !a.destroy || !a.make_current || !a.get_proc)
      throw std::runtime_error("libOSMesa lacks OSMesaCreateContextAttribs/OSMesaGetProcAddress (Mesa 11.2 or newer is needed)");
    return a;
  }();
  return api;
}

void* osmesa_gl_loader(const char* name) { return reinterpret_cast<void*>(osmesa().get_proc(name)); }

class OsMesaContext : public GlContext {
 public:
  OsMesaContext() {
    platform_ = GlPlatform::OsMesa;
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 4, OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
    context_ = osmesa().create(attribs, nullptr);
    if (!context_) throw std::runtime_error("OSMesaCreateContextAttribs (OpenGL 4.5 core) failed");
    make_current();
    finish_gl_context(&osmesa_gl_loader, "osmesa", gl_, description_);
  }
  ~OsMesaContext() override { osmesa().destroy(context_); }
  std::string description() const override { return description_; }
  void make_current() override {
    if (!osmesa().make_current(context_, pixel_, GL_UNSIGNED_BYTE, 1, 1))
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
