// URI checks for untrusted assets. A URI is checked raw and as tinygltf will decode it, so that
// percent-encoding ("%2e%2e", "%24(...)") hides nothing.
#include "framework/shape/gltf_internal.h"

#include <cctype>
#include <cstring>

#include "framework/core/error.h"

namespace lp::gltf_detail {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

// tinygltf's own decoding (dlib's urldecode), so we check the very path it will open.
std::string uri_decode(const std::string& s) {
  auto hex = [](unsigned char ch) -> unsigned char {
    if (ch >= '0' && ch <= '9') return ch - '0';
    if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
    if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
    return 0;
  };
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && s.size() > i + 2) {
      out += static_cast<char>((hex(s[i + 1]) << 4) | hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// Same rule as tinygltf's JoinPath: the string it will hand our callbacks.
std::string join_like_tinygltf(const std::string& dir, const std::string& file) {
  if (dir.empty()) return file;
  return dir.back() == '/' ? dir + file : dir + "/" + file;
}

bool starts_with_ci(const std::string& s, const std::string& prefix) {
  if (s.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[i])) != prefix[i]) return false;
  return true;
}

// Checks a file URI in both its raw and decoded forms (so "%2e%2e" counts as "..").
void check_file_uri(const std::string& raw, const std::string& where) {
  const std::string decoded = uri_decode(raw);
  for (const std::string* form : {&raw, &decoded}) {
    const std::string& s = *form;
    const std::string what = "uri " + quoted(raw);
    for (unsigned char ch : s) {
      if (ch < 0x20 || ch == 0x7f) fail_input(where, what + " contains a control character");
      if (std::strchr("$`;|&<>*?~{}\\", ch) && ch != 0)
        fail_input(where, what + " contains the shell character '" + std::string(1, static_cast<char>(ch)) + "'");
    }
    std::size_t k = 0;
    if (!s.empty() && std::isalpha(static_cast<unsigned char>(s[0]))) {
      while (k < s.size() &&
             (std::isalnum(static_cast<unsigned char>(s[k])) || s[k] == '+' || s[k] == '-' || s[k] == '.'))
        ++k;
      if (k < s.size() && s[k] == ':')
        fail_input(where, what + " has the scheme \"" + s.substr(0, k + 1) +
                              "\" (only data: URIs and relative paths are allowed)");
    }
    if (!s.empty() && s[0] == '/') fail_input(where, what + " is an absolute path");
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = std::min(s.find('/', start), s.size());
      if (s.compare(start, end - start, "..") == 0) fail_input(where, what + " contains a \"..\" segment");
      start = end + 1;
    }
  }
  if (decoded.empty()) fail_input(where, "uri is empty");
}

bool is_inside(const std::filesystem::path& root, const std::filesystem::path& p) {
  auto r = root.begin(), q = p.begin();
  for (; r != root.end(); ++r, ++q) {
    if (r->empty()) continue;  // a trailing separator
    if (q == p.end() || *r != *q) return false;
  }
  return true;
}

}  // namespace lp::gltf_detail
