#include "renders/image.h"

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <unordered_set>

#include "analyzer/command_files.h"
#include "analyzer/error.h"

namespace graspscore {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

[[noreturn]] void PngError(png_structp png, png_const_charp message) {
  auto* text = static_cast<std::string*>(png_get_error_ptr(png));
  if (text) *text = message;
  png_longjmp(png, 1);
}

void PngWarning(png_structp, png_const_charp) {}

}  // namespace

Image Image::Filled(int width, int height, std::array<std::uint8_t, 3> colour) {
  Image im;
  im.width = width;
  im.height = height;
  im.rgb.resize(3 * static_cast<size_t>(width) * static_cast<size_t>(height));
  for (size_t i = 0; i < im.rgb.size(); i += 3) std::copy(colour.begin(), colour.end(), &im.rgb[i]);
  return im;
}

std::array<std::uint8_t, 3> Image::At(int x, int y) const {
  const size_t i = 3 * (static_cast<size_t>(y) * static_cast<size_t>(width) + x);
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Image::Set(int x, int y, std::array<std::uint8_t, 3> colour) {
  const size_t i = 3 * (static_cast<size_t>(y) * static_cast<size_t>(width) + x);
  std::copy(colour.begin(), colour.end(), &rgb[i]);
}

int DistinctColours(const Image& image) {
  std::unordered_set<std::uint32_t> seen;
  for (size_t i = 0; i + 2 < image.rgb.size(); i += 3)
    seen.insert(static_cast<std::uint32_t>(image.rgb[i]) << 16 |
                static_cast<std::uint32_t>(image.rgb[i + 1]) << 8 | image.rgb[i + 2]);
  return static_cast<int>(seen.size());
}

void WritePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != 3 * static_cast<size_t>(image.width) * static_cast<size_t>(image.height))
    throw std::logic_error("WritePng: image of " + std::to_string(image.width) + "x" +
                           std::to_string(image.height) + " has " +
                           std::to_string(image.rgb.size()) + " bytes");
  ClaimOutput(path, "--out");
  FilePtr file(std::fopen(path.c_str(), "wb"));
  if (!file) ThrowInput(path, "", std::string("cannot write the image: ") + std::strerror(errno));
  std::string error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, PngError, PngWarning);
  if (!png) throw std::runtime_error("libpng: cannot create a write struct");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("libpng: cannot create an info struct");
  }
  std::vector<png_const_bytep> rows(static_cast<size_t>(image.height));
  for (int y = 0; y < image.height; ++y)
    rows[static_cast<size_t>(y)] = image.rgb.data() + 3 * static_cast<size_t>(y) * image.width;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    ThrowInput(path, "", "cannot write the image: " + error);
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 6);
  png_write_info(png, info);
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0)
    ThrowInput(path, "", std::string("cannot write the image: ") + std::strerror(errno));
}

Image ReadPng(const std::string& path) {
  RecordInput(path);
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) ThrowInput(path, "", std::string("cannot open the image: ") + std::strerror(errno));
  unsigned char signature[8] = {};
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0)
    ThrowInput(path, "", "not a PNG file");
  std::string error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, PngError, PngWarning);
  if (!png) throw std::runtime_error("libpng: cannot create a read struct");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::runtime_error("libpng: cannot create an info struct");
  }
  Image im;
  std::vector<png_bytep> rows;
  std::vector<std::uint8_t> rgba;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    ThrowInput(path, "", "cannot read the image: " + error);
  }
  png_init_io(png, file.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  // Normalise every colour type and depth to 8-bit RGBA.
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  im.width = static_cast<int>(png_get_image_width(png, info));
  im.height = static_cast<int>(png_get_image_height(png, info));
  rgba.resize(4 * static_cast<size_t>(im.width) * im.height);
  rows.resize(static_cast<size_t>(im.height));
  for (int y = 0; y < im.height; ++y)
    rows[static_cast<size_t>(y)] = rgba.data() + 4 * static_cast<size_t>(y) * im.width;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  im.rgb.resize(3 * static_cast<size_t>(im.width) * im.height);
  for (size_t p = 0; p < static_cast<size_t>(im.width) * im.height; ++p) {
    const unsigned a = rgba[4 * p + 3];
    for (int c = 0; c < 3; ++c)
      im.rgb[3 * p + c] = static_cast<std::uint8_t>((rgba[4 * p + c] * a + 255 * (255 - a) + 127) / 255);
  }
  return im;
}

Image HorizontalStrip(const std::vector<Image>& images, int gap_px,
                      std::array<std::uint8_t, 3> background) {
  int width = 0, height = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    width += images[i].width + (i > 0 ? gap_px : 0);
    height = std::max(height, images[i].height);
  }
  Image out = Image::Filled(width, height, background);
  int x0 = 0;
  for (const Image& im : images) {
    for (int y = 0; y < im.height; ++y)
      std::memcpy(&out.rgb[3 * (static_cast<size_t>(y) * width + x0)],
                  &im.rgb[3 * static_cast<size_t>(y) * im.width], 3 * static_cast<size_t>(im.width));
    x0 += im.width + gap_px;
  }
  return out;
}

}  // namespace graspscore
