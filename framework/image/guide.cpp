#include "framework/image/guide.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/image/guide_resample.h"
#include "framework/image/image_input.h"

namespace lp {

namespace fs = std::filesystem;
using detail::OpenedImage;

GuideChannel parse_guide_channel(const std::string& name, const std::string& source) {
  if (name == "luminance") return GuideChannel::Luminance;
  if (name == "red") return GuideChannel::Red;
  if (name == "green") return GuideChannel::Green;
  if (name == "blue") return GuideChannel::Blue;
  if (name == "alpha") return GuideChannel::Alpha;
  fail_input(
      source,
      "\"" + name + "\" is not a guide channel; expected \"luminance\", \"red\", \"green\", \"blue\" or \"alpha\"");
}

AspectPolicy parse_aspect_policy(const std::string& name, const std::string& source) {
  if (name == "refuse") return AspectPolicy::Refuse;
  if (name == "stretch") return AspectPolicy::Stretch;
  if (name == "crop") return AspectPolicy::Crop;
  if (name == "pad") return AspectPolicy::Pad;
  fail_input(source, "\"" + name + "\" is not an aspect policy; expected \"refuse\", \"stretch\", \"crop\" or \"pad\"");
}

namespace {

float unit(float v) { return std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f); }

std::string channel_list(const OIIO::ImageSpec& s) {
  std::string out;
  for (int c = 0; c < s.nchannels; ++c) {
    if (c) out += ",";
    out += std::string(s.channel_name(c));
  }
  return out;
}

// Applies EXIF/TIFF orientation, so a guide exported from a phone or camera is upright.
Image reorient(Image im, int orientation, const std::string& name) {
  if (orientation == 1) return im;
  OIIO::ImageSpec spec(im.width, im.height, 1, OIIO::TypeFloat);
  spec.attribute("Orientation", orientation);
  const OIIO::ImageBuf src(spec, im.data.data());
  const OIIO::ImageBuf dst = OIIO::ImageBufAlgo::reorient(src);
  const OIIO::ROI roi = dst.roi();
  Image out(roi.width(), roi.height(), 1);
  if (dst.has_error() || !dst.get_pixels(roi, OIIO::TypeFloat, out.data.data())) {
    throw std::runtime_error(name + ": applying the image's orientation failed: " + detail::one_line(dst.geterror()));
  }
  return out;
}

// Which stored channels make V: [begin, end) and whether they are weighed into luminance.
struct ChannelPick {
  int begin = 0, end = 1;
  bool luminance = false;
};

ChannelPick pick_channels(int nchannels, int alpha_channel, GuideChannel choice, const std::string& name,
                          const std::string& channels) {
  // Grey and grey+alpha images have one colour channel: every colour choice reads it.
  const bool colour = nchannels >= 3;
  const bool luminance = choice == GuideChannel::Luminance && colour;
  int channel = 0;
  switch (choice) {
    case GuideChannel::Luminance:
      channel = 0;
      break;
    case GuideChannel::Red:
      channel = 0;
      break;
    case GuideChannel::Green:
      channel = colour ? 1 : 0;
      break;
    case GuideChannel::Blue:
      channel = colour ? 2 : 0;
      break;
    case GuideChannel::Alpha:
      if (alpha_channel < 0 || alpha_channel >= nchannels) {
        fail_input(name, "has no alpha channel (channels " + channels + "), but the guide asks for channel \"alpha\"");
      }
      channel = alpha_channel;
      break;
  }
  return luminance ? ChannelPick{0, 3, true} : ChannelPick{channel, channel + 1, false};
}

// V from the picked channels, `stride` values apart per pixel (`raw` points at the first picked).
Image grey_from(const float* raw, std::size_t stride, int width, int height, bool luminance, bool invert) {
  Image out(width, height, 1);
  if (luminance) {
    for (std::size_t i = 0, n = out.data.size(); i < n; ++i) {
      const float* p = raw + stride * i;
      // Clamp first: an EXR's out-of-range red must not be cancelled by a negative blue.
      // Double keeps r = g = b = v giving exactly v.
      const double y = 0.2126 * unit(p[0]) + 0.7152 * unit(p[1]) + 0.0722 * unit(p[2]);
      out.data[i] = unit(float(y));
    }
  } else {
    for (std::size_t i = 0, n = out.data.size(); i < n; ++i) out.data[i] = unit(raw[stride * i]);
  }
  if (invert) {
    for (float& v : out.data) v = 1.0f - v;
  }
  return out;
}

Image read_guide(OpenedImage& img, const GuideOptions& options) {
  const OIIO::ImageSpec& s = img.spec();
  const ChannelPick pick = pick_channels(s.nchannels, s.alpha_channel, options.channel, img.name(), channel_list(s));
  const std::vector<float> raw = img.read_channels(pick.begin, pick.end);
  Image out = grey_from(raw.data(), static_cast<std::size_t>(pick.end - pick.begin), s.width, s.height, pick.luminance,
                        options.invert);
  return reorient(std::move(out), img.orientation(), img.name());
}

void check_render_size(int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("load_guide: the render size must be positive");
}

}  // namespace

ImageSize probe_image_size(const fs::path& path, int max_side, std::uint64_t max_bytes) {
  OpenedImage img = OpenedImage::open_file(path, max_side, max_bytes);
  return img.display_size();
}

ImageSize probe_image_bytes(const std::string& bytes, const std::string& name, int max_side, std::uint64_t max_bytes) {
  OpenedImage img = OpenedImage::open_memory(bytes, name, max_side, max_bytes);
  return img.display_size();
}

Image load_guide_native(const fs::path& path, const GuideOptions& options) {
  const Activity reading("reading the image " + path.string());
  OpenedImage img = OpenedImage::open_file(path, options.max_side, options.max_bytes);
  return read_guide(img, options);
}

Image load_guide(const fs::path& path, int width, int height, const GuideOptions& options) {
  const Activity reading("reading the guide " + path.string());
  check_render_size(width, height);
  OpenedImage img = OpenedImage::open_file(path, options.max_side, options.max_bytes);
  const ImageSize shown = img.display_size();
  detail::check_aspect(shown.width, shown.height, width, height, options.aspect, img.name());
  return detail::fit_guide(read_guide(img, options), width, height, options.aspect, img.name());
}

Image guide_from_pixels(const float* pixels, int width, int height, int channels, int alpha_channel, int out_width,
                        int out_height, const GuideOptions& options, const std::string& name) {
  if (width < 1 || height < 1 || channels < 1 || std::max(width, height) > options.max_side)
    fail_input(name, std::to_string(width) + "x" + std::to_string(height) + "x" + std::to_string(channels) +
                         ": expected a size of 1 to " + std::to_string(options.max_side) +
                         " pixels per side and 1 or more channels");
  check_render_size(out_width, out_height);
  // Named as a file's would be: Y (grey), Y,A or R,G,B(,A).
  std::string list;
  for (int c = 0; c < channels; ++c)
    list += std::string(c ? "," : "") + (c == alpha_channel ? "A"
                                         : channels < 3     ? "Y"
                                         : c < 3            ? "RGB"[c] + std::string()
                                                            : "?");
  const ChannelPick pick = pick_channels(channels, alpha_channel, options.channel, name, list);
  detail::check_aspect(width, height, out_width, out_height, options.aspect, name);
  Image grey =
      grey_from(pixels + pick.begin, static_cast<std::size_t>(channels), width, height, pick.luminance, options.invert);
  return detail::fit_guide(std::move(grey), out_width, out_height, options.aspect, name);
}

Image decode_guide(const std::string& bytes, const std::string& name, const GuideOptions& options) {
  OpenedImage img = OpenedImage::open_memory(bytes, name, options.max_side, options.max_bytes);
  return read_guide(img, options);
}

}  // namespace lp
