#pragma once
//! \file
//! 8-bit RGBA images, PNG, JPEG, TIFF and OpenEXR output through OpenImageIO (atomic: a temporary
//! file in the destination's directory renamed over it), PNG input for tests, side-by-side sheets
//! with labels drawn in a small built-in bitmap font (no font files needed).
#include "curv/export.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace curv::render {

struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;  //!< in [0, 1]
};

//! Rows top to bottom, 4 bytes per pixel (R, G, B, A).
struct CURV_API Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;

  Image() = default;
  //! A width x height image filled with `fill` (opaque).
  Image(int w, int h, Rgb fill = {1.0, 1.0, 1.0});
  std::uint8_t* pixel(int x, int y) {
    return rgba.data() + 4 * (static_cast<size_t>(y) * width + x);
  }
  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + 4 * (static_cast<size_t>(y) * width + x);
  }
};

//! Converts a [0, 1] value to a byte (rounded, clamped).
CURV_API std::uint8_t to_byte(double v);

//! Writes an RGBA PNG atomically. `compression` is zlib's level (0-9; OpenImageIO's default is 6).
//! \throw OutputError if the file cannot be written.
CURV_API void write_png(const std::string& path, const Image& image, int compression = 6);

//! The raster formats write_image writes.
enum class ImageFormat : std::uint8_t { png, jpeg, tiff, exr };

//! The format a file name asks for by its extension, case-insensitive: .png, .jpg or .jpeg,
//! .tif or .tiff, .exr; nullopt for any other name (or none).
CURV_API std::optional<ImageFormat> image_format_of(std::string_view path);

//! The extensions image_format_of accepts, for messages: ".png, .jpg, .jpeg, .tif, .tiff, .exr".
CURV_API std::string_view image_extensions();

//! "PNG", "JPEG", "TIFF", "OpenEXR".
CURV_API std::string_view name_of(ImageFormat format);

//! Whether the OpenImageIO the plugin links has a writer for `format` (loads the plugin, see
//! preload_png_codec). \throw std::runtime_error when the plugin is unusable.
CURV_API bool image_format_available(ImageFormat format);

//! Writes the image atomically in `format`: PNG and TIFF (deflate) as RGBA8; JPEG (quality 95) as
//! RGB composed over white, JPEG having no alpha; OpenEXR as half RGBA in linear light (the
//! image's sRGB values linearised). \throw OutputError if it cannot be encoded or written.
CURV_API void write_image(const std::string& path, const Image& image, ImageFormat format);

//! Reads a PNG (any channel count; converted to RGBA8). \throw InputError if it cannot be read.
CURV_API Image read_png(const std::string& path);

//! PNG goes through OpenImageIO in a plugin (libcurv_render_oiio.so, beside this library) loaded
//! on first use, because loading OpenImageIO's dependencies costs ~0.5 s of CPU. Calling this
//! early (e.g. on a thread while curvature is estimated) takes that cost off the critical path.
//! Thread-safe; returns whether the plugin is usable. write_png/read_png throw
//! std::runtime_error when it is not.
CURV_API bool preload_png_codec();

//! Width in pixels of `text` in the built-in 5x7 font at integer `scale` (6 x scale per glyph).
CURV_API int text_width(std::string_view text, int scale);
//! Height in pixels of one line of text: 7 x scale.
CURV_API int text_height(int scale);
//! Draws `text` with its top-left corner at (x, y). Letters are drawn in capitals; characters
//! without a glyph are drawn as a small box. Clipped at the image's border.
CURV_API void draw_text(Image& image, int x, int y, std::string_view text, int scale, Rgb color);

//! Places the images side by side (left to right, top-aligned, `gap` pixels apart, white
//! background) with each label centred in a strip above its image.
CURV_API Image side_by_side(const std::vector<Image>& images,
                            const std::vector<std::string>& labels, int gap = 8,
                            int label_scale = 2);

}  // namespace curv::render
