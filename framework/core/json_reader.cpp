#include "framework/core/json_reader.h"

#include <climits>
#include <cmath>
#include <cstdint>

#include "framework/core/error.h"

namespace lp {

namespace {

std::string type_name(const Json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  return "null";
}

// The longest prefix of `s` of at most `n` bytes that does not end inside a UTF-8 character: a
// cut by bytes alone leaves half a character, which nlohmann refuses to dump (type_error.316)
// and which no terminal shows.
std::string utf8_prefix(const std::string& s, std::size_t n) {
  if (s.size() <= n) return s;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return s.substr(0, n);
}

// Writes `v` compactly into `out`, stopping once `out` is longer than `limit`: a value of a
// hundred million elements must not be serialized to quote its first sixty characters.
// Sets `cut` when a string was shortened, which the length of `out` alone cannot tell once the
// cut backs off to a character boundary.
void excerpt_into(const Json& v, std::string& out, std::size_t limit, bool& cut) {
  if (out.size() > limit) return;
  if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    cut = cut || s.size() > limit;
    out += Json(utf8_prefix(s, limit)).dump();
  } else if (v.is_array()) {
    out += '[';
    bool first = true;
    for (const auto& e : v) {
      if (out.size() > limit) return;
      if (!first) out += ',';
      first = false;
      excerpt_into(e, out, limit, cut);
    }
    out += ']';
  } else if (v.is_object()) {
    out += '{';
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (out.size() > limit) return;
      if (!first) out += ',';
      first = false;
      out += Json(it.key()).dump() + ':';
      excerpt_into(it.value(), out, limit, cut);
    }
    out += '}';
  } else {
    out += v.dump();
  }
}

}  // namespace

std::string json_excerpt(const Json& v) {
  std::string s;
  bool cut = false;
  excerpt_into(v, s, 60, cut);
  if (cut || s.size() > 60) s = utf8_prefix(s, 57) + "...";
  return s;
}

std::string pointer_join(const std::string& base, const std::string& key) {
  std::string esc;
  for (char c : key) {
    if (c == '~') esc += "~0";
    else if (c == '/') esc += "~1";
    else esc += c;
  }
  return base + "/" + esc;
}

std::string pointer_join(const std::string& base, std::size_t index) { return base + "/" + std::to_string(index); }

double read_finite(const Json& v, const std::string& source, const std::string& pointer) {
  if (!v.is_number()) fail_input(source, pointer + " = " + json_excerpt(v) + ": must be a number, not " + type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail_input(source, pointer + " = " + quote_number(d) + ": must be a finite number");
  return d;
}

ObjectReader::ObjectReader(const Json& obj, std::string source, std::string pointer)
    : obj_(obj), source_(std::move(source)), pointer_(std::move(pointer)) {
  if (!obj_.is_object()) {
    fail_input(source_, (pointer_.empty() ? std::string("the document") : pointer_) + " = " + json_excerpt(obj_) +
                            ": must be an object, not " + type_name(obj_));
  }
}

bool ObjectReader::has(const std::string& key) const { return obj_.contains(key); }

const Json* ObjectReader::find(const std::string& key) {
  known_.insert(key);
  auto it = obj_.find(key);
  return it == obj_.end() ? nullptr : &*it;
}

std::string ObjectReader::pointer(const std::string& key) const { return pointer_join(pointer_, key); }

void ObjectReader::fail(const std::string& key, const std::string& what) const {
  auto it = obj_.find(key);
  std::string where = pointer(key);
  if (it != obj_.end()) where += " = " + json_excerpt(*it);
  fail_input(source_, where + ": " + what);
}

double ObjectReader::number(const std::string& key, double fallback) {
  const Json* v = find(key);
  return v ? read_finite(*v, source_, pointer(key)) : fallback;
}

double ObjectReader::number(const std::string& key) {
  if (!has(key)) fail_input(source_, pointer(key) + ": required number is missing");
  return number(key, 0.0);
}

long long ObjectReader::integer(const std::string& key, long long fallback) {
  const Json* v = find(key);
  if (!v) return fallback;
  // nlohmann keeps 2^63 and above as unsigned; as a long long it would turn negative.
  if (v->is_number_unsigned() && v->get<std::uint64_t>() > static_cast<std::uint64_t>(LLONG_MAX))
    fail(key, "is too large (at most " + std::to_string(LLONG_MAX) + ")");
  if (v->is_number_integer()) return v->get<long long>();
  if (v->is_number_float()) {
    const double d = v->get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9e15) return static_cast<long long>(d);
  }
  fail(key, "must be an integer, not " + type_name(*v));
}

long long ObjectReader::integer(const std::string& key) {
  if (!has(key)) fail_input(source_, pointer(key) + ": required integer is missing");
  return integer(key, 0);
}

std::uint64_t ObjectReader::unsigned_integer(const std::string& key, std::uint64_t fallback) {
  const Json* v = find(key);
  if (!v) return fallback;
  if (v->is_number_unsigned()) return v->get<std::uint64_t>();
  // Parsed text holds non-negative integers as unsigned; a document built in code (the studio's,
  // a binding's) may hold them signed.
  if (v->is_number_integer() && v->get<long long>() >= 0) return static_cast<std::uint64_t>(v->get<long long>());
  if (v->is_number_float()) {
    const double d = v->get<double>();
    if (d >= 0 && d == std::floor(d) && d < 9e15) return static_cast<std::uint64_t>(d);
  }
  fail(key, "must be an integer in [0, " + std::to_string(UINT64_MAX) + "]");
}

bool ObjectReader::boolean(const std::string& key, bool fallback) {
  const Json* v = find(key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail(key, "must be true or false, not " + type_name(*v));
  return v->get<bool>();
}

std::string ObjectReader::string(const std::string& key, const std::string& fallback) {
  const Json* v = find(key);
  if (!v) return fallback;
  if (!v->is_string()) fail(key, "must be a string, not " + type_name(*v));
  return v->get<std::string>();
}

std::string ObjectReader::string(const std::string& key) {
  if (!has(key)) fail_input(source_, pointer(key) + ": required string is missing");
  return string(key, "");
}

ObjectReader ObjectReader::object(const std::string& key) {
  const Json* v = find(key);
  if (!v) fail_input(source_, pointer(key) + ": required object is missing");
  return ObjectReader(*v, source_, pointer(key));
}

void ObjectReader::allow(std::initializer_list<const char*> keys) {
  for (const char* k : keys) known_.insert(k);
}

void ObjectReader::finish() const {
  for (auto it = obj_.begin(); it != obj_.end(); ++it) {
    if (known_.count(it.key())) continue;
    std::string list;
    for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
    fail_input(source_, pointer(it.key()) + ": unknown key (expected one of: " + list + ")");
  }
}

}  // namespace lp
