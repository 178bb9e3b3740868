#include "curv/render/image.h"

#include "curv/core/error.h"
#include "curv/io/atomic_file.h"

#include <dlfcn.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace curv::render {

Image::Image(int w, int h, Rgb fill) : width(w), height(h) {
  if (w < 0 || h < 0) throw UsageError("image size must not be negative");
  rgba.resize(4 * static_cast<size_t>(w) * static_cast<size_t>(h));
  const std::uint8_t px[4] = {to_byte(fill.r), to_byte(fill.g), to_byte(fill.b), 255};
  for (size_t i = 0; i < rgba.size(); i += 4)
    std::copy(px, px + 4, rgba.begin() + static_cast<std::ptrdiff_t>(i));
}

std::uint8_t to_byte(double v) {
  if (!(v > 0.0)) return 0;
  if (v >= 1.0) return 255;
  return static_cast<std::uint8_t>(std::lround(v * 255.0));
}

namespace {

// OpenImageIO lives in a plugin (render/plugin/oiio_png.cpp) loaded on first use, so programs
// linking this library do not pay for loading OpenImageIO's ~260 dependencies at start-up.
struct Codec {
  using EncodeFn = int (*)(const char*, int, int, const unsigned char*, int, unsigned char**,
                           size_t*, char*, int);
  using CanWriteFn = int (*)(const char*);
  using ReadFn = int (*)(const char*, int*, int*, unsigned char**, char*, int);
  using FreeFn = void (*)(void*);
  EncodeFn encode = nullptr;
  CanWriteFn can_write = nullptr;
  ReadFn read = nullptr;
  FreeFn free = nullptr;
  std::string error;
};

const Codec& codec() {
  static const Codec c = [] {
    Codec k;
    // Beside this library first (build tree and install tree alike), then the loader's path.
    std::string dir;
    Dl_info info;
    if (dladdr(reinterpret_cast<void*>(&to_byte), &info) && info.dli_fname) {
      dir = info.dli_fname;
      const size_t slash = dir.rfind('/');
      dir = slash == std::string::npos ? std::string() : dir.substr(0, slash + 1);
    }
    void* h = dlopen((dir + "libcurv_render_oiio.so").c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) h = dlopen("libcurv_render_oiio.so", RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      const char* e = dlerror();
      k.error =
          std::string("cannot load the image plugin libcurv_render_oiio.so: ") + (e ? e : "?");
      return k;
    }
    k.encode = reinterpret_cast<Codec::EncodeFn>(dlsym(h, "curv_oiio_encode"));
    k.can_write = reinterpret_cast<Codec::CanWriteFn>(dlsym(h, "curv_oiio_can_write"));
    k.read = reinterpret_cast<Codec::ReadFn>(dlsym(h, "curv_oiio_read_rgba"));
    k.free = reinterpret_cast<Codec::FreeFn>(dlsym(h, "curv_oiio_free"));
    if (!k.encode || !k.can_write || !k.read || !k.free)
      k.error = "the image plugin libcurv_render_oiio.so is incomplete";
    return k;
  }();
  return c;
}

// OpenImageIO's name of a format.
const char* oiio_name(ImageFormat format) {
  switch (format) {
    case ImageFormat::png: return "png";
    case ImageFormat::jpeg: return "jpeg";
    case ImageFormat::tiff: return "tiff";
    case ImageFormat::exr: return "openexr";
  }
  return "png";
}

// Encodes the image in `format` and writes it atomically (`compression`: PNG's zlib level).
void write_encoded(const std::string& path, const Image& image, ImageFormat format,
                   int compression) {
  if (image.width <= 0 || image.height <= 0)
    throw OutputError(path + ": cannot write an empty image");
  if (image.rgba.size() != 4 * static_cast<size_t>(image.width) * image.height)
    throw OutputError(path + ": image buffer does not match its size");
  const Codec& c = codec();
  if (!c.encode) throw std::runtime_error(c.error);
  AtomicFile file(path);  // first: an output that cannot be created fails before the encoding
  char err[512] = {0};
  unsigned char* bytes = nullptr;
  size_t size = 0;
  if (!c.encode(oiio_name(format), image.width, image.height, image.rgba.data(), compression,
                &bytes, &size, err, sizeof err))
    throw OutputError(path + ": cannot encode " + std::string(name_of(format)) + ": " + err);
  struct Freer {
    const Codec& c;
    unsigned char* p;
    ~Freer() { c.free(p); }
  } freer{c, bytes};
  file.write(bytes, size);  // checked writes, fsync and rename, as every other output
  file.commit();
}

}  // namespace

bool preload_png_codec() { return codec().encode != nullptr; }

std::optional<ImageFormat> image_format_of(std::string_view path) {
  const size_t slash = path.rfind('/'), dot = path.rfind('.');
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash))
    return std::nullopt;
  std::string ext(path.substr(dot + 1));
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "png") return ImageFormat::png;
  if (ext == "jpg" || ext == "jpeg") return ImageFormat::jpeg;
  if (ext == "tif" || ext == "tiff") return ImageFormat::tiff;
  if (ext == "exr") return ImageFormat::exr;
  return std::nullopt;
}

std::string_view image_extensions() { return ".png, .jpg, .jpeg, .tif, .tiff, .exr"; }

std::string_view name_of(ImageFormat format) {
  switch (format) {
    case ImageFormat::png: return "PNG";
    case ImageFormat::jpeg: return "JPEG";
    case ImageFormat::tiff: return "TIFF";
    case ImageFormat::exr: return "OpenEXR";
  }
  return "PNG";
}

bool image_format_available(ImageFormat format) {
  const Codec& c = codec();
  if (!c.can_write) throw std::runtime_error(c.error);
  return c.can_write(oiio_name(format)) != 0;
}

void write_image(const std::string& path, const Image& image, ImageFormat format) {
  write_encoded(path, image, format, 6);
}

void write_png(const std::string& path, const Image& image, int compression) {
  write_encoded(path, image, ImageFormat::png, std::clamp(compression, 0, 9));
}

Image read_png(const std::string& path) {
  const Codec& c = codec();
  if (!c.read) throw std::runtime_error(c.error);
  int w = 0, h = 0;
  unsigned char* data = nullptr;
  char err[512] = {0};
  if (!c.read(path.c_str(), &w, &h, &data, err, sizeof err))
    throw InputError(path + ": cannot read image: " + err);
  Image img(w, h);
  std::copy(data, data + 4 * static_cast<size_t>(w) * h, img.rgba.begin());
  c.free(data);
  return img;
}

namespace {

// A 5x7 bitmap font drawn for this project: 7 rows per glyph, bit 4 is the leftmost column.
struct Glyph {
  char c;
  std::array<std::uint8_t, 7> rows;
};
constexpr Glyph kFont[] = {
    {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
    {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
    {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
    {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
    {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
    {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
    {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x0A, 0x04, 0x04, 0x04, 0x04}},
    {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'/', {0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10}},
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {' ', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},
};
constexpr std::array<std::uint8_t, 7> kUnknown = {0x1F, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1F};

const std::array<std::uint8_t, 7>& glyph(char ch) {
  const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  for (const Glyph& g : kFont)
    if (g.c == c) return g.rows;
  return kUnknown;
}

}  // namespace

int text_width(std::string_view text, int scale) {
  return text.empty() ? 0 : static_cast<int>(text.size()) * 6 * scale - scale;
}
int text_height(int scale) { return 7 * scale; }

void draw_text(Image& image, int x, int y, std::string_view text, int scale, Rgb color) {
  const std::uint8_t col[3] = {to_byte(color.r), to_byte(color.g), to_byte(color.b)};
  for (size_t k = 0; k < text.size(); ++k) {
    const auto& rows = glyph(text[k]);
    const int gx = x + static_cast<int>(k) * 6 * scale;
    for (int r = 0; r < 7; ++r)
      for (int cx = 0; cx < 5; ++cx) {
        if (!((rows[r] >> (4 - cx)) & 1)) continue;
        for (int sy = 0; sy < scale; ++sy)
          for (int sx = 0; sx < scale; ++sx) {
            const int px = gx + cx * scale + sx, py = y + r * scale + sy;
            if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
            std::uint8_t* p = image.pixel(px, py);
            p[0] = col[0], p[1] = col[1], p[2] = col[2], p[3] = 255;
          }
      }
  }
}

Image side_by_side(const std::vector<Image>& images, const std::vector<std::string>& labels,
                   int gap, int label_scale) {
  if (images.empty()) throw UsageError("side_by_side: no images");
  const int strip = text_height(label_scale) + 4 * label_scale;
  int w = 0, h = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    w += images[i].width + (i ? gap : 0);
    h = std::max(h, images[i].height);
  }
  Image sheet(w, h + strip);
  int x0 = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    const Image& im = images[i];
    for (int y = 0; y < im.height; ++y)
      std::copy(im.pixel(0, y), im.pixel(0, y) + 4 * im.width, sheet.pixel(x0, y + strip));
    if (i < labels.size()) {
      const int tw = text_width(labels[i], label_scale);
      draw_text(sheet, x0 + (im.width - tw) / 2, 2 * label_scale, labels[i], label_scale,
                {0, 0, 0});
    }
    x0 += im.width + gap;
  }
  return sheet;
}

}  // namespace curv::render
