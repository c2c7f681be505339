#include "framework/image/image_input.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

#include "framework/core/error.h"
#include "framework/core/input_file.h"
#include "framework/core/memory_budget.h"

namespace lp::detail {

namespace fs = std::filesystem;

std::string one_line(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  const auto last = text.find_last_not_of(" \t");
  text.erase(last == std::string::npos ? 0 : last + 1);
  const auto first = text.find_first_not_of(" \t");
  return first == std::string::npos ? std::string() : text.substr(first);
}

namespace {

// Reads stored values as they are: PNG and TIFF readers otherwise premultiply by alpha, which
// would change the grey levels the artist painted on a transparent layer.
OIIO::ImageSpec reader_config() {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  return config;
}

std::string oiio_reason(const std::string& fallback, OIIO::ImageInput* in = nullptr) {
  std::string msg = in ? in->geterror() : std::string();
  const std::string global = OIIO::geterror();  // always drained, so it never leaks into a later error
  if (msg.empty()) msg = global;
  msg = one_line(msg);
  // Some readers repeat themselves once per strip or scanline.
  constexpr std::size_t kMaxReason = 240;
  if (msg.size() > kMaxReason) msg = msg.substr(0, kMaxReason) + "...";
  return msg.empty() ? fallback : msg;
}

// libpng prints "libpng error: ..." to stderr on its own before OpenImageIO reports the same
// problem through geterror(); the user should see one line, ours. Image reading happens before
// any worker threads print, so silencing fd 2 for the duration of a read is safe here.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

// OpenEXR 3.1 allocates each header attribute at the size the file declares before reading it,
// so a 28-byte file declaring a 2 GB "capDate" string costs 2 GB (found by fuzz_guide_exr,
// docs/fuzzing.md). Before the library sees an EXR, walk its header attributes (name, type, int32
// size, value; headers end with an empty name, multi-part files with an empty header) and refuse
// any attribute larger than the bytes left in the file. Only definite lies are refused: whatever
// else looks wrong is left to OpenEXR's own error messages. The dataWindow (the stored pixels) is
// held to `max_side` here too: OpenEXR sizes its chunk offset table from it while opening, before
// check_header() could refuse it.
template <class ReadAt>
void check_exr_header(std::uint64_t file_size, ReadAt&& read_at, int max_side, const std::string& name) {
  unsigned char head[8];
  if (file_size < 8 || !read_at(0, head, 8) || std::memcmp(head, "\x76\x2f\x31\x01", 4) != 0) return;
  const bool multipart = head[5] & 0x10;  // version flags: bit 12
  std::uint64_t at = 8;
  // A null-terminated string of at most 255 characters at `at`; false if it runs off the file.
  auto read_string = [&](std::string& out) {
    out.clear();
    char c;
    while (out.size() <= 255) {
      if (at >= file_size || !read_at(at, &c, 1)) return false;
      ++at;
      if (c == '\0') return true;
      out += c;
    }
    return false;
  };
  std::string attr, type;
  for (int part = 0; part < 1 << 16; ++part) {
    for (;;) {
      if (!read_string(attr)) return;
      if (attr.empty()) break;  // end of this header
      if (!read_string(type)) return;
      unsigned char sz[4];
      if (file_size - at < 4 || !read_at(at, sz, 4)) return;
      at += 4;
      const std::int64_t size = std::int32_t(std::uint32_t(sz[0]) | std::uint32_t(sz[1]) << 8 |
                                             std::uint32_t(sz[2]) << 16 | std::uint32_t(sz[3]) << 24);
      if (size < 0 || std::uint64_t(size) > file_size - at) {
        fail_input(name, "cannot read as an image: EXR header attribute \"" + one_line(attr) + "\" declares " +
                             std::to_string(size) + " bytes, but only " + std::to_string(file_size - at) +
                             " bytes of the file are left (truncated or corrupt)");
      }
      if (attr == "dataWindow" && type == "box2i" && size == 16) {
        unsigned char b[16];
        if (!read_at(at, b, 16)) return;
        std::int64_t v[4];
        for (int k = 0; k < 4; ++k)
          v[k] = std::int32_t(std::uint32_t(b[4 * k]) | std::uint32_t(b[4 * k + 1]) << 8 |
                              std::uint32_t(b[4 * k + 2]) << 16 | std::uint32_t(b[4 * k + 3]) << 24);
        const std::int64_t w = v[2] - v[0] + 1, h = v[3] - v[1] + 1;
        if (w > max_side || h > max_side) {
          fail_input(name, "is " + std::to_string(w) + "x" + std::to_string(h) +
                               " pixels (EXR dataWindow), larger than the limit of " + std::to_string(max_side) +
                               " pixels per side");
        }
      }
      at += std::uint64_t(size);
    }
    if (!multipart) return;
    char c;  // an empty header (a lone null byte) ends the list of parts
    if (at >= file_size || !read_at(at, &c, 1) || c == '\0') return;
  }
}

void check_exr_memory(const std::string& bytes, int max_side, const std::string& name) {
  check_exr_header(
      bytes.size(),
      [&](std::uint64_t at, void* out, std::size_t n) {
        if (at > bytes.size() || n > bytes.size() - at) return false;
        std::memcpy(out, bytes.data() + at, n);
        return true;
      },
      max_side, name);
}

void check_exr_file(const fs::path& path, std::uint64_t size, int max_side, const std::string& name) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // OIIO reports it
  check_exr_header(
      size,
      [&](std::uint64_t at, void* out, std::size_t n) {
        in.seekg(static_cast<std::streamoff>(at));
        in.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
        return static_cast<std::size_t>(in.gcount()) == n;
      },
      max_side, name);
}

}  // namespace

OpenedImage::~OpenedImage() {
  // OpenImageIO complains on stderr about readers destroyed with unread errors.
  if (input_) (void)input_->geterror();
}

OpenedImage OpenedImage::open_file(const fs::path& path, int max_side, std::uint64_t max_bytes) {
  OpenedImage img;
  img.name_ = path.string();
  check_input_file(path, "an image file");
  std::error_code ec;
  const auto st = fs::status(path, ec);
  // A FIFO or device would block the reader forever.
  if (!fs::is_regular_file(st)) fail_input(img.name_, "is not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (size == 0 && !ec) fail_input(img.name_, "is empty (0 bytes), expected an image");
  if (!ec) check_exr_file(path, size, max_side, img.name_);

  const OIIO::ImageSpec config = reader_config();
  {
    QuietStderr quiet;
    img.input_ = OIIO::ImageInput::open(img.name_, &config);
  }
  if (!img.input_) fail_input(img.name_, "cannot read as an image: " + oiio_reason("unknown or unsupported format"));
  img.check_header(max_side, max_bytes);
  return img;
}

namespace {
// OIIO 2.4's IOMemReader trusts every offset a decoder asks for. OpenEXR seeks to what a file's
// chunk offset table says, and a crafted negative offset made it copy from before the buffer (a
// heap over-read found by fuzz_guide_exr, docs/fuzzing.md finding 3); an offset past the end
// would underflow its remaining-bytes count. Here both read nothing, so the decoder fails cleanly.
class BoundedMemReader final : public OIIO::Filesystem::IOMemReader {
 public:
  using IOMemReader::IOMemReader;
  bool seek(int64_t offset) override {
    if (offset < 0 || offset > static_cast<int64_t>(size())) return false;
    m_pos = offset;
    return true;
  }
  size_t read(void* buf, size_t n) override {
    if (m_pos < 0 || m_pos > static_cast<int64_t>(size())) return 0;
    return IOMemReader::read(buf, n);
  }
  size_t pread(void* buf, size_t n, int64_t offset) override {
    if (offset < 0 || offset > static_cast<int64_t>(size())) return 0;
    return IOMemReader::pread(buf, n, offset);
  }
};
}  // namespace

OpenedImage OpenedImage::open_memory(const std::string& bytes, const std::string& name, int max_side,
                                     std::uint64_t max_bytes) {
  OpenedImage img;
  img.name_ = name;
  if (bytes.empty()) fail_input(name, "is empty (0 bytes), expected an image");
  check_exr_memory(bytes, max_side, name);
  img.proxy_ = std::make_unique<BoundedMemReader>(bytes.data(), bytes.size());

  OIIO::ImageSpec config = reader_config();
  void* proxy_ptr = img.proxy_.get();
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy_ptr);
  // The extension of `name` picks the reader, as it would for a file. With a proxy, create()
  // already reads the bytes (libpng prints its errors from there too), so it is quiet as well.
  {
    QuietStderr quiet;
    img.input_ = OIIO::ImageInput::create(name, false, &config, img.proxy_.get());
  }
  if (!img.input_) {
    (void)OIIO::geterror();  // it talks of a missing file, which would mislead here
    fail_input(name, "cannot read as an image: unknown or unsupported format");
  }
  OIIO::ImageSpec spec;
  bool opened;
  {
    QuietStderr quiet;
    opened = img.input_->open(name, spec, config);
  }
  if (!opened) {
    const std::string why = oiio_reason("unknown or unsupported format", img.input_.get());
    fail_input(name, "cannot read as an image: " + why);
  }
  img.check_header(max_side, max_bytes);
  return img;
}

int OpenedImage::orientation() const {
  const int o = spec().get_int_attribute("Orientation", 1);
  return o >= 1 && o <= 8 ? o : 1;
}

ImageSize OpenedImage::display_size() const {
  // Orientations 5 to 8 turn the image by a quarter.
  const bool swapped = orientation() >= 5;
  return swapped ? ImageSize{spec().height, spec().width} : ImageSize{spec().width, spec().height};
}

void OpenedImage::check_header(int max_side, std::uint64_t max_bytes) const {
  const OIIO::ImageSpec& s = spec();
  if (s.width <= 0 || s.height <= 0 || s.nchannels <= 0) {
    fail_input(name_, "is a zero-sized image (" + std::to_string(s.width) + "x" + std::to_string(s.height) + ")");
  }
  const std::string size = std::to_string(s.width) + "x" + std::to_string(s.height);
  if (s.width > max_side || s.height > max_side) {
    fail_input(name_,
               "is " + size + " pixels, larger than the limit of " + std::to_string(max_side) + " pixels per side");
  }
  if (s.depth > 1) fail_input(name_, "is a volume image (depth " + std::to_string(s.depth) + "), expected a 2D image");
  if (s.deep) fail_input(name_, "is a deep image, expected a flat 2D image");
  const std::uint64_t per_pixel = std::uint64_t(s.nchannels) * s.format.size() + kGuideBytesPerPixel;
  check_memory(std::uint64_t(s.width) * std::uint64_t(s.height) * per_pixel, name_,
               "is " + size + " pixels with " + std::to_string(s.nchannels) + " channels, which need",
               "to read as a guide", max_bytes);
}

std::vector<float> OpenedImage::read_channels(int chbegin, int chend) {
  const OIIO::ImageSpec& s = spec();
  std::vector<float> data(std::size_t(s.width) * std::size_t(s.height) * std::size_t(chend - chbegin));
  // Later subimages (multi-page TIFF, EXR parts) are ignored on purpose: subimage 0 is the guide.
  bool ok;
  {
    QuietStderr quiet;
    ok = input_->read_image(0, 0, chbegin, chend, OIIO::TypeFloat, data.data());
  }
  // Some readers report a truncated stream only through the error state, so check both.
  if (!ok || input_->has_error()) {
    fail_input(name_, "cannot decode the pixels (truncated or corrupt?): " + oiio_reason("read failed", input_.get()));
  }
  return data;
}

}  // namespace lp::detail
