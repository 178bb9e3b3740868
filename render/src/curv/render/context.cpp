#include "curv/render/context.h"

#include "curv/render/gl.h"

#include <algorithm>
#include <stdexcept>

namespace curv::render {

struct GLContext::Impl {
  OSMesaContext ctx = nullptr;
  unsigned char placeholder[4] = {0, 0, 0, 0};
};

GLContext::GLContext() : impl_(std::make_unique<Impl>()) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         4,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         5,
                         0};
  impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->ctx)
    throw std::runtime_error("OSMesa could not create an OpenGL 4.5 core context (llvmpipe)");
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->placeholder, GL_UNSIGNED_BYTE, 1, 1)) {
    OSMesaDestroyContext(impl_->ctx);
    impl_->ctx = nullptr;
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
  const auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
  };
  version_ = str(GL_VERSION);
  renderer_ = str(GL_RENDERER);
  GLint rb = 0, dims[2] = {0, 0};
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &rb);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
  max_size_ =
      std::min({static_cast<int>(rb), static_cast<int>(dims[0]), static_cast<int>(dims[1])});
}

GLContext::~GLContext() {
  if (impl_ && impl_->ctx) {
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(impl_->ctx);
  }
}

}  // namespace curv::render
