// Flattens a parsed glTF model into one world-space triangle mesh. tinygltf checks little of what
// it parsed, so every index, offset and length is checked here, in 64-bit arithmetic that cannot
// overflow for any size a capped file can declare, before a byte is read.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <cstdint>
#include <cstring>

#include <Eigen/Geometry>

#include "framework/core/error.h"
#include "framework/shape/gltf_internal.h"

namespace lp::gltf_detail {

namespace {

constexpr int kMaxNodeDepth = 256;

const char* component_name(int t) {
  switch (t) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT:
      return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "FLOAT";
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return "DOUBLE";
    default:
      return "unknown";
  }
}

const char* type_name(int t) {
  switch (t) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "unknown";
  }
}

std::uint64_t component_size(int t) {
  switch (t) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

// One component as a number; `normalized` maps integers to [-1, 1] or [0, 1] as the spec says.
double decode(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

class Flattener {
 public:
  Flattener(const tinygltf::Model& m, const std::string& name, const GltfLimits& limits)
      : m_(m), name_(name), limits_(limits) {}

  GltfMesh run();

 private:
  [[noreturn]] void fail(const std::string& what) const { fail_input(name_, what); }

  const unsigned char* view_data(int view, std::uint64_t offset, std::uint64_t stride, std::uint64_t count,
                                 std::uint64_t elem, const std::string& who) const;
  std::vector<double> read_accessor(int index, int want_type, const std::string& role) const;
  std::vector<std::uint32_t> read_indices(int index) const;
  void visit(int node, const Eigen::Affine3d& parent, int depth);
  void add_mesh(int mesh, const Eigen::Affine3d& world);
  Eigen::Affine3d local_transform(int node) const;

  const tinygltf::Model& m_;
  const std::string& name_;
  const GltfLimits& limits_;
  GltfMesh out_;
  std::vector<char> state_;  // per node: 0 unseen, 1 on the current path, 2 done
};

// Checks a run of `count` elements of `elem` bytes, `stride` apart, inside buffer view `view`.
const unsigned char* Flattener::view_data(int view, std::uint64_t offset, std::uint64_t stride, std::uint64_t count,
                                          std::uint64_t elem, const std::string& who) const {
  if (view < 0 || static_cast<std::size_t>(view) >= m_.bufferViews.size())
    fail(who + ": buffer view " + std::to_string(view) + " does not exist");
  const auto& bv = m_.bufferViews[view];
  const std::string bv_name = "buffer view " + std::to_string(view);
  if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= m_.buffers.size())
    fail(bv_name + ": buffer " + std::to_string(bv.buffer) + " does not exist");
  const std::uint64_t buf_size = m_.buffers[bv.buffer].data.size();
  if (bv.byteLength > buf_size || bv.byteOffset > buf_size - bv.byteLength)
    fail(bv_name + ": byteOffset " + std::to_string(bv.byteOffset) + " + byteLength " + std::to_string(bv.byteLength) +
         " exceeds buffer " + std::to_string(bv.buffer) + " (" + std::to_string(buf_size) + " bytes)");
  // count >= 1 and stride, elem <= 256 here, so the product stays far below 2^64 unless count is absurd.
  const bool fits =
      count <= bv.byteLength && offset <= bv.byteLength && stride * (count - 1) + elem <= bv.byteLength - offset;
  if (!fits)
    fail(who + ": byteOffset " + std::to_string(offset) + " + " + std::to_string(stride) + " x " +
         std::to_string(count) + " elements exceeds " + bv_name + " (" + std::to_string(bv.byteLength) + " bytes)");
  return m_.buffers[bv.buffer].data.data() + bv.byteOffset + offset;
}

// Reads an accessor's elements as doubles, `comps` per element, sparse substitution applied.
std::vector<double> Flattener::read_accessor(int index, int want_type, const std::string& role) const {
  const std::string who = "accessor " + std::to_string(index);
  if (index < 0 || static_cast<std::size_t>(index) >= m_.accessors.size()) fail(role + ": " + who + " does not exist");
  const auto& a = m_.accessors[index];
  if (a.type != want_type) fail(who + ": " + role + " must be " + type_name(want_type) + ", got " + type_name(a.type));
  const std::uint64_t csize = component_size(a.componentType);
  if (csize == 0)
    fail(who + ": componentType " + std::to_string(a.componentType) + " (" + component_name(a.componentType) +
         ") is not supported");
  if (a.normalized && csize == 4) fail(who + ": normalized " + component_name(a.componentType) + " is not allowed");
  const int comps = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  const std::uint64_t elem = csize * comps;
  if (a.count < 1) fail(who + ": count must be at least 1");
  // Decoded elements take up to 24 times the bytes they were stored in, and view-less accessors
  // (zeros) none at all: cap the count by what the triangle limit can use before allocating.
  const std::uint64_t max_count = 3 * static_cast<std::uint64_t>(limits_.max_triangles) + 2;
  if (a.count > max_count)
    fail(who + ": count " + std::to_string(a.count) + " exceeds the limit of " + std::to_string(max_count));

  std::vector<double> out(a.count * comps, 0.0);
  if (a.bufferView >= 0) {
    const auto stride =
        m_.bufferViews.size() > static_cast<std::size_t>(a.bufferView) && m_.bufferViews[a.bufferView].byteStride
            ? m_.bufferViews[a.bufferView].byteStride
            : elem;
    const unsigned char* p = view_data(a.bufferView, a.byteOffset, stride, a.count, elem, who);
    for (std::size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < comps; ++c)
        out[i * comps + c] = decode(p + i * stride + c * csize, a.componentType, a.normalized);
  } else if (!a.sparse.isSparse) {
    fail(who + ": has neither a buffer view nor sparse values");
  }

  if (a.sparse.isSparse) {
    const auto& s = a.sparse;
    const std::string sw = who + " sparse";
    if (s.count < 1 || static_cast<std::uint64_t>(s.count) > a.count)
      fail(sw + ": count " + std::to_string(s.count) + " must be in 1.." + std::to_string(a.count));
    const int itype = s.indices.componentType;
    if (itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(sw + " indices: componentType " + std::to_string(itype) +
           " must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    if (s.indices.byteOffset < 0 || s.values.byteOffset < 0) fail(sw + ": negative byteOffset");
    const std::uint64_t isize = component_size(itype);
    const unsigned char* ip =
        view_data(s.indices.bufferView, s.indices.byteOffset, isize, s.count, isize, sw + " indices");
    const unsigned char* vp = view_data(s.values.bufferView, s.values.byteOffset, elem, s.count, elem, sw + " values");
    for (int k = 0; k < s.count; ++k) {
      const auto target = static_cast<std::uint64_t>(decode(ip + k * isize, itype, false));
      if (target >= a.count) fail(sw + ": index " + std::to_string(target) + " >= count " + std::to_string(a.count));
      for (int c = 0; c < comps; ++c)
        out[target * comps + c] = decode(vp + k * elem + c * csize, a.componentType, a.normalized);
    }
  }
  return out;
}

std::vector<std::uint32_t> Flattener::read_indices(int index) const {
  if (index >= 0 && static_cast<std::size_t>(index) < m_.accessors.size()) {
    const int t = m_.accessors[index].componentType;
    if (t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail("accessor " + std::to_string(index) + ": indices componentType " + component_name(t) +
           " must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    if (m_.accessors[index].normalized) fail("accessor " + std::to_string(index) + ": indices must not be normalized");
  }
  const std::vector<double> v = read_accessor(index, TINYGLTF_TYPE_SCALAR, "indices");
  return std::vector<std::uint32_t>(v.begin(), v.end());  // exact: all values are integers < 2^32
}

void Flattener::add_mesh(int mesh_index, const Eigen::Affine3d& world) {
  if (mesh_index < 0 || static_cast<std::size_t>(mesh_index) >= m_.meshes.size())
    fail("mesh " + std::to_string(mesh_index) + " does not exist");
  const auto& mesh = m_.meshes[mesh_index];
  for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
    const auto& prim = mesh.primitives[p];
    const std::string who = "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(p);
    const int mode = prim.mode;  // tinygltf fills in TRIANGLES when the file gives none
    if (mode < 0 || mode > 6) fail(who + ": mode " + std::to_string(mode) + " is not a glTF primitive mode");
    static const char* skipped[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
    if (mode <= 3) {
      out_.warnings.push_back(name_ + ": " + who + ": " + skipped[mode] + " skipped");
      continue;
    }
    const auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) {
      out_.warnings.push_back(name_ + ": " + who + ": no POSITION attribute, skipped");
      continue;
    }
    const int pa = pos_it->second;
    if (pa >= 0 && static_cast<std::size_t>(pa) < m_.accessors.size()) {
      const int t = m_.accessors[pa].componentType;
      if (t == TINYGLTF_COMPONENT_TYPE_INT || t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        fail("accessor " + std::to_string(pa) + ": POSITION componentType " + component_name(t) +
             " is not allowed (expected FLOAT, or BYTE/UNSIGNED_BYTE/SHORT/UNSIGNED_SHORT per KHR_mesh_quantization)");
    }
    // The limit is checked on the declared counts, before anything is decoded.
    const int counted = prim.indices >= 0 ? prim.indices : pa;
    if (counted < 0 || static_cast<std::size_t>(counted) >= m_.accessors.size())
      fail(who + ": accessor " + std::to_string(counted) + " does not exist");
    const std::size_t n = m_.accessors[counted].count;
    const std::size_t tris = mode == TINYGLTF_MODE_TRIANGLES ? n / 3 : (n >= 3 ? n - 2 : 0);
    if (tris > limits_.max_triangles - out_.mesh.triangles.size())
      fail("more than " + std::to_string(limits_.max_triangles) +
           " triangles (the limit; LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
    if (mode == TINYGLTF_MODE_TRIANGLES && n % 3 != 0)
      out_.warnings.push_back(name_ + ": " + who + ": " + std::to_string(n) +
                              " vertices is not a multiple of 3, the last " + std::to_string(n % 3) + " ignored");

    const std::vector<double> pos = read_accessor(pa, TINYGLTF_TYPE_VEC3, "POSITION");
    const std::size_t nv = pos.size() / 3;
    std::vector<std::uint32_t> idx;
    if (prim.indices >= 0) {
      idx = read_indices(prim.indices);
      for (std::size_t k = 0; k < idx.size(); ++k)
        if (idx[k] >= nv)
          fail(who + ": index " + std::to_string(idx[k]) + " (element " + std::to_string(k) + " of accessor " +
               std::to_string(prim.indices) + ") >= vertex count " + std::to_string(nv));
    } else {
      idx.resize(nv);
      for (std::size_t k = 0; k < nv; ++k) idx[k] = static_cast<std::uint32_t>(k);
    }

    const auto base = static_cast<std::uint32_t>(out_.mesh.positions.size());
    if (out_.mesh.positions.size() + nv > std::numeric_limits<std::uint32_t>::max()) fail("too many vertices");
    for (std::size_t v = 0; v < nv; ++v) {
      const Eigen::Vector3d q(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]);
      if (!q.allFinite()) fail("accessor " + std::to_string(pa) + ": POSITION " + std::to_string(v) + " is not finite");
      const Eigen::Vector3d w = world * q;
      if (!w.allFinite()) fail(who + ": vertex " + std::to_string(v) + " is not finite after its node transform");
      out_.mesh.positions.push_back(w);
    }
    for (std::size_t t = 0; t < tris; ++t) {
      std::array<std::uint32_t, 3> tri;
      if (mode == TINYGLTF_MODE_TRIANGLES) tri = {idx[3 * t], idx[3 * t + 1], idx[3 * t + 2]};
      // The spec's orders: strips alternate winding, fans pivot on the first vertex.
      else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) tri = {idx[t], idx[t + 1 + t % 2], idx[t + 2 - t % 2]};
      else tri = {idx[t + 1], idx[t + 2], idx[0]};
      out_.mesh.triangles.push_back({base + tri[0], base + tri[1], base + tri[2]});
    }
  }
}

Eigen::Affine3d Flattener::local_transform(int n) const {
  const auto& node = m_.nodes[n];
  const std::string who = "node " + std::to_string(n);
  auto check = [&](const std::vector<double>& v, std::size_t want, const char* field) {
    if (!v.empty() && v.size() != want)
      fail(who + ": " + field + " has " + std::to_string(v.size()) + " numbers, expected " + std::to_string(want));
    for (double x : v)
      if (!std::isfinite(x)) fail(who + ": " + field + " is not finite");
  };
  check(node.matrix, 16, "matrix");
  check(node.translation, 3, "translation");
  check(node.rotation, 4, "rotation");
  check(node.scale, 3, "scale");
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (!node.matrix.empty()) {
    // Column-major like Eigen; the last row of a glTF matrix is (0 0 0 1) by the spec.
    t.matrix() = Eigen::Map<const Eigen::Matrix4d>(node.matrix.data());
    return t;
  }
  if (!node.translation.empty())
    t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
  if (!node.rotation.empty()) {
    Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);  // glTF: x y z w
    if (!(q.norm() > 1e-12)) fail(who + ": rotation is a zero quaternion");
    t.rotate(q.normalized());
  }
  if (!node.scale.empty()) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  return t;
}

void Flattener::visit(int n, const Eigen::Affine3d& parent, int depth) {
  if (n < 0 || static_cast<std::size_t>(n) >= m_.nodes.size()) fail("node " + std::to_string(n) + " does not exist");
  if (state_[n] == 1) fail("node cycle: node " + std::to_string(n) + " is its own ancestor");
  if (state_[n] == 2) fail("node " + std::to_string(n) + " is reached twice (the node hierarchy must be a tree)");
  if (depth > kMaxNodeDepth) fail("node hierarchy deeper than " + std::to_string(kMaxNodeDepth) + " levels");
  state_[n] = 1;
  const Eigen::Affine3d world = parent * local_transform(n);
  if (m_.nodes[n].mesh >= 0) add_mesh(m_.nodes[n].mesh, world);
  for (int child : m_.nodes[n].children) visit(child, world, depth + 1);
  state_[n] = 2;
}

GltfMesh Flattener::run() {
  state_.assign(m_.nodes.size(), 0);
  std::vector<int> roots;
  if (!m_.scenes.empty()) {
    const int s = m_.defaultScene >= 0 ? m_.defaultScene : 0;
    if (static_cast<std::size_t>(s) >= m_.scenes.size()) fail("scene " + std::to_string(s) + " does not exist");
    roots = m_.scenes[s].nodes;
  } else {
    std::vector<char> is_child(m_.nodes.size(), 0);
    for (std::size_t n = 0; n < m_.nodes.size(); ++n)
      for (int c : m_.nodes[n].children) {
        if (c < 0 || static_cast<std::size_t>(c) >= m_.nodes.size())
          fail("node " + std::to_string(n) + ": child " + std::to_string(c) + " does not exist");
        is_child[c] = 1;
      }
    for (std::size_t n = 0; n < m_.nodes.size(); ++n)
      if (!is_child[n]) roots.push_back(static_cast<int>(n));
    if (roots.empty() && !m_.nodes.empty()) fail("node cycle: every node is some node's child");
  }
  for (int r : roots) visit(r, Eigen::Affine3d::Identity(), 0);
  if (out_.mesh.triangles.empty()) {
    std::string what = "no triangles in the default scene";
    if (!out_.warnings.empty())
      what += " (" + std::to_string(out_.warnings.size()) + " primitive(s) skipped: not triangles)";
    fail(what);
  }
  return std::move(out_);
}

}  // namespace

GltfMesh flatten_model(const tinygltf::Model& model, const std::string& name, const GltfLimits& limits) {
  return Flattener(model, name, limits).run();
}

}  // namespace lp::gltf_detail
