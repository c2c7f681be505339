// An FBX file's declared array sizes, before assimp allocates them. Binary FBX (the records of
// "Kaydara FBX Binary", versions 7.x; 7.5 and later with 64-bit offsets) declares each array's
// element count and encoding (zlib-deflated or raw); assimp resizes to count x element size and
// inflates into it. ASCII FBX declares counts as "*N". Both are held to what the limits allow:
// the decoded arrays of a file together at most max_file_bytes, records at most 32 deep (assimp
// parses nested records by recursion). The models and their parent connections ("C" records
// between Model objects and the root, id 0) make a node graph for check_node_graph: assimp
// converted a model that is its own ancestor by recursion until the stack ran out.
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <vector>

#include "framework/core/error.h"
#include "framework/shape/assimp_internal.h"

namespace lp::assimp_detail {

namespace {

constexpr char kBinaryMagic[] = "Kaydara FBX Binary  ";  // then \0, 0x1A, 0x00 and the version
constexpr int kMaxFbxDepth = 32;

// Model ids and (child, parent) connections, as either encoding declares them.
struct Hierarchy {
  std::vector<std::int64_t> models;
  std::vector<std::pair<std::int64_t, std::int64_t>> links;

  void check(const std::string& name, const AssimpLimits& limits) const {
    std::unordered_map<std::int64_t, std::size_t> index{{0, 0}};  // 0: the scene's root
    for (std::int64_t id : models) index.emplace(id, index.size());
    NodeGraph g;
    g.children.resize(index.size());
    g.has_parent.assign(index.size(), 0);
    for (const auto& [child, parent] : links) {
      const auto c = index.find(child), p = index.find(parent);
      if (c == index.end() || p == index.end() || c->second == 0) continue;  // not model to model
      g.children[p->second].push_back(c->second);
      g.has_parent[c->second] = 1;
    }
    check_node_graph(g, name,
                     "FBX: the model hierarchy is cyclic (a model is its own ancestor through its connections)",
                     "FBX: the models", limits);
  }
};

class BinaryWalk {
 public:
  BinaryWalk(const std::string& b, const std::string& name, const AssimpLimits& limits, Hierarchy& h)
      : b_(b), name_(name), limits_(limits), h_(h) {}

  void run() {
    if (b_.size() < 27) fail("binary FBX truncated: " + std::to_string(b_.size()) + " bytes, the header needs 27");
    const std::uint32_t version = u32(23);
    wide_ = version >= 7500;
    records(27, b_.size(), 0);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { fail_input(name_, what); }
  std::uint32_t u32(std::uint64_t at) const {
    std::uint32_t v;
    std::memcpy(&v, b_.data() + at, 4);
    return v;
  }
  std::uint64_t word(std::uint64_t at) const {
    if (!wide_) return u32(at);
    std::uint64_t v;
    std::memcpy(&v, b_.data() + at, 8);
    return v;
  }
  void need(std::uint64_t at, std::uint64_t n, std::uint64_t end, const char* what) const {
    if (at > end || n > end - at)
      fail("binary FBX truncated: " + std::string(what) + " at byte " + std::to_string(at) + " runs past its end");
  }

  void properties(std::uint64_t at, std::uint64_t end) {
    while (at < end) {
      const char type = b_[at++];
      std::uint64_t n = 0;
      switch (type) {
        case 'C':
          n = 1;
          break;
        case 'Y':
          n = 2;
          break;
        case 'I':
        case 'F':
          n = 4;
          break;
        case 'D':
        case 'L':
          n = 8;
          break;
        case 'S':
        case 'R':
          need(at, 4, end, "a string");
          n = 4 + std::uint64_t{u32(at)};
          break;
        case 'b':
        case 'c':
        case 'i':
        case 'f':
        case 'd':
        case 'l': {
          need(at, 12, end, "an array header");
          const std::uint64_t elem = (type == 'd' || type == 'l') ? 8 : (type == 'i' || type == 'f') ? 4 : 1;
          decoded_ += std::uint64_t{u32(at)} * elem;
          if (decoded_ > limits_.max_file_bytes)
            fail("binary FBX: its arrays declare more than " + std::to_string(limits_.max_file_bytes) +
                 " bytes of data (the limit; LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
          n = 12 + std::uint64_t{u32(at + 8)};
          break;
        }
        default:
          fail("binary FBX: unknown property type " + std::to_string(static_cast<unsigned char>(type)) + " at byte " +
               std::to_string(at - 1));
      }
      need(at, n, end, "a property");
      at += n;
    }
  }

  void records(std::uint64_t at, std::uint64_t end, int depth) {
    if (depth > kMaxFbxDepth)
      fail("binary FBX: records nested deeper than " + std::to_string(kMaxFbxDepth) + " levels");
    const std::uint64_t head = wide_ ? 25 : 13;
    while (at < end) {
      need(at, head, end, "a record header");
      const std::uint64_t next = word(at), props = word(at + (wide_ ? 16 : 8));
      const std::uint64_t name_len = static_cast<unsigned char>(b_[at + head - 1]);
      if (next == 0) return;  // the null record that closes a list
      if (next <= at || next > end)
        fail("binary FBX: a record at byte " + std::to_string(at) + " ends at " + std::to_string(next) +
             ", outside its parent");
      const std::uint64_t p = at + head + name_len;
      need(p, props, next, "a property list");
      properties(p, p + props);
      if (depth == 1 && (name_len == 1 || name_len == 5)) hierarchy(b_.substr(at + head, name_len), p, p + props);
      if (p + props < next) records(p + props, next, depth + 1);
      at = next;
    }
  }

  // A Model's id (its first property) or a connection's child and parent (its second and third).
  void hierarchy(const std::string& record, std::uint64_t at, std::uint64_t end) {
    std::int64_t ids[3] = {0, 0, 0};
    int n = 0;
    for (int k = 0; k < 3 && at < end; ++k) {
      const char type = b_[at++];
      if (type == 'L' && end - at >= 8) {
        std::memcpy(&ids[k], b_.data() + at, 8);
        ++n;
        at += 8;
      } else if (type == 'S' && end - at >= 4 && u32(at) <= end - at - 4) {
        at += 4 + std::uint64_t{u32(at)};
      } else {
        break;
      }
    }
    if (record == "Model" && n >= 1) h_.models.push_back(ids[0]);
    if (record == "C" && n >= 2) h_.links.emplace_back(ids[1], ids[2]);
  }

  const std::string& b_;
  const std::string& name_;
  const AssimpLimits& limits_;
  Hierarchy& h_;
  bool wide_ = false;
  std::uint64_t decoded_ = 0;
};

// "*N" array counts outside strings; each element takes at least one byte of the file.
// A whole number at `at` (an FBX id may be negative); `ok` says whether there was one.
std::int64_t ascii_id(const std::string& b, std::size_t& at, bool& ok) {
  while (at < b.size() && (b[at] == ' ' || b[at] == '\t')) ++at;
  const bool minus = at < b.size() && b[at] == '-';
  if (minus) ++at;
  std::uint64_t v = 0;
  const std::size_t from = at;
  for (; at < b.size() && b[at] >= '0' && b[at] <= '9'; ++at) v = v * 10 + static_cast<unsigned>(b[at] - '0');
  ok = at > from;
  return minus ? -static_cast<std::int64_t>(v) : static_cast<std::int64_t>(v);
}

// "Model: <id>, ..." and "C: \"OO\",<child>,<parent>" at the start of a line.
void ascii_hierarchy(const std::string& b, Hierarchy& h) {
  for (std::size_t line = 0; line < b.size(); line = std::min(b.find('\n', line), b.size()) + 1) {
    std::size_t at = line;
    while (at < b.size() && (b[at] == ' ' || b[at] == '\t')) ++at;
    bool ok = false;
    if (b.compare(at, 6, "Model:") == 0) {
      at += 6;
      const std::int64_t id = ascii_id(b, at, ok);
      if (ok) h.models.push_back(id);
    } else if (b.compare(at, 2, "C:") == 0) {
      const std::size_t comma = b.find(',', at);
      if (comma == std::string::npos || comma > std::min(b.find('\n', at), b.size())) continue;
      at = comma + 1;
      const std::int64_t child = ascii_id(b, at, ok);
      if (!ok || at >= b.size() || b[at] != ',') continue;
      ++at;
      const std::int64_t parent = ascii_id(b, at, ok);
      if (ok) h.links.emplace_back(child, parent);
    }
  }
}

// The nesting of "{" scopes is checked too: assimp parses them by recursion (300,000 levels
// crashed it).
void check_ascii(const std::string& b, const std::string& name) {
  bool in_string = false;
  int depth = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const char c = b[i];
    if (c == '"') in_string = !in_string;
    else if (c == '{' && !in_string && ++depth > kMaxFbxDepth)
      fail_input(name, "FBX: scopes nested deeper than " + std::to_string(kMaxFbxDepth) + " levels (at byte " +
                           std::to_string(i) + ")");
    else if (c == '}' && !in_string) --depth;
    else if (c == '\n') in_string = false;
    else if (c == ';' && !in_string) i = std::min(b.find('\n', i), b.size());  // a comment
    else if (c == '*' && !in_string) {
      std::uint64_t n = 0;
      std::size_t j = i + 1;
      for (; j < b.size() && b[j] >= '0' && b[j] <= '9'; ++j)
        n = n > UINT64_MAX / 10 - 1 ? UINT64_MAX : n * 10 + (b[j] - '0');
      if (j > i + 1 && n > b.size())
        fail_input(name, "FBX: an array at byte " + std::to_string(i) + " declares " + std::to_string(n) +
                             " elements, more than the file's " + std::to_string(b.size()) + " bytes could hold");
    }
  }
}

}  // namespace

void precheck_fbx(const std::string& bytes, const std::string& name, const AssimpLimits& limits) {
  Hierarchy h;
  if (bytes.compare(0, sizeof kBinaryMagic - 1, kBinaryMagic) == 0) {
    BinaryWalk(bytes, name, limits, h).run();
  } else {
    check_ascii(bytes, name);
    ascii_hierarchy(bytes, h);
  }
  h.check(name, limits);
}

}  // namespace lp::assimp_detail
