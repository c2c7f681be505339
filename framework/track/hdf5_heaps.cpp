#include "framework/track/hdf5_heaps.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <set>

namespace lp::h5 {

namespace {

constexpr std::size_t kHeapHeader = 16;    // "GCOL", version, 3 reserved, 8-byte size
constexpr std::size_t kObjectHeader = 16;  // index, references, 4 reserved, 8-byte size
constexpr std::uint64_t kMinHeap = 4096;   // HDF5 makes no smaller collection

std::uint64_t le(const char* p, int n) {
  std::uint64_t v = 0;
  for (int k = n - 1; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(p[k]);
  return v;
}

// The walk of one collection at `at`, as H5HG's own deserializer does it.
std::string heap_problem(std::string_view b, std::size_t at) {
  const std::uint64_t size = le(b.data() + at + 8, 8);
  if (size < kMinHeap || size > b.size() - at) return "its size " + std::to_string(size) + " leaves the file";
  const std::size_t end = at + static_cast<std::size_t>(size);
  std::set<std::uint64_t> seen;
  std::size_t p = at + kHeapHeader;
  while (end - p >= kObjectHeader) {
    const std::uint64_t index = le(b.data() + p, 2), object = le(b.data() + p + 8, 8);
    if (index == 0) {  // the free space, which ends the collection
      if (object != end - p) return "its free space does not end it";
      break;
    }
    if (object > end - p - kObjectHeader) return "object " + std::to_string(index) + " is larger than the collection";
    if (!seen.insert(index).second) return "object " + std::to_string(index) + " appears twice";
    p += kObjectHeader + static_cast<std::size_t>((object + 7) / 8 * 8);
    if (p > end) return "object " + std::to_string(index) + " runs past the collection";
  }
  // Indices grow by one as objects are added (a freed one leaves a gap): a far larger one is a
  // damaged index, whose object the attribute naming it would not find.
  if (!seen.empty() && *seen.rbegin() > 2 * seen.size() + 64) return "an object index is out of range";
  return "";
}

}  // namespace

std::string global_heap_problem_in(std::string_view b) {
  for (std::size_t at = b.find("GCOL"); at != std::string_view::npos; at = b.find("GCOL", at + 1)) {
    if (b.size() - at < kHeapHeader) break;
    // Only what has the header's fixed bytes is a collection: "GCOL" inside compressed rows is not.
    if (b[at + 4] != 1 || b[at + 5] != 0 || b[at + 6] != 0 || b[at + 7] != 0) continue;
    if (std::string p = heap_problem(b, at); !p.empty())
      return "a global heap at byte " + std::to_string(at) + ": " + p;
  }
  return "";
}

std::string global_heap_problem(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return "";
  struct stat st {};
  std::string problem;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
    void* m = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
    if (m != MAP_FAILED) {
      problem =
          global_heap_problem_in(std::string_view(static_cast<const char*>(m), static_cast<std::size_t>(st.st_size)));
      ::munmap(m, static_cast<std::size_t>(st.st_size));
    }
  }
  ::close(fd);
  return problem;
}

}  // namespace lp::h5
