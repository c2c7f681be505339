#include "framework/image/image_io.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "framework/core/error.h"
#include "framework/core/output_file.h"
#include "framework/image/image_input.h"

namespace lp {

namespace fs = std::filesystem;

namespace {

OIIO::TypeDesc storage_type(const std::string& format) {
  if (format == "tiff") return OIIO::TypeUInt16;
  if (format == "openexr") return OIIO::TypeHalf;
  return OIIO::TypeUInt8;  // PNG, JPEG and the rest of the 8-bit formats
}

OIIO::ImageSpec output_spec(const Image& image, const std::string& format) {
  OIIO::ImageSpec spec(image.width, image.height, image.channels, storage_type(format));
  if (image.channels == 1) {
    spec.channelnames = {"Y"};
  } else {
    spec.channelnames = {"R", "G", "B"};
    if (image.channels == 4) spec.channelnames.push_back("A");
  }
  spec.alpha_channel = image.channels == 4 ? 3 : -1;
  // Colour is written as given: without this, the PNG writer would divide it by alpha.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (format == "jpeg") spec.attribute("Compression", "jpeg:95");
  if (format == "openexr") {
    spec.attribute("oiio:ColorSpace", "Linear");
    // x, y of the red, green and blue primaries and of the white point: BT.709 (= sRGB), D65.
    static const float bt709[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), bt709);
  } else {
    spec.attribute("oiio:ColorSpace", "sRGB");
  }
  return spec;
}

// The numbers the format stores: linear light for EXR (unclamped), display values otherwise.
std::vector<float> stored_values(const Image& image, const std::string& format, ColourSpace values) {
  const bool linear_file = format == "openexr";
  // 8-bit formats take the table's exact codes (what the video gets too), cheaper than pow.
  const bool eight_bit = storage_type(format) == OIIO::TypeUInt8;
  std::vector<float> out(image.data.size());
  const int nc = image.channels;
  for (std::size_t i = 0; i < image.data.size(); ++i) {
    const float v = std::isnan(image.data[i]) ? 0.0f : image.data[i];
    const bool alpha = nc == 4 && i % 4 == 3;
    if (alpha) out[i] = std::clamp(v, 0.0f, 1.0f);
    else if (values == ColourSpace::Linear)
      out[i] = linear_file ? v : eight_bit ? linear_to_srgb8(v) / 255.0f : linear_to_srgb(v);
    else out[i] = linear_file ? srgb_to_linear(v) : std::clamp(v, 0.0f, 1.0f);
  }
  return out;
}

}  // namespace

void write_image(const fs::path& path, const Image& image, ColourSpace values) {
  if (image.width <= 0 || image.height <= 0 || (image.channels != 1 && image.channels != 3 && image.channels != 4) ||
      image.data.size() != image.pixel_count() * std::size_t(image.channels)) {
    throw std::invalid_argument("write_image: " + path.string() +
                                ": expected a non-empty image with 1, 3 or 4 channels");
  }
  const std::string name = path.string();
  // The writer is chosen from the real name: the temporary's ".tmp-<pid>" says nothing.
  auto writer = OIIO::ImageOutput::create(name);
  if (!writer) {
    (void)OIIO::geterror();
    fail_input(name,
               "unknown image format \"" + path.extension().string() + "\" for writing; use .png, .jpg, .tif or .exr");
  }
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) fail_input(name, "output folder " + folder.string() + " does not exist");
  if (fs::is_directory(path, ec)) fail_input(name, "is a folder, expected a file name");

  const std::string format = writer->format_name();
  const OIIO::ImageSpec spec = output_spec(image, format);
  if (image.channels == 4 && !writer->supports("alpha")) {
    fail_input(name, "format " + format + " cannot store an alpha channel; use .png, .tif or .exr");
  }
  const std::vector<float> pixels = stored_values(image, format, values);

  OutputFile out(path);
  auto writer_error = [&] {
    std::string why = detail::one_line(writer->geterror());
    if (why.empty()) why = detail::one_line(OIIO::geterror());
    (void)writer->close();
    return why;
  };
  // Encoding in memory cannot meet a full disk: its failures are internal.
  auto failed = [&](const std::string& what) {
    const std::string why = writer_error();
    return std::runtime_error(name + ": " + what + (why.empty() ? "" : ": " + why));
  };
  // Writing the file itself: the disk or the folder, an OutputError.
  auto failed_writing = [&](const std::string& what) {
    const std::string why = writer_error();
    fail_output(name, why.empty() ? what : why);
  };
  // OIIO's PNG writer ignores errors of its buffered stdio (a full disk gives an empty file and
  // "success"), so encode in memory where the writer can, and write the bytes ourselves. Not
  // TIFF: OpenImageIO 2.4.7's TIFF writer, given a memory proxy, writes a file whose main
  // directory is lost once an Exif directory (the sRGB ColorSpace tag) is in it.
  if (writer->supports("ioproxy") && format != "tiff") {
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    OIIO::ImageSpec mem_spec = spec;
    void* proxy = &memory;
    mem_spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    if (!writer->open(name, mem_spec)) throw failed("cannot encode the image");
    if (!writer->write_image(OIIO::TypeFloat, pixels.data())) throw failed("encoding the image failed");
    if (!writer->close()) throw failed("finishing the image failed");
    writer.reset();
    out.commit_bytes({reinterpret_cast<const char*>(bytes.data()), bytes.size()});
    return;
  }
  if (!writer->open(out.temp_path().string(), spec)) failed_writing("cannot create the image file");
  if (!writer->write_image(OIIO::TypeFloat, pixels.data())) failed_writing("writing the image failed");
  if (!writer->close()) failed_writing("finishing the image file failed");
  writer.reset();
  // Written by the library's own stdio, whose errors it may not see: read it back whole first.
  auto check = OIIO::ImageInput::create(format);
  std::vector<float> back(pixels.size());
  OIIO::ImageSpec read_spec;
  if (!check || !check->open(out.temp_path().string(), read_spec) ||
      !check->read_image(0, 0, 0, image.channels, OIIO::TypeFloat, back.data())) {
    (void)OIIO::geterror();
    fail_output(name, "the file was not written whole (is the disk full?)");
  }
  check.reset();
  out.commit();
}

std::string encode_png(const Image& image, ColourSpace values) {
  if (image.width <= 0 || image.height <= 0 || (image.channels != 1 && image.channels != 3 && image.channels != 4) ||
      image.data.size() != image.pixel_count() * std::size_t(image.channels))
    throw std::invalid_argument("encode_png: expected a non-empty image with 1, 3 or 4 channels");
  auto writer = OIIO::ImageOutput::create("image.png");
  if (!writer) throw std::runtime_error("encode_png: no PNG writer: " + detail::one_line(OIIO::geterror()));
  const std::vector<float> pixels = stored_values(image, "png", values);
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  OIIO::ImageSpec spec = output_spec(image, "png");
  void* proxy = &memory;
  spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  if (!writer->open("image.png", spec) || !writer->write_image(OIIO::TypeFloat, pixels.data()) || !writer->close())
    throw std::runtime_error("encode_png: " + detail::one_line(writer->geterror()));
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace lp
