#pragma once
// Test images made on the spot (no binary files in the repository): written with OpenImageIO,
// or, for what OpenImageIO cannot write (palette PNGs, impossible headers), PNG bytes built by
// hand with zlib.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/typedesc.h>

namespace lp::test {

// Writes w x h x channels float values (interleaved) to `path`, stored as `stored` in the format
// the extension names. Colour is stored as given even with alpha (unassociated).
void write_pixels(const std::filesystem::path& path, int w, int h, int channels, const std::vector<float>& values,
                  OIIO::TypeDesc stored = OIIO::TypeUInt8, int orientation = 1);

struct PngHeader {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint8_t bit_depth = 8;
  std::uint8_t colour_type = 0;  // 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
};

// A PNG from raw scanlines (each row's bytes without the filter byte, which is added as 0).
// `palette` is the PLTE payload (3 bytes per entry), `transparency` the tRNS payload; both optional.
std::string make_png(const PngHeader& header, const std::vector<std::string>& rows, const std::string& palette = {},
                     const std::string& transparency = {});

// An uncompressed 8-bit TIFF header (one strip) for a width x height x channels image, with no
// pixel data after it: tests of caps that must act on the header alone.
std::string make_tiff_header(std::uint32_t width, std::uint32_t height, std::uint16_t channels);

std::string read_bytes(const std::filesystem::path& path);
void write_bytes(const std::filesystem::path& path, const std::string& bytes);

}  // namespace lp::test
