#include "framework/core/json_document.h"

#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/input_file.h"
#include "framework/core/json_reader.h"
#include "framework/core/memory_budget.h"

namespace lp {

namespace {

// nlohmann reports a byte offset; people want line and column.
std::string line_column(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

// nlohmann quotes the bytes it stopped at ("last read: '<byte>'"): a binary file's first byte
// must not reach the terminal as it is.
std::string printable_bytes(const std::string& s) {  // not error.h's printable: every non-ASCII byte too
  std::string out;
  for (unsigned char ch : s) {
    if (ch >= 0x20 && ch < 0x7f) {
      out += static_cast<char>(ch);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", ch);
      out += buf;
    }
  }
  return out;
}

// What the parsed values cost, counted generously for libstdc++'s containers with malloc's
// 16-byte headers: an array slot (16 bytes, doubled for the vector's growth), an object member
// (a map node: 32-byte header, key, value), a container's own allocation, a long string's buffer.
constexpr std::uint64_t kArraySlot = 32, kMember = 96, kContainer = 64, kStringObject = 32;
std::uint64_t heap_string(std::size_t n) { return n > 15 ? n + 1 + 16 : 0; }

// Builds the DOM from nlohmann's SAX events, checking each limit before the value it would add.
class CheckedBuilder {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  CheckedBuilder(Json& root, const std::string& source, const JsonLimits& limits)
      : root_(root), source_(source), limits_(limits) {}

  bool null() { return put(nullptr, 0); }
  bool boolean(bool v) { return put(v, 0); }
  bool number_integer(number_integer_t v) { return put(v, 0); }
  bool number_unsigned(number_unsigned_t v) { return put(v, 0); }
  bool number_float(number_float_t v, const string_t&) { return put(v, 0); }
  bool string(string_t& v) {
    // A NUL would cut a path where the OS reads it (plan.png\u0000x opened plan.png) and a
    // message where it is printed; no field takes one.
    if (v.find('\0') != string_t::npos) {
      const std::string at = pointer_of_value();
      fail_input(source_, (at.empty() ? std::string("the document") : at) + ": " + kNulRefused);
    }
    return put(std::move(v), kStringObject + heap_string(v.size()));
  }
  bool binary(binary_t&) { return false; }  // JSON text has none

  bool start_object(std::size_t) { return open(Json::value_t::object); }
  bool start_array(std::size_t) { return open(Json::value_t::array); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(string_t& k) {
    if (k.find('\0') != string_t::npos) {
      const std::string at = pointer_of_top();
      fail_input(source_,
                 (at.empty() ? std::string() : at + ": ") + "a key with a NUL character (\\u0000); no field takes one");
    }
    Json& object = *stack_.back();
    if (object.contains(k))
      fail_input(source_, pointer_join(pointer_of_top(), k) + ": duplicate key (a key may appear once in an object)");
    charge(kMember + heap_string(k.size()));
    slot_ = &object[k];
    keys_.back() = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) {
    error_position_ = position;
    error_id_ = e.id;
    error_ = e.what();
    return false;
  }

  bool failed() const { return error_id_ != 0; }
  std::size_t error_position() const { return error_position_; }
  int error_id() const { return error_id_; }
  const std::string& error() const { return error_; }

 private:
  static constexpr const char* kNulRefused = "a string with a NUL character (\\u0000); no field takes one";

  // The pointer of the value about to be put: the next element of the array on top, or the
  // member whose key came last.
  std::string pointer_of_value() const {
    if (stack_.empty()) return "";
    const Json& top = *stack_.back();
    return top.is_array() ? pointer_join(pointer_of_top(), top.size()) : pointer_join(pointer_of_top(), keys_.back());
  }

  // The pointer of the value on top of the stack.
  std::string pointer_of_top() const {
    std::string p;
    for (std::size_t i = 0; i + 1 < stack_.size(); ++i)
      p = stack_[i]->is_array() ? pointer_join(p, stack_[i]->size() - 1) : pointer_join(p, keys_[i]);
    return p;
  }

  void charge(std::uint64_t bytes) {
    used_ += bytes;
    if (used_ > limits_.max_value_bytes)
      fail_input(source_, "holds more values than the limit for one JSON document allows (they would need over " +
                              format_bytes(limits_.max_value_bytes) +
                              " of memory; LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  }

  template <class V>
  Json* add(V&& v, std::uint64_t extra) {
    if (stack_.empty()) {
      charge(extra);
      root_ = Json(std::forward<V>(v));
      return &root_;
    }
    Json& top = *stack_.back();
    if (top.is_array()) {
      charge(kArraySlot + extra);
      top.emplace_back(std::forward<V>(v));
      return &top.back();
    }
    charge(extra);
    *slot_ = Json(std::forward<V>(v));
    return slot_;
  }

  template <class V>
  bool put(V&& v, std::uint64_t extra) {
    add(std::forward<V>(v), extra);
    return true;
  }

  bool open(Json::value_t type) {
    Json* added = add(type, kContainer);
    stack_.push_back(added);
    keys_.emplace_back();
    if (static_cast<int>(stack_.size()) > limits_.max_depth) {
      std::string where = pointer_of_top();
      fail_input(source_, (where.empty() ? std::string("the document") : where) +
                              ": arrays and objects nested deeper than " + std::to_string(limits_.max_depth) +
                              " levels (the limit, docs/limits.md)");
    }
    return true;
  }

  bool close() {
    stack_.pop_back();
    keys_.pop_back();
    return true;
  }

  Json& root_;
  const std::string& source_;
  const JsonLimits& limits_;
  std::vector<Json*> stack_;
  std::vector<std::string> keys_;  // per open container: the key of its member being read
  Json* slot_ = nullptr;
  std::uint64_t used_ = 0;
  std::size_t error_position_ = 0;
  int error_id_ = 0;
  std::string error_;
};

struct Parsed {
  Json value;
  std::string malformed;  // the message after "<source>: " when the text is not JSON
};

Parsed parse_checked(const std::string& text, const std::string& source, const JsonLimits& limits) {
  if (text.size() > limits.max_bytes)
    fail_input(source, "is " + std::to_string(text.size()) + " bytes, more than the limit of " +
                           format_bytes(limits.max_bytes) +
                           " for one JSON document (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  Parsed out;
  // nlohmann ends the input at a NUL byte, so "{}\0anything" would pass as "{}".
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    out.malformed = "malformed JSON at " + line_column(text, nul) + ": a NUL byte (JSON text holds none)";
    return out;
  }
  CheckedBuilder builder(out.value, source, limits);
  Json::sax_parse(text, &builder, Json::input_format_t::json, /*strict=*/true);
  if (!builder.failed()) return out;
  std::string msg = printable_bytes(builder.error());
  if (builder.error_id() == 406) {
    // A number too large for a double ("1e400"): out_of_range.406, "number overflow parsing '1e400'".
    if (const auto pos = msg.find("] "); pos != std::string::npos) msg = msg.substr(pos + 2);
    out.malformed = "malformed JSON: " + msg + " (numbers must fit in a double)";
    return out;
  }
  // Drop nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: " prefix.
  // The position is said once, by us, in line and column.
  if (msg.rfind("[json.exception.", 0) == 0)
    if (const auto pos = msg.find("] "); pos != std::string::npos) msg = msg.substr(pos + 2);
  if (msg.rfind("parse error", 0) == 0)
    if (const auto pos = msg.find(": "); pos != std::string::npos) msg = msg.substr(pos + 2);
  const std::size_t byte = builder.error_position();
  out.malformed = "malformed JSON at " + line_column(text, byte == 0 ? 0 : byte - 1) + ": " + msg;
  return out;
}

}  // namespace

JsonLimits default_json_limits() {
  JsonLimits l;
  l.max_bytes = memory_budget() / 8;
  l.max_value_bytes = memory_budget() / 2;
  return l;
}

Json parse_json_text(const std::string& text, const std::string& source, const JsonLimits& limits) {
  Parsed p = parse_checked(text, source, limits);
  if (!p.malformed.empty()) fail_input(source, p.malformed);
  return std::move(p.value);
}

std::optional<Json> parse_json_if_json(const std::string& text, const std::string& source, const JsonLimits& limits) {
  Parsed p = parse_checked(text, source, limits);
  if (!p.malformed.empty()) return std::nullopt;
  return std::move(p.value);
}

Json parse_json_file(const std::filesystem::path& path, const JsonLimits& limits) {
  const Activity reading("reading " + path.string());
  const std::string bytes = read_input_file(path, limits.max_bytes, "for one JSON document", "a JSON file");
  return parse_json_text(bytes, path.string(), limits);
}

int json_depth(const Json& v) {
  int deepest = 0;
  std::vector<std::pair<const Json*, int>> todo{{&v, 0}};
  while (!todo.empty()) {
    const auto [j, d] = todo.back();
    todo.pop_back();
    if (!j->is_structured()) continue;
    deepest = std::max(deepest, d + 1);
    for (const auto& child : *j) todo.emplace_back(&child, d + 1);
  }
  return deepest;
}

}  // namespace lp
