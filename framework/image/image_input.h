#pragma once
// Internal to framework/image: opens an image with OpenImageIO from a file or from memory, checks
// its header against the caps before any pixel is decoded, and reads the pixels as float. The file
// and memory paths share everything after opening, so fuzzing the memory path tests the file path.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "framework/image/guide.h"

namespace lp::detail {

// What reading a guide costs per pixel beyond its stored bytes: up to three channels as float,
// the grey image and its upright copy. An image whose stored pixels (some readers, PNG among them,
// decode the whole image at once) plus these exceed the memory budget is refused from its header.
inline constexpr std::uint64_t kGuideBytesPerPixel = 3 * sizeof(float) + 2 * sizeof(float);

// An opened image positioned at subimage 0, its header already checked. Keeps the memory proxy
// alive as long as the reader that uses it.
class OpenedImage {
 public:
  // `max_bytes`: what decoding may take (0: the memory budget).
  static OpenedImage open_file(const std::filesystem::path& path, int max_side, std::uint64_t max_bytes);
  static OpenedImage open_memory(const std::string& bytes, const std::string& name, int max_side,
                                 std::uint64_t max_bytes);

  const OIIO::ImageSpec& spec() const { return input_->spec(); }
  // The stored "Orientation" metadata (1..8, EXIF numbering; 1 when absent or out of range).
  int orientation() const;
  // The size as displayed, after orientation: what the artist sees and what load_guide returns.
  ImageSize display_size() const;
  const std::string& name() const { return name_; }
  // Reads channels [chbegin, chend) of subimage 0 as float, interleaved. InputError on any
  // decoding problem (truncated or corrupt data is an error, never a partial image).
  std::vector<float> read_channels(int chbegin, int chend);

  OpenedImage(OpenedImage&&) noexcept = default;
  ~OpenedImage();

 private:
  OpenedImage() = default;
  void check_header(int max_side, std::uint64_t max_bytes) const;

  std::string name_;
  std::unique_ptr<OIIO::Filesystem::IOMemReader> proxy_;
  std::unique_ptr<OIIO::ImageInput> input_;
};

// OpenImageIO's messages can span lines; an error line must not.
std::string one_line(std::string text);

}  // namespace lp::detail
