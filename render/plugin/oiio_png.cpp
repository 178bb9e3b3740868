// The render library's image codec (PNG, JPEG, TIFF, OpenEXR), a plugin loaded on first use
// (dlopen): OpenImageIO pulls in about 260 shared libraries (OpenCV, FFmpeg, DCMTK, ...) whose
// loading costs ~0.5 s of CPU at every process start; keeping it out of libcurv_render keeps every
// `curv` command fast. C interface only; see curv/render/image.cpp.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cmath>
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

// Whether this OpenImageIO has a writer for `format` ("png", "jpeg", "tiff", "openexr").
__attribute__((visibility("default"))) int curv_oiio_can_write(const char* format) {
  try {
    return OIIO::ImageOutput::create(format) != nullptr ? 1 : 0;
  } catch (const std::exception&) {
    return 0;
  }
}

// Encodes an RGBA8 image (rows top to bottom, sRGB) in `format` ("png", "jpeg", "tiff",
// "openexr") as bytes in memory (malloc'ed into *bytes_out, its length in *size; free with
// curv_oiio_free). Returns 1 on success. PNG and TIFF keep RGBA8 (`compression`: zlib's level,
// PNG only); JPEG has no alpha: RGB composed over white, quality 95; OpenEXR holds linear light:
// half RGBA, the sRGB values linearised. In memory, so that the caller writes the file through
// its own checked, atomic path: OpenImageIO's own file writes lose their errors (a full disk gave
// a truncated PNG and success).
__attribute__((visibility("default"))) int curv_oiio_encode(const char* format, int width,
                                                            int height, const unsigned char* rgba,
                                                            int compression,
                                                            unsigned char** bytes_out, size_t* size,
                                                            char* err, int errlen) {
  try {
    const std::string fmt = format;
    auto out = OIIO::ImageOutput::create(fmt);
    if (!out) {
      set_error(err, errlen, "OpenImageIO has no " + fmt + " writer");
      return 0;
    }
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput proxy(bytes);
    if (!out->set_ioproxy(&proxy)) {
      set_error(err, errlen, "OpenImageIO's " + fmt + " writer cannot write to memory");
      return 0;
    }
    const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
    std::vector<unsigned char> rgb;
    std::vector<float> linear;
    OIIO::TypeDesc data_type = OIIO::TypeDesc::UINT8;
    const void* data = rgba;
    OIIO::ImageSpec spec;
    if (fmt == "jpeg") {
      rgb.resize(3 * pixels);
      for (size_t i = 0; i < pixels; ++i) {
        const unsigned a = rgba[4 * i + 3];
        for (int k = 0; k < 3; ++k)
          rgb[3 * i + k] =
              static_cast<unsigned char>((rgba[4 * i + k] * a + 255u * (255u - a) + 127u) / 255u);
      }
      data = rgb.data();
      spec = OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8);
      spec.attribute("Compression", "jpeg:95");
    } else if (fmt == "openexr") {
      linear.resize(4 * pixels);
      float table[256];
      for (int v = 0; v < 256; ++v) {
        const float c = static_cast<float>(v) / 255.0f;
        table[v] = c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
      }
      for (size_t i = 0; i < pixels; ++i) {
        for (int k = 0; k < 3; ++k) linear[4 * i + k] = table[rgba[4 * i + k]];
        linear[4 * i + 3] = static_cast<float>(rgba[4 * i + 3]) / 255.0f;
      }
      data = linear.data();
      data_type = OIIO::TypeDesc::FLOAT;
      spec = OIIO::ImageSpec(width, height, 4, OIIO::TypeDesc::HALF);
    } else {
      spec = OIIO::ImageSpec(width, height, 4, OIIO::TypeDesc::UINT8);
      if (fmt == "png") spec.attribute("png:compressionLevel", compression);
      if (fmt == "tiff") spec.attribute("Compression", "zip");
    }
    if (!out->open("memory." + fmt, spec) || !out->write_image(data_type, data)) {
      set_error(err, errlen, out->geterror());
      out->close();
      return 0;
    }
    if (!out->close()) {
      set_error(err, errlen, out->geterror());
      return 0;
    }
    *bytes_out = static_cast<unsigned char*>(std::malloc(bytes.empty() ? 1 : bytes.size()));
    if (!*bytes_out) {
      set_error(err, errlen, "out of memory");
      return 0;
    }
    std::memcpy(*bytes_out, bytes.data(), bytes.size());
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
