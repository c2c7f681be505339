#include "framework/animate/animation_file.h"

#include <H5Cpp.h>

#include <stdexcept>

#include "framework/core/output_file.h"
#include "lightplan/build_info.h"

namespace lp {

namespace {

template <class T>
void scalar_attribute(H5::Group& g, const char* name, const H5::PredType& type, T value) {
  H5::Attribute a = g.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  a.write(type, &value);
}

void string_attribute(H5::Group& g, const char* name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  H5::Attribute a = g.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  const char* p = value.c_str();
  a.write(type, &p);
}

}  // namespace

namespace {

void write_group(H5::H5File& file, const AnimationRecord& r) {
  H5::Group g = file.createGroup("/animation");
  const hsize_t n = r.z_frame.size();
  H5::DataSpace space(1, &n);
  H5::DataSet z = g.createDataSet("z_frame", H5::PredType::IEEE_F64LE, space);
  if (n > 0) z.write(r.z_frame.data(), H5::PredType::NATIVE_DOUBLE);
  const hsize_t nm = r.motion_frame.size();
  H5::DataSpace mspace(1, &nm);
  H5::DataSet motion = g.createDataSet("motion_frame", H5::PredType::IEEE_F64LE, mspace);
  if (nm > 0) motion.write(r.motion_frame.data(), H5::PredType::NATIVE_DOUBLE);
  double moved = 0.0;
  std::size_t pairs = 0;
  for (double m : r.motion_frame)
    if (m == m) moved += m, ++pairs;  // NaN: no frame before it
  scalar_attribute(g, "motion", H5::PredType::NATIVE_DOUBLE, pairs ? moved / static_cast<double>(pairs) : 0.0);
  if (!r.flicker_frame.empty()) {
    const hsize_t nf = r.flicker_frame.size();
    H5::DataSpace fspace(1, &nf);
    g.createDataSet("flicker_frame", H5::PredType::IEEE_F64LE, fspace)
        .write(r.flicker_frame.data(), H5::PredType::NATIVE_DOUBLE);
  }
  if (r.z_flicker_bound) scalar_attribute(g, "z_flicker_bound", H5::PredType::NATIVE_DOUBLE, *r.z_flicker_bound);
  scalar_attribute(g, "z_static", H5::PredType::NATIVE_DOUBLE, r.z_static);
  scalar_attribute(g, "fps", H5::PredType::NATIVE_DOUBLE, r.fps);
  scalar_attribute(g, "frames", H5::PredType::NATIVE_INT64, static_cast<std::int64_t>(n));
  scalar_attribute(g, "seed", H5::PredType::NATIVE_UINT64, r.seed);
  scalar_attribute(g, "stopped", H5::PredType::NATIVE_INT32, static_cast<std::int32_t>(r.stopped));
  scalar_attribute(g, "loop", H5::PredType::NATIVE_INT32, static_cast<std::int32_t>(r.loop));
  scalar_attribute(g, "schema_version", H5::PredType::NATIVE_INT32, static_cast<std::int32_t>(kAnimationFileSchema));
  string_attribute(g, "config", r.config_json);
  string_attribute(g, "source", r.source);
  string_attribute(g, "git_commit", build::git_commit);
  string_attribute(g, "lightplan_version", build::version);
  if (r.layers.empty()) return;
  H5::Group all = g.createGroup("layers");
  for (std::size_t k = 0; k < r.layers.size(); ++k) {
    const LayerFidelity& lf = r.layers[k];
    H5::Group one = all.createGroup(std::to_string(k));
    const hsize_t m = lf.z_frame.size();
    H5::DataSpace lspace(1, &m);
    H5::DataSet lz = one.createDataSet("z_frame", H5::PredType::IEEE_F64LE, lspace);
    if (m > 0) lz.write(lf.z_frame.data(), H5::PredType::NATIVE_DOUBLE);
    string_attribute(one, "name", lf.name);
    scalar_attribute(one, "z_static", H5::PredType::NATIVE_DOUBLE, lf.z_static);
  }
}

}  // namespace

void write_animation_file(const std::filesystem::path& path, const AnimationRecord& r) {
  OutputFile out(path);
  try {
    H5::Exception::dontPrint();
    H5::H5File file(out.temp_path().string(), H5F_ACC_TRUNC);
    write_group(file, r);
    file.close();
  } catch (const H5::Exception& e) {
    throw std::runtime_error(path.string() + ": HDF5: " + e.getDetailMsg());
  }
  out.commit();
}

}  // namespace lp
