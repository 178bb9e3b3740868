#pragma once
//! \file
//! A headless OpenGL 4.5 core context on OSMesa (Mesa's llvmpipe software rasteriser).
//! No window system, no GPU: works on any machine with libOSMesa. All drawing happens in
//! framebuffer objects made by the caller (draw.h); the context's own buffer is a 1x1
//! placeholder that OSMesaMakeCurrent needs.
#include "curv/export.h"

#include <memory>
#include <string>

namespace curv::render {

//! One OSMesa context, current on the calling thread from construction to destruction.
//! Only one context may be current per thread at a time; create one per render job (or keep one
//! and reuse it, as Renderer does).
class CURV_API GLContext {
 public:
  //! Creates an OpenGL 4.5 core-profile context (llvmpipe) and makes it current.
  //! \throw std::runtime_error if OSMesa cannot create the context (an internal failure: the
  //! library is installed but unusable).
  GLContext();
  ~GLContext();
  GLContext(const GLContext&) = delete;
  GLContext& operator=(const GLContext&) = delete;

  //! "4.5 (Core Profile) Mesa 22.3.6" and "llvmpipe (LLVM 15.0.6, 256 bits)", for diagnostics.
  const std::string& version() const { return version_; }
  const std::string& renderer() const { return renderer_; }
  //! Largest framebuffer side the driver accepts (GL_MAX_RENDERBUFFER_SIZE and viewport limits).
  int max_framebuffer_size() const { return max_size_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string version_, renderer_;
  int max_size_ = 0;
};

}  // namespace curv::render
