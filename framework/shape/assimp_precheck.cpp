// What assimp 5.2 trusts in a file, checked before it reads the file. Assimp sizes its arrays by
// the counts a header declares (a PLY "element face 2000000000", an FBX array's length, a
// COLLADA count attribute) and builds COLLADA's instanced nodes by recursion without a cycle
// check (an instance_node loop recursed until the stack ran out), so each of those is refused
// here against what the file could hold and the limits, in one pass over the bytes.
#include <cstdint>
#include <cstring>
#include <string_view>

#include "framework/core/error.h"
#include "framework/shape/assimp_internal.h"

namespace lp::assimp_detail {

namespace {

// A declared element count; every element takes at least one byte of the file.
void check_count(std::uint64_t n, const std::string& bytes, const std::string& name, const std::string& what) {
  if (n > bytes.size())
    fail_input(name, what + " declares " + std::to_string(n) + " elements, more than the file's " +
                         std::to_string(bytes.size()) + " bytes could hold");
}

// Digits at `at` as a saturating whole number; `len` gets how many digits there were.
std::uint64_t parse_digits(std::string_view s, std::size_t at, std::size_t* len) {
  std::uint64_t v = 0;
  std::size_t i = at;
  for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i)
    v = v > (UINT64_MAX - 9) / 10 ? UINT64_MAX : v * 10 + (s[i] - '0');
  *len = i - at;
  return v;
}

}  // namespace

void precheck_ply(const std::string& bytes, const std::string& name, const AssimpLimits& limits) {
  const std::size_t end = bytes.find("end_header");
  if (bytes.compare(0, 3, "ply") != 0 || end == std::string::npos || end > (1u << 16))
    fail_input(name, "not a PLY file (expected \"ply\" and a header ending in end_header within 64 KiB)");
  const std::string_view header(bytes.data(), end);
  for (std::size_t at = 0; (at = header.find("element", at)) != std::string_view::npos; at += 7) {
    if (at > 0 && header[at - 1] != '\n' && header[at - 1] != '\r') continue;
    std::size_t p = at + 7;
    while (p < header.size() && header[p] == ' ') ++p;
    const std::size_t name_at = p;
    while (p < header.size() && header[p] != ' ' && header[p] != '\n' && header[p] != '\r') ++p;
    const std::string element(header.substr(name_at, p - name_at));
    while (p < header.size() && header[p] == ' ') ++p;
    std::size_t len = 0;
    const std::uint64_t n = parse_digits(header, p, &len);
    if (len == 0) fail_input(name, "PLY header: element " + printable(element) + " has no count");
    check_count(n, bytes, name, "PLY header: element " + printable(element));
    if (element == "face" && n > limits.max_triangles)
      fail_input(name, "PLY header: " + std::to_string(n) + " faces, more than the limit of " +
                           std::to_string(limits.max_triangles) +
                           " triangles (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  }
}

void precheck_stl(const std::string& bytes, const std::string& name, const AssimpLimits& limits) {
  if (bytes.compare(0, 5, "solid") == 0 || bytes.size() < 84) return;  // ASCII: no declared count
  std::uint32_t n;
  std::memcpy(&n, bytes.data() + 80, 4);
  if (n > limits.max_triangles && 84 + 50 * std::uint64_t{n} != bytes.size())
    fail_input(name, "not an STL file (an ASCII STL starts with \"solid\"; as a binary STL its header declares " +
                         std::to_string(n) + " triangles in " + std::to_string(bytes.size()) + " bytes)");
  if (n > limits.max_triangles)
    fail_input(name, "STL header: " + std::to_string(n) + " triangles, more than the limit of " +
                         std::to_string(limits.max_triangles) + " (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  if (84 + 50 * std::uint64_t{n} > bytes.size())
    fail_input(name, "STL truncated: the header declares " + std::to_string(n) + " triangles (" +
                         std::to_string(84 + 50 * std::uint64_t{n}) + " bytes), the file has " +
                         std::to_string(bytes.size()));
}

void precheck(const std::string& bytes, const std::string& name, const std::string& ext, const AssimpLimits& limits) {
  if (ext == ".ply") precheck_ply(bytes, name, limits);
  else if (ext == ".stl") precheck_stl(bytes, name, limits);
  else if (ext == ".fbx") precheck_fbx(bytes, name, limits);
  else if (ext == ".dae") precheck_collada(bytes, name, limits);
}

}  // namespace lp::assimp_detail
