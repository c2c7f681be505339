#include "framework/track/hdf5_read.h"

#include <limits>
#include <string>

#include "framework/core/error.h"
#include "framework/track/hdf5_heaps.h"

namespace lp::h5 {

namespace {

// An SWMR reader retries a metadata read whose checksum fails (the writer may be mid-flush),
// 100 times by default with a sleep that doubles each time: one damaged byte in a file nobody
// writes held the open for minutes. A few quick tries still cover a torn read of a live file.
constexpr unsigned kReadAttempts = 4;
// A file is walked before it is read; a hostile one could hold millions of links.
constexpr std::size_t kMaxLinks = 100000;

struct Walk {
  std::string problem;  // the first link or dataset that reaches outside the file
  std::size_t links = 0;
  ExternalLinks external = ExternalLinks::Refuse;
};

// The file an external link names, or "" if it cannot be read.
std::string external_file(hid_t group, const char* name, const H5L_info_t* info) {
  std::string buf(info->u.val_size, '\0');
  const char* file = nullptr;
  const char* object = nullptr;
  unsigned flags = 0;
  if (buf.empty() || H5Lget_val(group, name, buf.data(), buf.size(), H5P_DEFAULT) < 0 ||
      H5Lunpack_elink_val(buf.data(), buf.size(), &flags, &file, &object) < 0 || !file)
    return "";
  return file;
}

// A relative path without "..": a file in the linking file's folder or below it.
bool below_folder(const std::string& file) {
  if (file.empty()) return false;
  const std::filesystem::path p(file);
  if (p.is_absolute() || p.has_root_name()) return false;
  for (const auto& part : p)
    if (part == "..") return false;
  return true;
}

// Why a dataset reads from other files (a virtual dataset's sources, external raw storage), or "".
std::string dataset_problem(hid_t dataset) {
  Handle dcpl(H5Dget_create_plist(dataset), H5Pclose);
  if (dcpl < 0) return "cannot be opened";
  if (H5Pget_layout(dcpl) == H5D_VIRTUAL) return "is a virtual dataset (its data would come from other files)";
  if (H5Pget_external_count(dcpl) > 0) return "keeps its data in external files";
  return "";
}

std::string external_target(hid_t group, const char* name, const H5L_info_t* info) {
  std::string buf(info->u.val_size, '\0');
  const char* file = nullptr;
  const char* object = nullptr;
  unsigned flags = 0;
  if (buf.empty() || H5Lget_val(group, name, buf.data(), buf.size(), H5P_DEFAULT) < 0 ||
      H5Lunpack_elink_val(buf.data(), buf.size(), &flags, &file, &object) < 0 || !file || !object)
    return "";
  return std::string(" to ") + file + ":" + object;
}

herr_t visit_link(hid_t group, const char* name, const H5L_info_t* info, void* data) {
  auto& walk = *static_cast<Walk*>(data);
  const std::string where = std::string("/") + name;
  if (++walk.links > kMaxLinks) {
    walk.problem = "holds more than " + std::to_string(kMaxLinks) + " links (a run file holds a few dozen)";
    return 1;
  }
  if (info->type == H5L_TYPE_EXTERNAL) {
    // Not followed here: H5Lvisit does not cross into other files; the target is opened on use.
    if (walk.external == ExternalLinks::BelowItsFolder && below_folder(external_file(group, name, info))) return 0;
    walk.problem =
        where + " is an external link" + external_target(group, name, info) + "; a run file is read only from itself";
    return 1;
  }
  // A soft link names a path inside this file; anything under it is visited on its own path.
  if (info->type == H5L_TYPE_SOFT) return 0;
  if (info->type != H5L_TYPE_HARD) {
    walk.problem = where + " is a user-defined link, which lightplan does not follow";
    return 1;
  }
  Handle object(H5Oopen(group, name, H5P_DEFAULT), H5Oclose);
  if (object < 0) {
    walk.problem = where + " cannot be opened";
    return 1;
  }
  if (H5Iget_type(object) != H5I_DATASET) return 0;
  if (std::string p = dataset_problem(object); !p.empty()) {
    walk.problem = where + " " + p;
    return 1;
  }
  return 0;
}

hid_t open_file(const std::filesystem::path& path) {
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "create file access properties"), H5Pclose);
  check_status(H5Pset_metadata_read_attempts(fapl, kReadAttempts), "limit the metadata read attempts");
  Handle swmr(check(H5Pcopy(fapl), "copy file access properties"), H5Pclose);
  check_status(H5Pset_libver_bounds(swmr, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "set format bounds");
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, swmr);
  // A file written without the latest format (another program's, or an old one) refuses SWMR.
  if (f < 0) f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  return f;
}

}  // namespace

Handle open_reader(const std::filesystem::path& path, const std::string& where, ExternalLinks links) {
  silence_errors();
  const std::string name = where.empty() ? path.string() : where;
  Handle file(open_file(path), H5Fclose);
  if (file < 0) fail_input(name, "cannot be opened as HDF5 (not an HDF5 file, or damaged)");
  if (std::string heap = global_heap_problem(path); !heap.empty()) fail_input(name, "damaged: " + heap);
  Walk walk;
  walk.external = links;
  if (H5Lvisit(file, H5_INDEX_NAME, H5_ITER_NATIVE, visit_link, &walk) < 0 && walk.problem.empty())
    walk.problem = "cannot be read (its groups are damaged)";
  if (!walk.problem.empty()) fail_input(name, walk.problem);
  return file;
}

}  // namespace lp::h5

namespace lp::h5 {

std::int64_t committed_iterations(hid_t file, const std::string& group) {
  const std::string name = group + "/iterations/committed";
  if (H5Lexists(file, (group.empty() ? "iterations" : (group + "/iterations").substr(1)).c_str(), H5P_DEFAULT) <= 0 ||
      H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0)
    return -1;
  const auto counts = read_vector<std::int64_t>(file, name.c_str(), H5T_NATIVE_INT64);
  return counts.empty() ? -1 : counts[0];
}

std::vector<double> read_iteration_column(hid_t file, const std::string& group, const std::string& name) {
  const std::string sums = group + "/iterations/" + name + "_sum";
  std::vector<double> v;
  if (name.starts_with("z_") && H5Lexists(file, sums.c_str(), H5P_DEFAULT) > 0) {
    Handle g(check(H5Oopen(file, group.empty() ? "/" : group.c_str(), H5P_DEFAULT), "the run group"), H5Oclose);
    const double divisor = number_attribute<double>(g, "z_divisor", H5T_NATIVE_DOUBLE, 0.0);
    if (!(divisor > 0.0)) throw std::runtime_error(sums + " without a positive z_divisor");
    for (const std::int64_t s : read_vector<std::int64_t>(file, sums.c_str(), H5T_NATIVE_INT64))
      v.push_back(s == std::numeric_limits<std::int64_t>::min() ? kNaN : static_cast<double>(s) / divisor);
  } else if (name == "iteration" && H5Lexists(file, (group + "/iterations/iteration").c_str(), H5P_DEFAULT) <= 0) {
    // Before version 4 row i was iteration i.
    v.resize(read_vector<double>(file, (group + "/iterations/evaluations").c_str(), H5T_NATIVE_DOUBLE).size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(i);
  } else {
    v = read_vector<double>(file, (group + "/iterations/" + name).c_str(), H5T_NATIVE_DOUBLE);
  }
  const std::int64_t committed = committed_iterations(file, group);
  if (committed >= 0 && static_cast<std::size_t>(committed) < v.size()) v.resize(static_cast<std::size_t>(committed));
  return v;
}

}  // namespace lp::h5
