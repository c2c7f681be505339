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
