#include "tests/results/report/png_image.h"

#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <unordered_map>

namespace stancesweep::test {

namespace {

std::uint32_t big_endian_32(const std::string& bytes, std::size_t at) {
  if (at + 4 > bytes.size()) throw std::runtime_error("PNG: truncated");
  auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + i])); };
  return byte(0) << 24 | byte(1) << 16 | byte(2) << 8 | byte(3);
}

struct Header {
  std::size_t width = 0, height = 0, channels = 0;
};

// The IHDR fields and the concatenated IDAT chunks.
Header read_chunks(const std::string& bytes, std::string& image_data) {
  const std::string signature = "\x89PNG\r\n\x1a\n";
  if (bytes.compare(0, signature.size(), signature) != 0) throw std::runtime_error("PNG: no PNG signature");
  Header h;
  for (std::size_t at = signature.size(); at + 8 <= bytes.size();) {
    std::size_t length = big_endian_32(bytes, at);
    std::string type = bytes.substr(at + 4, 4);
    if (at + 12 + length > bytes.size()) throw std::runtime_error("PNG: truncated chunk " + type);
    std::string body = bytes.substr(at + 8, length);
    if (type == "IHDR") {
      h.width = big_endian_32(body, 0);
      h.height = big_endian_32(body, 4);
      int depth = body[8], colour = body[9], interlace = body[12];
      if (depth != 8 || (colour != 2 && colour != 6) || interlace != 0)
        throw std::runtime_error("PNG: only 8-bit RGB/RGBA, not interlaced");
      h.channels = colour == 6 ? 4 : 3;
    } else if (type == "IDAT") {
      image_data += body;
    } else if (type == "IEND") {
      break;
    }
    at += 12 + length;  // length, type, data, CRC
  }
  if (h.channels == 0) throw std::runtime_error("PNG: no IHDR chunk");
  return h;
}

int paeth(int left, int up, int up_left) {
  int estimate = left + up - up_left;
  int to_left = std::abs(estimate - left), to_up = std::abs(estimate - up), to_up_left = std::abs(estimate - up_left);
  if (to_left <= to_up && to_left <= to_up_left) return left;
  return to_up <= to_up_left ? up : up_left;
}

// Undoes the per-row filters in place (PNG specification, section 9).
void unfilter(std::vector<unsigned char>& rows, const Header& h) {
  std::size_t stride = h.width * h.channels, bpp = h.channels;
  for (std::size_t y = 0; y < h.height; ++y) {
    unsigned char filter = rows[y * (stride + 1)];
    unsigned char* row = &rows[y * (stride + 1) + 1];
    const unsigned char* above = y > 0 ? &rows[(y - 1) * (stride + 1) + 1] : nullptr;
    if (filter > 4) throw std::runtime_error("PNG: unknown row filter");
    for (std::size_t i = 0; i < stride; ++i) {
      int left = i >= bpp ? row[i - bpp] : 0, up = above ? above[i] : 0, up_left = above && i >= bpp ? above[i - bpp] : 0;
      int predicted = filter == 0 ? 0 : filter == 1 ? left : filter == 2 ? up : filter == 3 ? (left + up) / 2 : paeth(left, up, up_left);
      row[i] = static_cast<unsigned char>(row[i] + predicted);
    }
  }
}

}  // namespace

RgbaImage decode_png(const std::string& bytes) {
  std::string compressed;
  Header h = read_chunks(bytes, compressed);
  std::vector<unsigned char> rows(h.height * (h.width * h.channels + 1));
  uLongf size = rows.size();
  if (uncompress(rows.data(), &size, reinterpret_cast<const Bytef*>(compressed.data()), compressed.size()) != Z_OK || size != rows.size())
    throw std::runtime_error("PNG: the image data does not inflate to the image's size");
  unfilter(rows, h);
  RgbaImage image{h.width, h.height, {}};
  image.pixels.reserve(h.width * h.height);
  for (std::size_t y = 0; y < h.height; ++y)
    for (std::size_t x = 0; x < h.width; ++x) {
      const unsigned char* p = &rows[y * (h.width * h.channels + 1) + 1 + x * h.channels];
      std::uint32_t alpha = h.channels == 4 ? p[3] : 0xFF;
      image.pixels.push_back(std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | alpha);
    }
  return image;
}

ImageContent image_content(const RgbaImage& image) {
  std::unordered_map<std::uint32_t, std::size_t> counts;
  for (std::uint32_t p : image.pixels) ++counts[p];
  std::size_t background = 0;
  for (const auto& [colour, count] : counts) background = std::max(background, count);
  double total = static_cast<double>(image.pixels.size());
  return {counts.size(), total > 0 ? 1.0 - static_cast<double>(background) / total : 0.0};
}

}  // namespace stancesweep::test
