// RGB images and their PNG files (libpng).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace graspscore {

// An 8-bit RGB image, rows from the top, 3 bytes per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // size 3 · width · height

  // A width × height image filled with one colour.
  static Image Filled(int width, int height, std::array<std::uint8_t, 3> colour);

  // The pixel at column x, row y (from the top); both must be inside the image.
  std::array<std::uint8_t, 3> At(int x, int y) const;

  // Sets the pixel at column x, row y (from the top).
  void Set(int x, int y, std::array<std::uint8_t, 3> colour);
};

// Number of distinct colours in an image.
int DistinctColours(const Image& image);

// Writes an image as an 8-bit RGB PNG (no timestamp, so equal images give equal files).
// Throws InputError naming the path when the file cannot be written.
void WritePng(const std::string& path, const Image& image);

// Reads a PNG file (any bit depth and colour type) as 8-bit RGB, compositing alpha over
// white. Throws InputError naming the path when the file is missing or not a PNG.
Image ReadPng(const std::string& path);

// Places images side by side with `gap_px` columns of `background` between them, all rows
// top-aligned; shorter images are padded with `background`.
Image HorizontalStrip(const std::vector<Image>& images, int gap_px,
                      std::array<std::uint8_t, 3> background);

}  // namespace graspscore
