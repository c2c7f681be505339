// framework/track/hdf5_heaps.h: a damaged global heap (where HDF5 1.10 keeps string attributes
// and reads them unchecked: a segfault in every reader) is found before HDF5 reads it.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "framework/track/hdf5_heaps.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

std::string run_file_bytes(const test::TempDir& dir) {
  const auto r =
      test::run_cli({"optimize", "--guide", (test::source_dir() / "experiments/assets/strokes.png").string(), "--size",
                     "48x36", "--max-iterations", "20", "--quiet", "-o", (dir / "run.h5").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir / "run.h5", std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A flip of an index, or of a size's higher bytes (which pushes the object past the collection), is
// found. A flip of a size's lowest byte is found unless the object then swallows the next ones
// whole, which leaves the walk holding together (docs/limits.md).
TEST(GlobalHeaps, AFlippedIndexOrSizeIsFound) {
  test::TempDir dir;
  const std::string good = run_file_bytes(dir);
  ASSERT_EQ(h5::global_heap_problem_in(good), "");
  const std::size_t at = good.find("GCOL");
  ASSERT_NE(at, std::string::npos) << "a run file keeps its string attributes in a global heap";
  // Each object header of the first collection: its 2 index bytes and its size's bytes 1, 2, 7.
  int objects = 0;
  for (std::size_t p = at + 16;; ++objects) {
    const auto index = static_cast<unsigned char>(good[p]) | static_cast<unsigned char>(good[p + 1]) << 8;
    if (index == 0) break;
    std::uint64_t size = 0;
    for (int k = 7; k >= 0; --k) size = size << 8 | static_cast<unsigned char>(good[p + 8 + k]);
    for (const std::size_t field : {p, p + 1, p + 9, p + 10, p + 15}) {
      std::string bad = good;
      bad[field] = static_cast<char>(bad[field] ^ 0xff);
      EXPECT_NE(h5::global_heap_problem_in(bad), "") << "byte " << field << " of object " << index;
    }
    p += 16 + (size + 7) / 8 * 8;
  }
  EXPECT_GT(objects, 5);
  // The collection's own size, too.
  std::string cut = good;
  cut[at + 9] = static_cast<char>(cut[at + 9] ^ 0xff);
  EXPECT_NE(h5::global_heap_problem_in(cut), "");
}

TEST(GlobalHeaps, GcolInsideOtherBytesIsNoCollection) {
  EXPECT_EQ(h5::global_heap_problem_in(std::string("xxGCOLyy") + std::string(64, '\0')), "");
  EXPECT_EQ(h5::global_heap_problem_in(std::string("GCOL")), "");
}

}  // namespace
}  // namespace lp
