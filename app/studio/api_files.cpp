// The workspace's files: listing, reading, uploads (checked by the CLI's loaders before they
// appear), saved configs, and the guide as the optimizer sees it, with its z_LB.
#include <algorithm>
#include <atomic>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "app/studio/api_error.h"
#include "app/studio/studio.h"
#include "framework/core/error.h"
#include "framework/core/output_file.h"
#include "framework/core/temporaries.h"
#include "framework/image/guide.h"
#include "framework/image/image_io.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/optimize/config.h"
#include "framework/render/shape_loader.h"
#include "framework/shape/assimp_loader.h"
#include "framework/shape/gltf_loader.h"
#include "lightplan/build_info.h"
#include "strategies/registry.h"

namespace lp::studio {

namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

// What the page offers a file as, from its name.
std::string kind_of(const fs::path& p) {
  const std::string e = lower_extension(p);
  if (e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".tif" || e == ".tiff" || e == ".exr") return "image";
  if (e == ".glb" || e == ".gltf" || is_assimp_shape(p.string())) return "shape";
  if (e == ".json") return p.string().ends_with(".pattern.json") ? "pattern" : "config";
  if (e == ".h5") return p.filename() == "index.h5" ? "sweep" : p.filename() == "animation.h5" ? "animation" : "run";
  if (e == ".mp4") return "video";
  return "other";
}

std::string content_type_of(const fs::path& p) {
  const std::string e = lower_extension(p);
  if (e == ".png") return "image/png";
  if (e == ".jpg" || e == ".jpeg") return "image/jpeg";
  if (e == ".json" || e == ".gltf") return "application/json";
  if (e == ".mp4") return "video/mp4";
  return "application/octet-stream";
}

std::string read_bytes(const fs::path& p, std::size_t limit) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec) refuse(404, "cannot read the file");
  if (size > limit)
    refuse(413, "the file has " + std::to_string(size) + " bytes: the limit is " + std::to_string(limit));
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::atomic<int> g_upload_serial{0};

// A guide reader's peak (docs/limits.md: the stored bytes, taken as 4 a pixel, plus 20 for its
// float copies; a reader of more refuses what passes the budget by itself).
std::uint64_t guide_reader_bytes(ImageSize native) {
  return static_cast<std::uint64_t>(native.width) * static_cast<std::uint64_t>(native.height) * (4 + 20);
}

// What checking an upload of `kind` allocates beyond its body (which the server reserved as it
// arrived). A shape: at most one triangle per 12 bytes of file (three 32-bit indices), each
// kBytesPerTriangle once loaded (a file of 8- or 16-bit indices can hold more: the loader's own
// triangle cap stays the bound). JSON: nlohmann keeps 16 bytes a value, and the densest text
// spends 2 on one ("0,"), with the array's growth another 2x.
std::uint64_t upload_check_bytes(const std::string& kind, const std::string& body, const std::string& name) {
  if (kind == "image") return guide_reader_bytes(probe_image_bytes(body, name));
  if (kind == "shape") return body.size() / 12 * kBytesPerTriangle;
  if (kind == "config" || kind == "pattern") return body.size() * 16;
  return 0;
}

}  // namespace

ApiResponse Studio::info(const ApiRequest&) {
  return json_response({{"version", build::version},
                        {"commit", build::git_commit},
                        {"workspace", workspace_.root().string()},
                        {"max_body", options_.max_body},
                        {"max_upload", options_.max_upload},
                        {"max_running", options_.max_running},
                        {"strategies", strategy_names()},
                        {"default_strategy", kDefaultStrategy},
                        {"objectives", objective_names()},
                        {"default_objective", kDefaultObjective}});
}

ApiResponse Studio::files(const ApiRequest& r) {
  const std::string want = param(r, "kind", "");
  Json list = Json::array();
  std::error_code ec;
  // Symlinks are listed as what they are but never followed out: the walk does not enter them.
  auto it = fs::recursive_directory_iterator(workspace_.root(), fs::directory_options::skip_permission_denied, ec);
  std::size_t seen = 0;
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (++seen > 20000) break;
    const fs::path rel = it->path().lexically_relative(workspace_.root());
    if (rel.begin()->string().starts_with(".") ||
        rel.filename().string().starts_with(".")) {  // .studio, dot names, uploads loading
      if (it->is_directory(ec)) it.disable_recursion_pending();
      continue;
    }
    if (it.depth() >= 5) it.disable_recursion_pending();
    if (!it->is_regular_file(ec) || it->is_symlink(ec)) continue;
    const std::string kind = kind_of(rel);
    if (!want.empty() && kind != want) continue;
    list.push_back({{"path", rel.generic_string()}, {"kind", kind}, {"bytes", it->file_size(ec)}});
    if (list.size() >= 5000) break;
  }
  std::sort(list.begin(), list.end(), [](const Json& a, const Json& b) { return a["path"] < b["path"]; });
  return json_response({{"files", list}});
}

ApiResponse Studio::file(const ApiRequest& r) {
  const fs::path p = workspace_.existing(required(r, "path"));
  ApiResponse out;
  out.body = read_bytes(p, std::size_t{256} << 20);
  out.content_type = content_type_of(p);
  return out;
}

ApiResponse Studio::upload(const ApiRequest& r) {
  const std::string rel = required(r, "path");
  if (r.body.size() > options_.max_upload)
    refuse(413, "upload of " + std::to_string(r.body.size()) + " bytes: the limit is " +
                    std::to_string(options_.max_upload));
  MadeFolders made;  // taken back if the upload is refused
  const fs::path target = workspace_.output(rel, true, &made);
  const bool overwrite = param(r, "overwrite", "0") == "1";
  std::error_code ec;
  if (fs::exists(target, ec) && !overwrite)
    refuse(409, rel + ": already exists (upload with overwrite=1 to replace it)");
  const std::string kind = kind_of(target);
  Json result = {{"path", rel}, {"kind", kind}, {"bytes", r.body.size()}};
  const MemoryLedger::Hold hold = reserve_for_request(upload_check_bytes(kind, r.body, rel), "the upload " + rel);
  if (kind == "image") {
    const Image g = decode_guide(r.body, rel);
    result["width"] = g.width;
    result["height"] = g.height;
    result["z_lb"] = binary_lower_bound(g);
    write_file_atomic(target, r.body);
  } else if (kind == "config" || kind == "pattern") {
    if (!parse_json_text(r.body, rel).is_object()) refuse(400, rel + ": expected a JSON object");
    write_file_atomic(target, r.body);
  } else if (kind == "shape") {
    // The loader reads a file: the upload waits under a hidden name beside its target until it
    // loads, so a .gltf finds the .bin (and images) it names in the folder it goes to.
    const fs::path staged =
        target.parent_path() / (".upload-" + std::to_string(::getpid()) + "-" + std::to_string(g_upload_serial++) +
                                "-" + target.filename().string());
    struct Cleanup {
      fs::path file;
      std::string name;
      int slot;
      ~Cleanup() {
        forget_temporary(slot);
        std::error_code e;
        fs::remove(file, e);
      }
    } cleanup{staged, staged.string(), -1};
    cleanup.slot = remember_temporary(cleanup.name.c_str());  // a signal removes it too
    write_file_atomic(staged, r.body);
    try {
      const ShapePtr shape = load_shape(staged.string());
      std::vector<std::string> warnings = shape->warnings;
      for (auto& w : warnings)
        for (std::size_t at; (at = w.find(staged.string())) != std::string::npos;)
          w.replace(at, staged.string().size(), rel);
      result["warnings"] = warnings;
    } catch (const InputError& e) {
      std::string m = e.what();
      for (std::size_t at; (at = m.find(staged.string())) != std::string::npos;)
        m.replace(at, staged.string().size(), rel);
      refuse(400, m);
    }
    fs::rename(staged, target, ec);
    if (ec) fail_output(rel, ec.message());
  } else {
    refuse(415, rel +
                    ": uploads are guide images (.png .jpg .tif .exr), shapes (.glb .gltf .fbx .obj .dae .ply .stl "
                    ".3ds) or configs (.json)");
  }
  made.keep();
  return json_response(result, 201);
}

ApiResponse Studio::save_config(const ApiRequest& r) {
  const Json body = body_json(r);
  if (!body.contains("path") || !body["path"].is_string()) refuse(400, "/path: expected the config's file name");
  if (!body.contains("config") || !body["config"].is_object()) refuse(400, "/config: expected the config object");
  const std::string rel = body["path"];
  if (lower_extension(rel) != ".json") refuse(400, rel + ": a config's name ends in .json");
  bool overwrite = false;
  if (body.contains("overwrite")) {
    if (!body["overwrite"].is_boolean()) refuse(400, "/overwrite: expected true or false");
    overwrite = body["overwrite"].get<bool>();
  }
  // Upload's rule, and never a file a run owns: NAME.pattern.json is the pattern a run wrote.
  const std::string name = fs::path(rel).filename().string();
  if (name.size() > 13 && name.compare(name.size() - 13, 13, ".pattern.json") == 0)
    refuse(409, rel + ": a .pattern.json name is a run's pattern file; name the config otherwise");
  const fs::path target = workspace_.output(rel, true);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(target, ec)) && !overwrite)
    refuse(409, rel + ": already exists (save with \"overwrite\": true to replace it)");
  refuse_if_a_job_writes(target);
  write_file_atomic(target, body["config"].dump(2) + "\n");
  return json_response({{"path", rel}}, 201);
}

ApiResponse Studio::guide(const ApiRequest& r, bool png) {
  // The query is the config's guide block, read by the optimizer's own reader.
  Json block = {{"path", required(r, "path")}};
  for (const char* key : {"channel", "aspect"})
    if (r.params.count(key)) block[key] = param(r, key);
  if (r.params.count("invert")) block["invert"] = param(r, "invert") == "true" || param(r, "invert") == "1";
  const fs::path real = workspace_.existing(block["path"]);
  fs::path path;
  GuideOptions options;
  read_guide_block(block, "guide", workspace_.root(), path, options);
  const ImageSize native = probe_image_size(real, options.max_side);
  int width = 0, height = 0;
  const std::string size = param(r, "size", "");
  if (size.empty()) {
    default_render_size(native.width, native.height, 512, width, height);
  } else {
    char tail = 0;
    if (std::sscanf(size.c_str(), "%dx%d%c", &width, &height, &tail) != 2 || width < 1 || height < 1 || width > 4096 ||
        height > 4096)
      refuse(400, "size '" + size + "': expected WxH with both in [1, 4096]");
  }
  // The reader's peak, then the answer.
  const std::uint64_t need =
      guide_reader_bytes(native) + static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) * 8;
  const MemoryLedger::Hold hold =
      reserve_for_request(need, block["path"].get<std::string>() + " (" + std::to_string(native.width) + "x" +
                                    std::to_string(native.height) + ")");
  const Image g = load_guide(real, width, height, options);
  if (png) {
    ApiResponse out;
    out.body = encode_png(g);
    out.content_type = "image/png";
    return out;
  }
  return json_response({{"path", block["path"]},
                        {"width", width},
                        {"height", height},
                        {"native_width", native.width},
                        {"native_height", native.height},
                        {"z_lb", binary_lower_bound(g)}});
}

}  // namespace lp::studio
