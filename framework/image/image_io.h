#pragma once
// Writing images. The format follows the extension (.png, .jpg, .tif, .exr, ...): 8-bit for PNG
// and JPEG, 16-bit for TIFF, half float for EXR. Written to a temporary name and renamed, so a
// failed write never replaces a good file.
#include <filesystem>
#include <string>

#include "framework/image/image.h"

namespace lp {

// `image` has 1, 3 or 4 channels with values in [0, 1] (clamped on write). Throws InputError if
// the extension names no format OpenImageIO can write, OutputError (naming `path` and the
// reason) if the file cannot be written, std::runtime_error if encoding fails.
void write_image(const std::filesystem::path& path, const Image& image);

// The image as 8-bit PNG bytes in memory (the studio serves them); same checks as write_image.
std::string encode_png(const Image& image);

}  // namespace lp
