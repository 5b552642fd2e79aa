#pragma once
// Decodes the PNG files headless Chromium writes (8-bit RGB or RGBA, not
// interlaced; PNG specification, ISO/IEC 15948) into pixels, so a test can
// see what a screenshot shows. zlib inflates the image data.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace stancesweep::test {

struct RgbaImage {
  std::size_t width = 0, height = 0;
  std::vector<std::uint32_t> pixels;  // row-major, 0xRRGGBBAA
};

// std::runtime_error for anything else (another bit depth, palette, interlace, damage).
RgbaImage decode_png(const std::string& bytes);

// What a screenshot shows: how many distinct colours, and the share of pixels
// that differ from the most common one (the background).
struct ImageContent {
  std::size_t distinct_colours = 0;
  double foreground_fraction = 0.0;
};
ImageContent image_content(const RgbaImage& image);

}  // namespace stancesweep::test
