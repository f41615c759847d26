#pragma once
// A minimal PNG reader for the replay screenshot check: 8-bit RGB or RGBA, not
// interlaced (what Chromium writes), inflated with zlib and unfiltered.
#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace romrl::test {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width × height × 3
};

inline Image readPng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("readPng: cannot read " + path);
  const std::vector<std::uint8_t> f((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const std::uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (f.size() < 8 || !std::equal(sig, sig + 8, f.begin())) throw std::runtime_error("readPng: not a PNG: " + path);
  auto be32 = [&](std::size_t i) {
    return std::uint32_t(f[i]) << 24 | std::uint32_t(f[i + 1]) << 16 | std::uint32_t(f[i + 2]) << 8 | f[i + 3];
  };
  Image img;
  int depth = 0, type = 0, interlace = 0;
  std::vector<std::uint8_t> z;
  for (std::size_t i = 8; i + 12 <= f.size();) {
    const std::size_t n = be32(i);
    const std::string tag(f.begin() + long(i) + 4, f.begin() + long(i) + 8);
    if (i + 12 + n > f.size()) throw std::runtime_error("readPng: truncated chunk " + tag);
    const std::uint8_t* d = f.data() + i + 8;
    if (tag == "IHDR") {
      img.width = int(be32(i + 8));
      img.height = int(be32(i + 12));
      depth = d[8], type = d[9], interlace = d[12];
    } else if (tag == "IDAT") {
      z.insert(z.end(), d, d + n);
    } else if (tag == "IEND") {
      break;
    }
    i += 12 + n;
  }
  if (depth != 8 || (type != 2 && type != 6) || interlace != 0 || img.width <= 0 || img.height <= 0)
    throw std::runtime_error("readPng: only 8-bit RGB/RGBA non-interlaced PNGs are read");
  const int bpp = type == 6 ? 4 : 3;
  const std::size_t stride = std::size_t(img.width) * bpp;
  std::vector<std::uint8_t> raw((stride + 1) * std::size_t(img.height));
  uLongf rawSize = uLongf(raw.size());
  if (uncompress(raw.data(), &rawSize, z.data(), uLong(z.size())) != Z_OK || rawSize != raw.size())
    throw std::runtime_error("readPng: the image data does not inflate to its size");
  std::vector<std::uint8_t> px(stride * std::size_t(img.height));
  for (int y = 0; y < img.height; ++y) {
    const std::uint8_t filter = raw[std::size_t(y) * (stride + 1)];
    const std::uint8_t* src = &raw[std::size_t(y) * (stride + 1) + 1];
    std::uint8_t* row = &px[std::size_t(y) * stride];
    const std::uint8_t* prev = y > 0 ? row - stride : nullptr;
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= std::size_t(bpp) ? row[x - bpp] : 0, b = prev ? prev[x] : 0,
                c = prev && x >= std::size_t(bpp) ? prev[x - bpp] : 0;
      int pred = 0;
      switch (filter) {
        case 0: pred = 0; break;
        case 1: pred = a; break;
        case 2: pred = b; break;
        case 3: pred = (a + b) / 2; break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          pred = pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
          break;
        }
        default: throw std::runtime_error("readPng: bad filter type");
      }
      row[x] = std::uint8_t(src[x] + pred);
    }
  }
  img.rgb.resize(std::size_t(img.width) * std::size_t(img.height) * 3);
  for (std::size_t p = 0; p < std::size_t(img.width) * std::size_t(img.height); ++p)
    for (int k = 0; k < 3; ++k) img.rgb[p * 3 + std::size_t(k)] = px[p * std::size_t(bpp) + std::size_t(k)];
  return img;
}

}  // namespace romrl::test
