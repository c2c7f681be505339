#pragma once
// Whether a path lies in a folder, compared element by element (so "/a/bc" is not inside "/a/b",
// as a string prefix test would say). Both should be canonical: symlinks and ".." resolved first.
#include <filesystem>

namespace lp {

inline bool path_within(const std::filesystem::path& root, const std::filesystem::path& p) {
  auto r = root.begin(), q = p.begin();
  for (; r != root.end(); ++r, ++q)
    if (q == p.end() || *r != *q) return false;
  return true;
}

}  // namespace lp
