#include "framework/post/frame_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "framework/core/error.h"
#include "framework/image/image_io.h"

namespace lp {

namespace fs = std::filesystem;

fs::path FrameWriter::path_for(long long index) const {
  char number[32];
  std::snprintf(number, sizeof number, "%04lld", s_.start_number + index);
  return s_.folder / (s_.name + "." + number + s_.extension);
}

long long FrameWriter::index_of(const fs::path& file) const {
  const std::string name = file.filename().string(), head = s_.name + ".";
  if (name.size() <= head.size() + s_.extension.size() || name.rfind(head, 0) != 0 ||
      name.compare(name.size() - s_.extension.size(), s_.extension.size(), s_.extension) != 0)
    return -1;
  const std::string digits = name.substr(head.size(), name.size() - head.size() - s_.extension.size());
  if (digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  const long long index = std::stoll(digits) - s_.start_number;
  return index >= 0 && path_for(index).filename() == file.filename() ? index : -1;
}

std::string FrameWriter::printf_pattern() const { return (s_.folder / (s_.name + ".%04d" + s_.extension)).string(); }

void FrameWriter::write(long long index, const Image& frame) const {
  write_image(path_for(index), frame, ColourSpace::Linear);
}

}  // namespace lp
