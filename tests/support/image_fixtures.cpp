#include "tests/support/image_fixtures.h"

#include <zlib.h>

#include <fstream>
#include <iterator>
#include <stdexcept>

#include <OpenImageIO/imageio.h>

namespace lp::test {

namespace fs = std::filesystem;

void write_pixels(const fs::path& path, int w, int h, int channels, const std::vector<float>& values,
                  OIIO::TypeDesc stored, int orientation) {
  if (values.size() != std::size_t(w) * h * channels) throw std::invalid_argument("write_pixels: wrong value count");
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) throw std::runtime_error("write_pixels: no writer for " + path.string() + ": " + OIIO::geterror());
  OIIO::ImageSpec spec(w, h, channels, stored);
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (orientation != 1) spec.attribute("Orientation", orientation);
  if (!out->open(path.string(), spec) || !out->write_image(OIIO::TypeFloat, values.data()) || !out->close()) {
    throw std::runtime_error("write_pixels: " + path.string() + ": " + out->geterror());
  }
}

namespace {

void put_u32(std::string& s, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) s.push_back(char((v >> shift) & 0xff));
}

void put_chunk(std::string& png, const char* type, const std::string& data) {
  put_u32(png, std::uint32_t(data.size()));
  const std::string body = std::string(type, 4) + data;
  png += body;
  put_u32(png, std::uint32_t(crc32(0, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()))));
}

}  // namespace

std::string make_png(const PngHeader& header, const std::vector<std::string>& rows, const std::string& palette,
                     const std::string& transparency) {
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put_u32(ihdr, header.width);
  put_u32(ihdr, header.height);
  ihdr.push_back(char(header.bit_depth));
  ihdr.push_back(char(header.colour_type));
  ihdr.append(3, '\0');  // deflate, adaptive filtering, no interlace
  put_chunk(png, "IHDR", ihdr);
  if (!palette.empty()) put_chunk(png, "PLTE", palette);
  if (!transparency.empty()) put_chunk(png, "tRNS", transparency);

  std::string raw;
  for (const std::string& row : rows) {
    raw.push_back('\0');
    raw += row;
  }
  uLongf size = compressBound(uLong(raw.size()));
  std::string packed(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
                uLong(raw.size()), 9) != Z_OK) {
    throw std::runtime_error("make_png: zlib failed");
  }
  packed.resize(size);
  put_chunk(png, "IDAT", packed);
  put_chunk(png, "IEND", "");
  return png;
}

std::string make_tiff_header(std::uint32_t width, std::uint32_t height, std::uint16_t channels) {
  auto u16 = [](std::string& s, std::uint32_t v) {
    s.push_back(char(v & 0xff));
    s.push_back(char((v >> 8) & 0xff));
  };
  auto u32 = [&](std::string& s, std::uint32_t v) {
    u16(s, v & 0xffff);
    u16(s, v >> 16);
  };
  constexpr std::uint16_t kShort = 3, kLong = 4;
  constexpr std::uint32_t kEntries = 11;
  const std::uint32_t bits_at = 8 + 2 + kEntries * 12 + 4;  // BitsPerSample array after the IFD
  const std::uint32_t data_at = bits_at + 2 * channels;
  std::string t("II*\0", 4);
  u32(t, 8);
  u16(t, kEntries);
  auto entry = [&](std::uint16_t tag, std::uint16_t type, std::uint32_t count, std::uint32_t value) {
    u16(t, tag);
    u16(t, type);
    u32(t, count);
    u32(t, value);  // little-endian: an inline SHORT sits in the low bytes
  };
  entry(256, kLong, 1, width);
  entry(257, kLong, 1, height);
  entry(258, kShort, channels, channels > 2 ? bits_at : 8 | (8u << 16));
  entry(259, kShort, 1, 1);                      // no compression
  entry(262, kShort, 1, channels >= 3 ? 2 : 1);  // RGB or min-is-black
  entry(273, kLong, 1, data_at);                 // the strip (absent)
  entry(277, kShort, 1, channels);
  entry(278, kLong, 1, height);
  entry(279, kLong, 1, std::uint32_t(std::uint64_t(width) * height * channels));
  entry(284, kShort, 1, 1);  // interleaved
  const std::uint16_t extra = channels > 3 ? channels - 3 : (channels == 2 ? 1 : 0);
  entry(338, kShort, extra, 0);  // unspecified extra samples (<= 2 inline)
  u32(t, 0);
  for (std::uint16_t c = 0; c < channels; ++c) u16(t, 8);
  return t;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("read_bytes: cannot open " + path.string());
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), std::streamsize(bytes.size()));
  if (!f) throw std::runtime_error("write_bytes: cannot write " + path.string());
}

}  // namespace lp::test
