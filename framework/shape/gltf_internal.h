#pragma once
// The glTF loader's two halves, split so each stays small: gltf_source.cpp turns untrusted bytes
// into a tinygltf::Model that tinygltf parsed from JSON we checked first; gltf_flatten.cpp checks
// that model's buffers, views and accessors and flattens the reachable primitives into one mesh.
#include <filesystem>
#include <string>

#include <tiny_gltf.h>

#include "framework/shape/gltf_loader.h"

namespace lp::gltf_detail {

// Reads a whole regular file, refusing directories and anything over `cap` bytes.
std::string read_file_capped(const std::filesystem::path& path, std::size_t cap, const std::string& where);

// A string for messages: quoted, control characters shown as \xNN so the message stays one line.
std::string quoted(const std::string& s);
// tinygltf's own percent-decoding (dlib's urldecode: "+" is a space), so we check the path it opens.
std::string uri_decode(const std::string& s);
// tinygltf's JoinPath: the exact string it hands the file-system callbacks.
std::string join_like_tinygltf(const std::string& dir, const std::string& file);
// ASCII case-insensitive prefix test; `prefix` is lower case.
bool starts_with_ci(const std::string& s, const std::string& prefix);
// Refuses (InputError at `where`) a file URI that is absolute, has a scheme, a ".." segment, a shell
// or control character, in its raw or decoded form.
void check_file_uri(const std::string& raw, const std::string& where);
// Whether `p` is `root` or below it, both already canonical.
bool is_inside(const std::filesystem::path& root, const std::filesystem::path& p);

tinygltf::Model parse_model(const std::string& bytes, const std::string& name, const std::filesystem::path& base_dir,
                            const GltfLimits& limits);

GltfMesh flatten_model(const tinygltf::Model& model, const std::string& name, const GltfLimits& limits);

}  // namespace lp::gltf_detail
