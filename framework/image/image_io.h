#pragma once
// Writing images. The format follows the extension (.png, .jpg, .tif, .exr, ...): 8-bit for PNG
// and JPEG, 16-bit for TIFF, half float for EXR. Written to a temporary name and renamed, so a
// failed write never replaces a good file.
//
// Colour: PNG, JPEG and TIFF files hold sRGB display values and say so (oiio:ColorSpace "sRGB",
// which OpenImageIO 2.4 writes as PNG's sRGB, gAMA and cHRM chunks and as TIFF's and JPEG's Exif
// ColorSpace = 1); EXR files hold linear light, unclamped, and say so (oiio:ColorSpace "Linear"
// and the EXR chromaticities of BT.709 / sRGB with a D65 white). `values` says what the image's
// numbers are; they are encoded or decoded to what the format holds. Alpha is never encoded.
#include <filesystem>
#include <string>

#include "framework/image/colour.h"
#include "framework/image/image.h"

namespace lp {

// `image` has 1, 3 or 4 channels. Display values are clamped to [0, 1]; linear values are clamped
// to [0, 1] only where they are encoded for an 8- or 16-bit format (NaN is written as 0). Throws
// InputError if the extension names no format OpenImageIO can write, OutputError (naming `path`
// and the reason) if the file cannot be written, std::runtime_error if encoding fails.
void write_image(const std::filesystem::path& path, const Image& image, ColourSpace values = ColourSpace::Srgb);

// The image as 8-bit PNG bytes in memory (the studio serves them); same checks as write_image.
std::string encode_png(const Image& image, ColourSpace values = ColourSpace::Srgb);

}  // namespace lp
