#pragma once
// Image sequences DIR/name.%04d.ext (more digits once the numbers need them). Each frame goes
// through lp::write_image, which writes a temporary and renames it, so a stopped or failed run
// leaves only whole frames. write() is safe to call from several threads for different frames.
// Frames are linear light: EXR keeps them so, PNG and TIFF get sRGB display values (image_io.h).
#include <filesystem>
#include <string>

#include "framework/image/image.h"

namespace lp {

struct SequenceSettings {
  std::filesystem::path folder;
  std::string name = "frame";
  std::string extension = ".png";
  int start_number = 1;
};

class FrameWriter {
 public:
  explicit FrameWriter(SequenceSettings settings) : s_(std::move(settings)) {}

  // The file frame `index` (0-based) goes to.
  std::filesystem::path path_for(long long index) const;
  // The 0-based index of the frame that would be written over `file` (by its name: DIR/name.N.ext
  // with N from start_number on), or -1 if none would.
  long long index_of(const std::filesystem::path& file) const;
  // The printf-style pattern ffmpeg reads the sequence with: DIR/name.%04d.ext
  std::string printf_pattern() const;
  void write(long long index, const Image& frame) const;
  const SequenceSettings& settings() const { return s_; }

 private:
  SequenceSettings s_;
};

}  // namespace lp
