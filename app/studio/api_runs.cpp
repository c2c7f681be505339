// The workspace's runs: run files and sweep indexes with their summaries, a run's z curve (for
// overlays), its config, snapshots and animation record, and its final pattern or a snapshot as
// an image. Files are read as SWMR readers, so live and killed runs show what they hold.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "app/studio/api_error.h"
#include "app/studio/studio.h"
#include "app/sweep/run_file.h"
#include "framework/core/error.h"
#include "framework/core/json_document.h"
#include "framework/image/guide.h"
#include "framework/image/image_io.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/optimize/config.h"
#include "framework/render/frame_renderer.h"
#include "framework/render/shape_loader.h"
#include "framework/track/hdf5_read.h"
#include "framework/track/run_pattern.h"

namespace lp::studio {

namespace fs = std::filesystem;
using h5::check;
using h5::Handle;

namespace {

// What GET /api/runs/pattern.png holds a pixel: the coverage image (4 bytes), the PNG writer's
// copy of its values (4), the PNG's bytes and their copies into the answer (at most a grey byte
// each, four times), rounded up; an instance: its projected outline and bounds in the renderer
// (an instance of a shape with many vertices takes more: docs/limits.md caps those).
constexpr std::uint64_t kPatternPngBytesPerPixel = 16;
constexpr std::uint64_t kPatternPngBytesPerInstance = 256;

std::uint64_t pixels_of(std::uint64_t width, std::uint64_t height) { return width * height; }

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string attribute_or(hid_t object, const char* name, const std::string& fallback = "") {
  try {
    return H5Aexists(object, name) > 0 ? h5::get_string_attribute(object, name) : fallback;
  } catch (const std::exception&) {
    return fallback;
  }
}

std::vector<std::string> read_strings(hid_t file, const char* name) {
  Handle d(check(H5Dopen2(file, name, H5P_DEFAULT), name), H5Dclose);
  Handle space(check(H5Dget_space(d), name), H5Sclose);
  hsize_t n = 0;
  if (H5Sget_simple_extent_dims(space, &n, nullptr) != 1) throw std::runtime_error(std::string(name) + " is not 1-D");
  std::vector<char*> raw(n, nullptr);
  Handle type = h5::vl_string_type();
  if (n) h5::check_status(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()), name);
  std::vector<std::string> out;
  for (char* s : raw) out.emplace_back(s ? s : "");
  if (n) H5Dvlen_reclaim(type, space, H5P_DEFAULT, raw.data());
  return out;
}

// The group a layer of the run lives in: the root of a flat run, /layers/<k> of a layered one.
std::string group_of(hid_t file, int layer) {
  if (H5Lexists(file, "layers", H5P_DEFAULT) <= 0) {
    if (layer != 0) refuse(404, "the run has no layers");
    return "";
  }
  const auto count = h5::number_attribute<std::int64_t>(file, "layers", H5T_NATIVE_INT64, 0);
  if (layer < 0 || layer >= count) refuse(404, "layer " + std::to_string(layer) + " is not in the run");
  return "/layers/" + std::to_string(layer);
}

int index_param(const std::string& text, const char* name) {
  if (text.empty()) return 0;
  char tail = 0;
  int k = 0;
  if (std::sscanf(text.c_str(), "%d%c", &k, &tail) != 1 || k < 0)
    refuse(400, std::string(name) + " '" + text + "': expected 0, 1, ...");
  return k;
}

int layer_param(const std::string& text) { return index_param(text, "layer"); }

// A file the client named as a run: one HDF5 cannot open (any upload can have a run's name)
// is the client's 400 (open_reader's InputError), not the server's 500.
Handle open_run_file(const std::string& rel, const fs::path& path) { return h5::open_reader(path, rel); }

}  // namespace

std::string Studio::run_z_label(hid_t group) const {
  // Files from before the quality reference recorded only z_lower_bound: z_LB.
  try {
    if (H5Aexists(group, "quality_reference_label") > 0) return attribute_or(group, "quality_reference_label", "z_LB");
  } catch (const std::exception&) {
  }
  return "z_LB";
}

double Studio::run_z_lb(const fs::path& path, hid_t group) const {
  // The run's quality reference (docs/run-file-format.md: z_LB, or density's z_ht, named by
  // run_z_label()); before that attribute, its z_lower_bound: NaN where its objective knew no
  // bound. A run file written before either (mean_abs, the only objective then) gets the guide's
  // binary z_LB at its size.
  try {
    if (H5Aexists(group, "quality_reference") > 0)
      return h5::number_attribute<double>(group, "quality_reference", H5T_NATIVE_DOUBLE, NAN);
    if (H5Aexists(group, "z_lower_bound") > 0)
      return h5::number_attribute<double>(group, "z_lower_bound", H5T_NATIVE_DOUBLE, NAN);
    // The guide's own path (absolute, as the run recorded it) read with its config's options.
    const Json doc = parse_json_text(attribute_or(group, "config", "{}"), path.string() + ": /config");
    fs::path guide = attribute_or(group, "guide_path");
    fs::path ignored;
    GuideOptions options;
    if (doc.is_object() && doc.contains("guide"))
      read_guide_block(doc["guide"], "run", path.parent_path(), ignored, options);
    if (guide.empty() || !workspace_.contains(guide)) return NAN;
    Handle pg(check(H5Gopen2(group, "pattern", H5P_DEFAULT), "pattern"), H5Gclose);
    const auto w = h5::number_attribute<std::int64_t>(pg, "width", H5T_NATIVE_INT64, 0);
    const auto h = h5::number_attribute<std::int64_t>(pg, "height", H5T_NATIVE_INT64, 0);
    if (w < 1 || h < 1 || w > 16384 || h > 16384) return NAN;
    return binary_lower_bound(load_guide(guide, static_cast<int>(w), static_cast<int>(h), options));
  } catch (const std::exception&) {
    return NAN;
  }
}

Json Studio::run_summary(const fs::path& path) const {
  const std::string rel = workspace_.relative(path);
  std::error_code ec;
  const auto stamp = static_cast<std::int64_t>(fs::last_write_time(path, ec).time_since_epoch().count());
  {
    std::lock_guard lock(cache_mutex_);
    const auto it = run_cache_.find(rel);
    if (it != run_cache_.end() && it->second.first == stamp) return it->second.second;
  }
  Json s = {{"path", rel}};
  try {
    if (path.filename() == "index.h5") {
      s["kind"] = "sweep";
      Handle file = h5::open_reader(path);
      s["name"] = attribute_or(file, "name");
      Json rows = Json::array();
      const auto ids = read_strings(file, "/summary/id"), status = read_strings(file, "/summary/status"),
                 files = read_strings(file, "/summary/file");
      const auto z = h5::read_vector<double>(file, "/summary/z_final", H5T_NATIVE_DOUBLE);
      const auto wall = h5::read_vector<double>(file, "/summary/wall_s", H5T_NATIVE_DOUBLE);
      for (std::size_t i = 0;
           i < ids.size() && i < status.size() && i < files.size() && i < z.size() && i < wall.size(); ++i)
        rows.push_back({{"id", ids[i]},
                        {"status", status[i]},
                        {"file", workspace_.relative(path.parent_path() / files[i])},
                        {"z_final", number_or_null(z[i])},
                        {"wall_s", number_or_null(wall[i])}});
      s["runs"] = rows;
    } else if (path.filename() == "animation.h5") {
      s["kind"] = "animation";
      const RunFileInfo info = read_animation_file(path);
      s["status"] = info.status;
      s["frames"] = info.frames;
      s["z_static"] = number_or_null(info.z_static);
      s["z_mean"] = number_or_null(info.z_mean);
      s["z_worst"] = number_or_null(info.z_worst);
    } else {
      s["kind"] = "run";
      const RunFileInfo info = read_run_file(path, 0);
      Handle file = h5::open_reader(path);
      s["status"] = info.status;
      s["stop_reason"] = info.stop_reason;
      s["z_final"] = number_or_null(info.z_final);
      s["wall_s"] = number_or_null(info.wall_s);
      s["iterations"] = info.iterations;
      s["evaluations"] = info.evaluations;
      s["start_time"] = attribute_or(file, "start_time");
      s["config"] = attribute_or(file, "config");
      const bool layered = H5Lexists(file, "layers", H5P_DEFAULT) > 0;
      s["layers"] = layered ? h5::number_attribute<std::int64_t>(file, "layers", H5T_NATIVE_INT64, 0) : 1;
      if (layered) {
        Handle first(check(H5Gopen2(file, "/layers/0", H5P_DEFAULT), "/layers/0"), H5Gclose);
        s["strategy"] = attribute_or(first, "strategy");
      } else {
        s["strategy"] = attribute_or(file, "strategy");
        const double lb = run_z_lb(path, file);
        s["z_lb"] = number_or_null(lb);  // the reference z is read against, named by z_lb_label
        s["z_lb_label"] = run_z_label(file);
        s["z_ratio"] = number_or_null(info.z_final / lb);
      }
    }
  } catch (const InputError& e) {
    s["status"] = "unreadable";
    s["error"] = workspace_.strip(e.what());
  } catch (const std::exception& e) {
    s["status"] = "unreadable";
  }
  if (s.value("status", "") != "running") {
    std::lock_guard lock(cache_mutex_);
    if (run_cache_.size() > 4096) run_cache_.clear();
    run_cache_[rel] = {stamp, s};
  }
  return s;
}

ApiResponse Studio::runs(const ApiRequest&) {
  Json list = Json::array();
  std::error_code ec;
  auto it = fs::recursive_directory_iterator(workspace_.root(), fs::directory_options::skip_permission_denied, ec);
  std::size_t seen = 0;
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (++seen > 20000 || list.size() >= 2000) break;
    const fs::path rel = it->path().lexically_relative(workspace_.root());
    if (rel.begin()->string().starts_with(".")) {
      if (it->is_directory(ec)) it.disable_recursion_pending();
      continue;
    }
    if (it.depth() >= 5) it.disable_recursion_pending();
    if (it->is_symlink(ec) || !it->is_regular_file(ec) || it->path().extension() != ".h5") continue;
    list.push_back(run_summary(it->path()));
  }
  std::sort(list.begin(), list.end(), [](const Json& a, const Json& b) { return a["path"] < b["path"]; });
  return json_response({{"runs", list}});
}

ApiResponse Studio::run_curve(const ApiRequest& r) {
  const fs::path path = workspace_.existing(required(r, "path"));
  const int layer = layer_param(param(r, "layer"));
  const long long max_points = std::clamp<long long>(std::atoll(param(r, "max_points", "4000").c_str()), 2, 100000);
  Handle file = open_run_file(required(r, "path"), path);
  const std::string g = group_of(file, layer);
  auto column = [&](const char* name) {
    try {
      return h5::read_iteration_column(file, g, name);
    } catch (const std::exception&) {
      refuse(400, required(r, "path") + ": has no " + g + "/iterations/" + name);
    }
  };
  const auto zr = column("z_reference"), zmin = column("z_min"), zmax = column("z_max"), evals = column("evaluations"),
             wall = column("wall_s"), iteration = column("iteration");
  const std::size_t n = std::min({zr.size(), zmin.size(), zmax.size(), evals.size(), wall.size(), iteration.size()});
  const std::size_t step = std::max<std::size_t>(1, (n + max_points - 1) / static_cast<std::size_t>(max_points));
  Json it = Json::array(), a = Json::array(), b = Json::array(), c = Json::array(), e = Json::array(),
       w = Json::array();
  for (std::size_t i = 0; i < n; i += step) {
    const std::size_t k = i + step >= n ? n - 1 : i;  // the last row always
    it.push_back(static_cast<std::int64_t>(iteration[k])), a.push_back(zr[k]), b.push_back(zmin[k]),
        c.push_back(zmax[k]), e.push_back(evals[k]), w.push_back(wall[k]);
  }
  Handle group(check(H5Oopen(file, g.empty() ? "/" : g.c_str(), H5P_DEFAULT), "group"), H5Oclose);
  return json_response({{"path", required(r, "path")},
                        {"layer", layer},
                        {"rows", n},
                        {"iteration", it},
                        {"z_reference", a},
                        {"z_min", b},
                        {"z_max", c},
                        {"evaluations", e},
                        {"wall_s", w},
                        {"z_lb", number_or_null(run_z_lb(path, group))},
                        {"z_lb_label", run_z_label(group)}});
}

ApiResponse Studio::run_detail(const ApiRequest& r) {
  const fs::path path = workspace_.existing(required(r, "path"));
  Json d = run_summary(path);
  if (d.value("kind", "") != "run" || d.value("status", "") == "unreadable") return json_response(d);
  Handle file = open_run_file(required(r, "path"), path);
  const std::string g = group_of(file, layer_param(param(r, "layer")));
  try {
    d["snapshots"] = h5::read_vector<std::int64_t>(file, (g + "/references/iteration").c_str(), H5T_NATIVE_INT64);
  } catch (const std::exception&) {
    d["snapshots"] = Json::array();
  }
  d["snapshot_images"] =
      H5Lexists(file, (g.empty() ? "references" : (g + "/references").substr(1)).c_str(), H5P_DEFAULT) > 0 &&
      H5Lexists(file, (g + "/references/images").c_str(), H5P_DEFAULT) > 0;
  if (H5Lexists(file, "animation", H5P_DEFAULT) > 0) {
    const RunFileInfo a = read_animation_file(path);
    d["animation"] = {{"frames", a.frames},
                      {"z_static", number_or_null(a.z_static)},
                      {"z_mean", number_or_null(a.z_mean)},
                      {"z_worst", number_or_null(a.z_worst)},
                      {"status", a.status}};
  }
  return json_response(d);
}

ApiResponse Studio::run_pattern_png(const ApiRequest& r) {
  const std::string rel = required(r, "path");
  const fs::path path = workspace_.existing(rel);
  const int layer = layer_param(param(r, "layer"));
  const std::string snapshot = param(r, "snapshot", "");
  MemoryLedger::Hold hold;  // reserved once the size is known, kept until the PNG is made
  Image image;
  if (snapshot.empty()) {
    Handle file = open_run_file(rel, path);
    const bool layered = H5Lexists(file, "layers", H5P_DEFAULT) > 0;
    file.reset();
    RunLayer l;
    try {
      l = load_run_layer(path, layered ? std::to_string(layer) : "");
    } catch (const InputError&) {
      throw;                                 // the router's 400
    } catch (const std::runtime_error& e) {  // an HDF5 file that is no run file
      refuse(400, rel + ": not a run file (" + e.what() + ")");
    }
    for (const auto& s : l.pattern.shapes)
      if (s.rfind("builtin:", 0) != 0 && !workspace_.contains(s))
        refuse(403, rel + ": a shape is outside the workspace");
    hold = reserve_for_request(
        pixels_of(l.pattern.width, l.pattern.height) * kPatternPngBytesPerPixel +
            l.pattern.instances.size() * kPatternPngBytesPerInstance,
        rel + "'s pattern (" + std::to_string(l.pattern.width) + "x" + std::to_string(l.pattern.height) + ")");
    FrameRenderer renderer;
    renderer.coverage(l.pattern, load_shapes(l.pattern.shapes), 4, image);
  } else {
    const int k = index_param(snapshot, "snapshot");
    Handle file = open_run_file(rel, path);
    const std::string name = group_of(file, layer) + "/references/images";
    if (H5Lexists(file, (group_of(file, layer) + "/references").c_str() + 1, H5P_DEFAULT) <= 0 ||
        H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0)
      refuse(404, rel + ": has no snapshot images");
    Handle d(check(H5Dopen2(file, name.c_str(), H5P_DEFAULT), "images"), H5Dclose);
    H5Drefresh(d);
    Handle space(check(H5Dget_space(d), "images"), H5Sclose);
    hsize_t dims[3] = {0, 0, 0};
    if (H5Sget_simple_extent_dims(space, dims, nullptr) != 3) refuse(400, rel + ": images is not 3-D");
    if (static_cast<hsize_t>(k) >= dims[0]) refuse(404, "snapshot " + snapshot + " is not in the run");
    if (dims[1] < 1 || dims[2] < 1 || dims[1] > 4096 || dims[2] > 4096) refuse(400, rel + ": bad image size");
    hold = reserve_for_request(
        pixels_of(dims[2], dims[1]) * (kPatternPngBytesPerPixel + 1),
        rel + "'s snapshot " + snapshot + " (" + std::to_string(dims[2]) + "x" + std::to_string(dims[1]) + ")");
    std::vector<unsigned char> bytes(dims[1] * dims[2]);
    const hsize_t start[3] = {static_cast<hsize_t>(k), 0, 0}, count[3] = {1, dims[1], dims[2]};
    h5::check_status(H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr), "select");
    Handle mem(check(H5Screate_simple(3, count, nullptr), "memory space"), H5Sclose);
    h5::check_status(H5Dread(d, H5T_NATIVE_UCHAR, mem, space, H5P_DEFAULT, bytes.data()), "read image");
    image = Image(static_cast<int>(dims[2]), static_cast<int>(dims[1]), 1);
    for (std::size_t i = 0; i < bytes.size(); ++i) image.data[i] = bytes[i] / 255.0f;
  }
  ApiResponse out;
  out.body = encode_png(image);
  out.content_type = "image/png";
  return out;
}

}  // namespace lp::studio
