#include "framework/animate/run_input.h"

#include <H5Cpp.h>

#include <cmath>
#include <fstream>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/pattern/pattern_io.h"

namespace lp {

namespace fs = std::filesystem;

namespace {

// The in-memory row; HDF5 converts from the file's compound by member name.
struct Row {
  double x, y, scale;
  double rotation[3];
  std::int32_t shape;
  float color[3];
};

H5::CompType row_type() {
  const hsize_t three = 3;
  H5::CompType t(sizeof(Row));
  t.insertMember("x", HOFFSET(Row, x), H5::PredType::NATIVE_DOUBLE);
  t.insertMember("y", HOFFSET(Row, y), H5::PredType::NATIVE_DOUBLE);
  t.insertMember("scale", HOFFSET(Row, scale), H5::PredType::NATIVE_DOUBLE);
  t.insertMember("rotation", HOFFSET(Row, rotation), H5::ArrayType(H5::PredType::NATIVE_DOUBLE, 1, &three));
  t.insertMember("shape", HOFFSET(Row, shape), H5::PredType::NATIVE_INT32);
  t.insertMember("color", HOFFSET(Row, color), H5::ArrayType(H5::PredType::NATIVE_FLOAT, 1, &three));
  return t;
}

std::string read_string(const H5::H5Object& obj, const char* name) {
  if (!obj.attrExists(name)) return "";
  H5::Attribute a = obj.openAttribute(name);
  std::string s;
  a.read(a.getStrType(), s);
  return s;
}

long long read_int(const H5::H5Object& obj, const char* name, const std::string& where) {
  if (!obj.attrExists(name)) fail_input(where, std::string("attribute ") + name + " is missing");
  long long v = 0;
  obj.openAttribute(name).read(H5::PredType::NATIVE_LLONG, &v);
  return v;
}

}  // namespace

bool is_hdf5_file(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f.gcount() == 8 && std::string(sig, 8) == "\x89HDF\r\n\x1a\n";
}

RunInput load_run_input(const fs::path& path) {
  const std::string src = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) fail_input(src, "does not exist or is not a file");
  if (!is_hdf5_file(path)) fail_input(src, "is not an HDF5 run file (expected the file 'lightplan optimize' wrote)");
  RunInput in;
  try {
    H5::Exception::dontPrint();
    // SWMR-written files are read without the SWMR flag here: animate reads finished runs only.
    H5::H5File file(src, H5F_ACC_RDONLY);
    if (read_string(file, "schema") != "lightplan-run") fail_input(src, "schema attribute is not \"lightplan-run\"");
    in.status = read_string(file, "status");
    in.guide_path = read_string(file, "guide_path");
    if (!file.nameExists("/pattern") || !file.nameExists("/pattern/final")) fail_input(src, "/pattern/final is missing");
    H5::Group g = file.openGroup("/pattern");
    Pattern& p = in.pattern;
    const long long w = read_int(g, "width", src + ": /pattern"), h = read_int(g, "height", src + ": /pattern");
    if (w < 1 || w > 16384 || h < 1 || h > 16384) fail_input(src, "/pattern width and height must be in [1, 16384]");
    p.width = static_cast<int>(w);
    p.height = static_cast<int>(h);
    const Json shapes = parse_json_text(read_string(g, "shapes"), src + ": /pattern shapes");
    if (!shapes.is_array() || shapes.empty()) fail_input(src, "/pattern shapes must be a non-empty JSON list");
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      if (!shapes[i].is_string()) fail_input(src, "/pattern shapes must list strings");
      p.shapes.push_back(resolve_shape_spec(shapes[i].get<std::string>(), fs::absolute(path).parent_path(), src + ": /pattern shapes"));
    }
    H5::DataSet d = g.openDataSet("final");
    hsize_t n = 0;
    if (d.getSpace().getSimpleExtentNdims() != 1) fail_input(src, "/pattern/final must be one-dimensional");
    d.getSpace().getSimpleExtentDims(&n);
    if (n == 0)
      fail_input(src, "/pattern/final is empty (run status \"" + in.status + "\": the run has not ended normally)");
    if (n > 1'000'000) fail_input(src, "/pattern/final has more than 1000000 instances");
    std::vector<Row> rows(n);
    d.read(rows.data(), row_type());
    for (hsize_t i = 0; i < n; ++i) {
      const Row& r = rows[i];
      const std::string where = src + ": /pattern/final[" + std::to_string(i) + "]";
      Instance inst;
      inst.x = r.x;
      inst.y = r.y;
      inst.scale = r.scale;
      for (int k = 0; k < 3; ++k) inst.rotation[k] = r.rotation[k];
      inst.shape = r.shape;
      for (int k = 0; k < 3; ++k) inst.color[k] = r.color[k];
      bool finite = std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.scale);
      for (int k = 0; k < 3; ++k) finite = finite && std::isfinite(r.rotation[k]) && std::isfinite(r.color[k]);
      if (!finite || !(r.scale > 0.0)) fail_input(where, "needs finite values and scale > 0");
      if (r.shape < 0 || r.shape >= static_cast<int>(p.shapes.size())) fail_input(where, "shape does not index /pattern shapes");
      p.instances.push_back(inst);
    }
  } catch (const H5::Exception& e) {
    fail_input(src, "cannot read the run file: " + e.getDetailMsg());
  }
  return in;
}

}  // namespace lp
