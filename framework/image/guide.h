#pragma once
// Guide images: the artist's grey lighting plan, read with OpenImageIO from any format it knows
// (PNG, JPEG, TIFF, EXR, ...; 8/16-bit, half, float; grey, RGB, RGBA, palette), reduced to one
// grey value V in [0, 1] per pixel, turned upright by its Orientation metadata, and resampled to the render size with a
// filtered resize.
#include <cstdint>
#include <filesystem>
#include <string>

#include "framework/image/image.h"

namespace lp {

// Where V comes from. Luminance uses Rec. 709 weights on the stored (encoded) values, because
// the artist's grey levels are what the paper compares; Alpha reads the transparent layer the
// paper's artist drew the plan on.
enum class GuideChannel { Luminance, Red, Green, Blue, Alpha };

// What to do when the guide's aspect ratio differs from the render size's.
enum class AspectPolicy {
  Refuse,   // error naming both sizes (the default: never distort the artist's plan silently)
  Stretch,  // resize each axis independently
  Crop,     // scale to cover the render size, centre-crop the excess
  Pad,      // scale to fit inside the render size, pad with black (V = 0)
};

struct GuideOptions {
  GuideChannel channel = GuideChannel::Luminance;
  bool invert = false;  // V -> 1 - V, after channel selection
  AspectPolicy aspect = AspectPolicy::Refuse;
  int max_side = 16384;         // larger images are refused before decoding
  std::uint64_t max_bytes = 0;  // so are images that would take more to read (0: the memory budget)
};

// Parses "luminance", "red", "green", "blue", "alpha" (InputError naming `source` otherwise).
GuideChannel parse_guide_channel(const std::string& name, const std::string& source);
// Parses "refuse", "stretch", "crop", "pad".
AspectPolicy parse_aspect_policy(const std::string& name, const std::string& source);

struct ImageSize {
  int width = 0;
  int height = 0;
};

// Reads only the header: the size as displayed (after the file's Orientation metadata, which
// load_guide also applies), after the same checks as load_guide.
ImageSize probe_image_size(const std::filesystem::path& path, int max_side = 16384, std::uint64_t max_bytes = 0);
// The same for an image in memory (an upload); `name` stands for the file in messages.
ImageSize probe_image_bytes(const std::string& bytes, const std::string& name, int max_side = 16384,
                            std::uint64_t max_bytes = 0);

// Loads a guide at the given render size: a 1-channel Image of width x height, V in [0, 1].
// Any problem with the file is an InputError "<path>: <what>".
Image load_guide(const std::filesystem::path& path, int width, int height, const GuideOptions& options = {});

// Loads a guide at its stored size (no resampling).
Image load_guide_native(const std::filesystem::path& path, const GuideOptions& options = {});

// A guide from pixels in memory (the Python module's arrays): `channels` interleaved float values
// per pixel, row-major, `alpha_channel` the alpha's index or -1; reduced as a file's pixels are,
// then fitted to out_width x out_height. `name` stands for the file in messages.
Image guide_from_pixels(const float* pixels, int width, int height, int channels, int alpha_channel, int out_width,
                        int out_height, const GuideOptions& options, const std::string& name);

// The same from bytes in memory (fuzzing, tests); `name` stands for the file in messages.
Image decode_guide(const std::string& bytes, const std::string& name, const GuideOptions& options = {});

}  // namespace lp
