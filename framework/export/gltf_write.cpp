// Writing a built scene: tinygltf serializes, we own the files. tinygltf's file writers ignore
// write errors (a full disk would leave a truncated file that looks done), so .glb and embedded
// .gltf go through our own stream into an OutputFile and are checked before the rename.
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <fstream>
#include <stdexcept>

#include "framework/core/error.h"
#include "framework/core/output_file.h"
#include "framework/export/gltf_export.h"

namespace lp {

namespace fs = std::filesystem;

namespace {

std::string percent_encode(const std::string& name) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

std::uintmax_t write_stream(tinygltf::Model& model, const fs::path& out, bool binary) {
  if (binary && !model.buffers.empty()) model.buffers[0].uri.clear();  // buffer 0 -> the BIN chunk
  OutputFile file(out);
  {
    errno = 0;
    std::ofstream s(file.temp_path(), std::ios::binary | std::ios::trunc);
    if (!s) fail_output(out.string(), errno_reason());
    tinygltf::TinyGLTF gltf;
    // Pretty-printed .gltf stays readable; the .glb JSON chunk is compact.
    if (!gltf.WriteGltfSceneToStream(&model, s, !binary, binary))
      throw std::runtime_error("tinygltf could not serialize " + out.string());
    s.close();  // flushes: a full disk shows here
    if (!s) fail_output(out.string(), errno_reason());
  }
  const std::uintmax_t size = fs::file_size(file.temp_path());
  file.commit();
  return size;
}

// A .gltf with its .bin: tinygltf writes the .bin itself (named by the buffer's uri, beside the
// .gltf), so both are written into a private folder beside the target and moved out, .bin first:
// a .gltf never names a .bin that is not whole.
std::uintmax_t write_external(tinygltf::Model& model, const fs::path& out) {
  const fs::path bin = external_bin_path(out);
  const fs::path dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  std::string stage_name = ".";  // built in steps: GCC 12 warns falsely (-Wrestrict) on "." + string
  stage_name += out.filename().string();
  stage_name += ".tmp-" + std::to_string(::getpid());
  const fs::path stage = dir / stage_name;
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } cleanup{stage};
  fs::create_directory(stage);
  // The URI is percent-encoded (a name with spaces is not a valid URI reference); tinygltf writes
  // the file under that same string, so the staged name is the encoded one.
  const std::string uri = percent_encode(bin.filename().string());
  if (!model.buffers.empty()) model.buffers[0].uri = uri;
  tinygltf::TinyGLTF gltf;
  if (!gltf.WriteGltfSceneToFile(&model, (stage / out.filename()).string(), false, false, true, false))
    throw std::runtime_error("tinygltf could not write " + out.string());
  std::uintmax_t size = fs::file_size(stage / out.filename());
  if (!model.buffers.empty()) {
    const std::uintmax_t bin_size = fs::file_size(stage / uri);
    if (bin_size != model.buffers[0].data.size())
      throw std::runtime_error("writing " + bin.string() + " failed: " + std::to_string(bin_size) + " of " +
                               std::to_string(model.buffers[0].data.size()) + " bytes (disk full?)");
    fs::rename(stage / uri, bin);
    size += bin_size;
  }
  fs::rename(stage / out.filename(), out);
  return size;
}

}  // namespace

std::uintmax_t write_gltf_scene(tinygltf::Model& model, const fs::path& out, GltfContainer container) {
  switch (container) {
    case GltfContainer::Glb: return write_stream(model, out, true);
    case GltfContainer::GltfEmbedded: return write_stream(model, out, false);
    case GltfContainer::GltfExternal: return write_external(model, out);
  }
  throw std::logic_error("write_gltf_scene: unknown container");
}

}  // namespace lp
