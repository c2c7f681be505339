// The request and answer of the importer's process (assimp_protocol.h). The mesh goes through
// the answer file as it lies in memory (Eigen::Vector3d is three packed doubles), written from
// the helper's vectors and read into the program's with one call each: no buffer in between,
// whose fresh pages would each cost a page fault (on the virtual machines CI runs on, 10-20 us).
#include "framework/shape/assimp_protocol.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "framework/core/error.h"
#include "framework/core/memory_budget.h"

namespace lp::assimp_detail {

namespace {

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "positions go through the answer as packed doubles");
static_assert(sizeof(std::array<std::uint32_t, 3>) == 3 * sizeof(std::uint32_t));

// A warning is one short line and there are five kinds: anything longer or more is not ours.
constexpr std::uint64_t kMaxAnswerWarnings = 16;
constexpr std::uint64_t kMaxAnswerMessageBytes = 4096;
constexpr std::uint64_t kAnswerHeaderBytes = 8 + 4 + 1 + 3 * 8;

void import_write_bytes(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0)
      throw std::runtime_error("cannot write to the importer's memory file: " + std::string(std::strerror(errno)));
    p += k;
    n -= static_cast<std::size_t>(k);
  }
}

template <class T>
void import_write_value(int fd, const T& v) {
  import_write_bytes(fd, &v, sizeof v);
}

void import_write_text(int fd, std::string_view s) {
  import_write_value(fd, static_cast<std::uint64_t>(s.size()));
  import_write_bytes(fd, s.data(), s.size());
}

void write_answer_head(int fd, char kind) {
  import_write_value(fd, kImportMagic);
  import_write_value(fd, kImportVersion);
  import_write_value(fd, kind);
}

// Reads the request from its mapping: every read is bounds-checked.
class RequestParser {
 public:
  explicit RequestParser(std::string_view buf) : buf_(buf) {}
  template <class T>
  bool value(T& v) {
    if (sizeof v > buf_.size() - at_) return false;
    std::memcpy(&v, buf_.data() + at_, sizeof v);
    at_ += sizeof v;
    return true;
  }
  bool span(std::string_view& s) {
    std::uint64_t n = 0;
    if (!value(n) || n > buf_.size() - at_) return false;
    s = buf_.substr(at_, n);
    at_ += n;
    return true;
  }

 private:
  std::string_view buf_;
  std::size_t at_ = 0;
};

// Reads the answer file at increasing offsets; a short file is a malformed answer.
class AnswerReader {
 public:
  AnswerReader(int fd, std::uint64_t size, const std::string& name) : fd_(fd), size_(size), name_(name) {}
  [[noreturn]] void bad(const std::string& what) const { fail_input(name_, "the importer's process sent " + what); }
  void bytes(void* to, std::uint64_t n) {
    if (n > size_ - at_) bad("a short answer");
    char* p = static_cast<char*>(to);
    while (n > 0) {
      const ssize_t k = ::pread(fd_, p, n, static_cast<off_t>(at_));
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) bad("an answer that cannot be read back");
      p += k;
      at_ += static_cast<std::uint64_t>(k);
      n -= static_cast<std::uint64_t>(k);
    }
  }
  template <class T>
  T value() {
    T v{};
    bytes(&v, sizeof v);
    return v;
  }
  std::string text(std::uint64_t cap) {
    const auto n = value<std::uint64_t>();
    if (n > cap || n > size_ - at_) bad("a message too long or cut short");
    std::string s(n, '\0');
    bytes(s.data(), n);
    return s;
  }
  std::uint64_t left() const { return size_ - at_; }

 private:
  int fd_;
  std::uint64_t size_;
  const std::string& name_;
  std::uint64_t at_ = 0;
};

// The mesh after the answer's header, every count and value checked before it is used.
AssimpMesh read_mesh_answer(AnswerReader& r, const AssimpLimits& limits) {
  const auto nv = r.value<std::uint64_t>(), nt = r.value<std::uint64_t>(), nw = r.value<std::uint64_t>();
  if (nt == 0 || nt > limits.max_triangles || nv > 3 * limits.max_triangles + 2 || nw > kMaxAnswerWarnings)
    r.bad("counts outside the limits (" + std::to_string(nv) + " vertices, " + std::to_string(nt) + " triangles)");
  if (nv * 24 + nt * 12 + nw * 8 > r.left()) r.bad("a short answer");
  AssimpMesh a;
  a.mesh.positions.resize(nv);
  r.bytes(a.mesh.positions.data(), nv * 24);
  for (std::size_t i = 0; i < nv; ++i)
    if (!a.mesh.positions[i].allFinite()) r.bad("a vertex that is not finite (" + std::to_string(i) + ")");
  a.mesh.triangles.resize(nt);
  r.bytes(a.mesh.triangles.data(), nt * 12);
  for (const auto& t : a.mesh.triangles)
    if (t[0] >= nv || t[1] >= nv || t[2] >= nv) r.bad("a triangle index out of range");
  for (std::uint64_t i = 0; i < nw; ++i) a.warnings.push_back(printable(r.text(kMaxAnswerMessageBytes)));
  if (r.left() != 0) r.bad("more than a mesh");
  return a;
}

}  // namespace

void write_request(int fd, const ImportRequest& r, std::string_view bytes) {
  import_write_value(fd, kImportMagic);
  import_write_value(fd, kImportVersion);
  import_write_value(fd, static_cast<std::uint32_t>(r.limits.max_seconds));
  for (std::uint64_t v : {std::uint64_t{r.limits.max_file_bytes}, std::uint64_t{r.limits.max_triangles},
                          std::uint64_t{r.limits.max_nodes}, r.memory_budget})
    import_write_value(fd, v);
  import_write_value(fd, r.parent);
  import_write_text(fd, r.name);
  import_write_text(fd, r.base_dir);
  import_write_text(fd, bytes);
}

bool parse_request(std::string_view buf, ImportRequest& r, std::string_view& bytes) {
  RequestParser p(buf);
  std::uint64_t magic = 0, file_bytes = 0, triangles = 0, nodes = 0;
  std::uint32_t version = 0, seconds = 0;
  std::string_view name, base;
  if (!p.value(magic) || magic != kImportMagic || !p.value(version) || version != kImportVersion) return false;
  if (!p.value(seconds) || !p.value(file_bytes) || !p.value(triangles) || !p.value(nodes) ||
      !p.value(r.memory_budget) || !p.value(r.parent) || !p.span(name) || !p.span(base) || !p.span(bytes))
    return false;
  r.name = name;
  r.base_dir = base;
  r.limits.max_seconds = seconds;
  r.limits.max_file_bytes = file_bytes;
  r.limits.max_triangles = triangles;
  r.limits.max_nodes = nodes;
  return true;
}

void write_mesh_answer(int fd, const AssimpMesh& a) {
  write_answer_head(fd, kAnswerMesh);
  for (std::size_t n : {a.mesh.positions.size(), a.mesh.triangles.size(), a.warnings.size()})
    import_write_value(fd, static_cast<std::uint64_t>(n));
  import_write_bytes(fd, a.mesh.positions.data(), a.mesh.positions.size() * sizeof(Eigen::Vector3d));
  import_write_bytes(fd, a.mesh.triangles.data(), a.mesh.triangles.size() * sizeof(a.mesh.triangles[0]));
  for (const auto& w : a.warnings) import_write_text(fd, w);
}

void write_message_answer(int fd, char kind, std::string_view message) {
  write_answer_head(fd, kind);
  import_write_text(fd, message.substr(0, kMaxAnswerMessageBytes));
}

std::uint64_t max_answer_bytes(const AssimpLimits& limits) {
  const std::uint64_t t = limits.max_triangles;
  return kAnswerHeaderBytes + 24 * (3 * t + 2) + 12 * t + kMaxAnswerWarnings * (8 + kMaxAnswerMessageBytes);
}

AssimpMesh read_answer(int fd, const std::string& name, const AssimpLimits& limits) {
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw std::runtime_error("cannot read the importer's memory file: " + std::string(std::strerror(errno)));
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_answer_bytes(limits))
    fail_input(name,
               "the importer's process sent " + std::to_string(size) + " bytes, more than a mesh within the limits");
  check_memory(size, name, "the importer's answer needs", "to read back");
  AnswerReader r(fd, size, name);
  if (r.value<std::uint64_t>() != kImportMagic) r.bad("an answer of another program");
  if (const auto v = r.value<std::uint32_t>(); v != kImportVersion)
    throw std::runtime_error("lightplan-import is from another build of lightplan (its answer is of version " +
                             std::to_string(v) + ", this program's " + std::to_string(kImportVersion) +
                             "): reinstall both");
  const char kind = r.value<char>();
  if (kind == kAnswerMesh) return read_mesh_answer(r, limits);
  const std::string message = printable(r.text(kMaxAnswerMessageBytes));
  switch (kind) {
    case kAnswerInputError:
      // The helper's InputError names the file already; one that does not is still said of it.
      if (message.rfind(name + ": ", 0) == 0) throw InputError(message);
      fail_input(name, message);
    case kAnswerOutOfMemory:
      fail_input(name, "reading it needs more than the memory budget of " + format_bytes(memory_budget()) +
                           " (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
    case kAnswerFailure:
      fail_input(name, "the importer failed: " + message);
    case kAnswerBadRequest:
      throw std::runtime_error("lightplan-import refused this program's request (" + message +
                               "): it is from another build of lightplan; reinstall both");
    default:
      r.bad("an answer of an unknown kind");
  }
}

}  // namespace lp::assimp_detail
