// The render library's PNG codec, a plugin loaded on first use (dlopen): OpenImageIO pulls in
// about 260 shared libraries (OpenCV, FFmpeg, DCMTK, ...) whose loading costs ~0.5 s of CPU at
// every process start; keeping it out of libcurv_render keeps every `curv` command fast.
// C interface only; see curv/render/image.cpp.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {
void set_error(char* err, int len, const std::string& msg) {
  if (!err || len <= 0) return;
  std::strncpy(err, msg.c_str(), static_cast<size_t>(len - 1));
  err[len - 1] = '\0';
}
}  // namespace

extern "C" {

// Encodes an RGBA8 image (rows top to bottom) as PNG bytes in memory (malloc'ed into *png, its
// length in *size; free with curv_oiio_free). Returns 1 on success. In memory, so that the caller
// writes the file through its own checked, atomic path: OpenImageIO's own file writes lose their
// errors (a full disk gave a truncated PNG and success).
__attribute__((visibility("default"))) int curv_oiio_encode_png(int width, int height,
                                                                const unsigned char* rgba,
                                                                int compression,
                                                                unsigned char** png, size_t* size,
                                                                char* err, int errlen) {
  try {
    auto out = OIIO::ImageOutput::create("png");
    if (!out) {
      set_error(err, errlen, "OpenImageIO has no PNG writer");
      return 0;
    }
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput proxy(bytes);
    if (!out->set_ioproxy(&proxy)) {
      set_error(err, errlen, "OpenImageIO's PNG writer cannot write to memory");
      return 0;
    }
    OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", compression);
    if (!out->open("memory.png", spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgba)) {
      set_error(err, errlen, out->geterror());
      out->close();
      return 0;
    }
    if (!out->close()) {
      set_error(err, errlen, out->geterror());
      return 0;
    }
    *png = static_cast<unsigned char*>(std::malloc(bytes.empty() ? 1 : bytes.size()));
    if (!*png) {
      set_error(err, errlen, "out of memory");
      return 0;
    }
    std::memcpy(*png, bytes.data(), bytes.size());
    *size = bytes.size();
    return 1;
  } catch (const std::exception& e) {
    set_error(err, errlen, e.what());
    return 0;
  }
}

// Reads any image OpenImageIO knows as RGBA8 (malloc'ed into *rgba; free with curv_oiio_free).
__attribute__((visibility("default"))) int curv_oiio_read_rgba(const char* path, int* width,
                                                               int* height, unsigned char** rgba,
                                                               char* err, int errlen) {
  try {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
      set_error(err, errlen, OIIO::geterror());
      return 0;
    }
    const OIIO::ImageSpec& spec = in->spec();
    const int w = spec.width, h = spec.height, nc = spec.nchannels;
    if (w <= 0 || h <= 0 || nc <= 0) {
      set_error(err, errlen, "empty image");
      return 0;
    }
    std::string buf(static_cast<size_t>(w) * h * nc, '\0');
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, buf.data())) {
      set_error(err, errlen, in->geterror());
      return 0;
    }
    in->close();
    auto* out = static_cast<unsigned char*>(std::malloc(static_cast<size_t>(w) * h * 4));
    if (!out) {
      set_error(err, errlen, "out of memory");
      return 0;
    }
    for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i) {
      const auto* s = reinterpret_cast<const unsigned char*>(buf.data()) + i * nc;
      unsigned char* d = out + 4 * i;
      if (nc >= 3) {
        d[0] = s[0], d[1] = s[1], d[2] = s[2];
      } else {
        d[0] = d[1] = d[2] = s[0];
      }
      d[3] = nc == 4 ? s[3] : (nc == 2 ? s[1] : 255);
    }
    *width = w;
    *height = h;
    *rgba = out;
    return 1;
  } catch (const std::exception& e) {
    set_error(err, errlen, e.what());
    return 0;
  }
}

__attribute__((visibility("default"))) void curv_oiio_free(void* p) { std::free(p); }

}  // extern "C"
