// A COLLADA file's node graph and counts, before assimp builds them. Assimp copies every
// <instance_node> target into the tree by recursion with no cycle check, so a node that
// instances itself (or its ancestor) recursed until the stack ran out, and a chain of nodes
// each instancing the next twice multiplies to 2^depth nodes. Here the <node> elements and
// their instance_node references become a graph, walked without recursion: a cycle, an
// expanded tree deeper than 256 levels or with more than max_nodes nodes is refused. A count
// attribute larger than the file could hold is refused too (assimp reserves by it).
#include <algorithm>
#include <cstdint>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "framework/core/error.h"
#include "framework/shape/assimp_internal.h"

namespace lp::assimp_detail {

namespace {

constexpr std::size_t kMaxColladaDepth = kMaxNodeDepth;

// A UTF-16 file (assimp converts by its byte-order mark) read as its ASCII characters, which is
// all the tags and attributes checked here use.
std::string ascii_view(const std::string& b) {
  const bool le = b.size() >= 2 && static_cast<unsigned char>(b[0]) == 0xFF && static_cast<unsigned char>(b[1]) == 0xFE;
  const bool be = b.size() >= 2 && static_cast<unsigned char>(b[0]) == 0xFE && static_cast<unsigned char>(b[1]) == 0xFF;
  if (!le && !be) return b;
  std::string out;
  out.reserve(b.size() / 2);
  for (std::size_t i = 2; i + 1 < b.size(); i += 2) {
    const unsigned char lo = b[i + (be ? 1 : 0)], hi = b[i + (be ? 0 : 1)];
    out.push_back(hi == 0 && lo < 0x80 ? static_cast<char>(lo) : '?');
  }
  return out;
}

// The value of attribute `key` in a tag's text, "" if absent.
std::string attribute(std::string_view tag, std::string_view key) {
  for (std::size_t at = 0; (at = tag.find(key, at)) != std::string_view::npos; at += key.size()) {
    if (at == 0 || !(tag[at - 1] == ' ' || tag[at - 1] == '\t' || tag[at - 1] == '\n' || tag[at - 1] == '\r')) continue;
    std::size_t p = at + key.size();
    while (p < tag.size() && tag[p] == ' ') ++p;
    if (p >= tag.size() || tag[p] != '=') continue;
    ++p;
    while (p < tag.size() && tag[p] == ' ') ++p;
    if (p >= tag.size() || (tag[p] != '"' && tag[p] != '\'')) continue;
    const std::size_t close = tag.find(tag[p], p + 1);
    if (close == std::string_view::npos) return "";
    return std::string(tag.substr(p + 1, close - p - 1));
  }
  return "";
}

}  // namespace

void precheck_collada(const std::string& bytes, const std::string& name, const AssimpLimits& limits) {
  const std::string text = ascii_view(bytes);
  NodeGraph g;
  std::unordered_map<std::string, std::size_t> by_id, by_name;
  std::vector<std::pair<std::size_t, std::string>> instances;  // node, url
  std::vector<std::size_t> open;                               // enclosing <node> elements
  for (std::size_t at = 0; (at = text.find('<', at)) != std::string::npos;) {
    if (text.compare(at, 4, "<!--") == 0) {
      at = std::min(text.find("-->", at), text.size());
      continue;
    }
    if (text.compare(at, 9, "<![CDATA[") == 0) {
      at = std::min(text.find("]]>", at), text.size());
      continue;
    }
    std::size_t end = at + 1;
    for (char quote = 0; end < text.size() && (quote || text[end] != '>'); ++end)
      if (text[end] == '"' || text[end] == '\'') quote = quote == text[end] ? 0 : quote ? quote : text[end];
    const std::string_view tag(text.data() + at, std::min(end, text.size()) - at);
    at = end;
    const bool closing = tag.size() > 1 && tag[1] == '/';
    std::size_t p = closing ? 2 : 1, q = p;
    while (q < tag.size() && tag[q] != ' ' && tag[q] != '\t' && tag[q] != '\n' && tag[q] != '\r' && tag[q] != '/') ++q;
    const std::string_view tname = tag.substr(p, q - p);
    const bool self_closing = !tag.empty() && tag.back() == '/';
    if (const std::string count = attribute(tag, "count"); !count.empty()) {
      std::uint64_t n = 0;
      for (char c : count) n = (c >= '0' && c <= '9' && n < UINT64_MAX / 10 - 1) ? n * 10 + (c - '0') : n;
      if (n > bytes.size())
        fail_input(name, "COLLADA: <" + printable(std::string(tname)) + " count=\"" + printable(count) +
                             "\"> is more than the file's " + std::to_string(bytes.size()) + " bytes could hold");
    }
    if (tname == "node" && closing) {
      if (!open.empty()) open.pop_back();
    } else if (tname == "node") {
      const std::size_t v = g.children.size();
      g.children.emplace_back();
      g.has_parent.push_back(!open.empty());
      if (!open.empty()) g.children[open.back()].push_back(v);
      by_id.emplace(attribute(tag, "id"), v);
      by_name.emplace(attribute(tag, "name"), v);
      if (!self_closing) open.push_back(v);
      if (open.size() > kMaxColladaDepth)
        fail_input(name, "COLLADA: nodes nested deeper than " + std::to_string(kMaxColladaDepth) + " levels");
    } else if (tname == "instance_node" && !open.empty()) {
      instances.emplace_back(open.back(), attribute(tag, "url"));
    }
  }
  // Resolved as assimp does: by id in the node library, else by name or id anywhere.
  for (const auto& [v, url] : instances) {
    const std::string key = !url.empty() && url[0] == '#' ? url.substr(1) : url;
    if (key.empty()) continue;
    if (const auto a = by_id.find(key); a != by_id.end()) g.children[v].push_back(a->second);
    else if (const auto b = by_name.find(key); b != by_name.end()) g.children[v].push_back(b->second);
  }
  check_node_graph(g, name, "COLLADA: node instancing is cyclic (a node is its own ancestor through <instance_node>)",
                   "COLLADA: the nodes with their instances", limits);
}

}  // namespace lp::assimp_detail
