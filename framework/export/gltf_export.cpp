#include "framework/export/gltf_export.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>

#include "framework/core/error.h"
#include "lightplan/build_info.h"

namespace lp {

namespace fs = std::filesystem;

GltfContainer container_for(const fs::path& out, bool external_bin) {
  const std::string ext = out.extension().string();
  if (ext == ".glb") {
    if (external_bin) fail_input(out.string(), "an external .bin needs a .gltf output (a .glb holds its buffer)");
    return GltfContainer::Glb;
  }
  if (ext == ".gltf") return external_bin ? GltfContainer::GltfExternal : GltfContainer::GltfEmbedded;
  fail_input(out.string(), "unknown scene format '" + ext + "' (expected .glb or .gltf)");
}

fs::path external_bin_path(const fs::path& out) {
  fs::path p = out;
  return p.replace_extension(".bin");
}

namespace {

// Appends typed data to buffer 0, views and accessors over it; the buffer is sized once up front.
// Only its first `in_memory` bytes are held (all of it unless the keys are streamed): views past
// them are laid out but have no bytes to fill.
class BufferBuilder {
 public:
  BufferBuilder(tinygltf::Model& m, std::size_t bytes, std::size_t in_memory) : m_(m), bytes_(bytes) {
    m_.buffers.resize(1);
    m_.buffers[0].data.resize(in_memory);
  }
  // A view of `bytes` bytes at the next 4-aligned offset; returns (view, pointer to fill, or null
  // past the bytes held).
  std::pair<int, unsigned char*> view(std::size_t bytes, int target) {
    at_ = (at_ + 3) & ~std::size_t{3};
    if (at_ + bytes > bytes_) throw std::logic_error("glTF buffer size miscomputed");
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = at_;
    v.byteLength = bytes;
    v.target = target;
    m_.bufferViews.push_back(v);
    unsigned char* p = at_ + bytes <= m_.buffers[0].data.size() ? m_.buffers[0].data.data() + at_ : nullptr;
    at_ += bytes;
    return {static_cast<int>(m_.bufferViews.size()) - 1, p};
  }
  int accessor(int view, std::size_t offset, int component, std::size_t count, int type) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.byteOffset = offset;
    a.componentType = component;
    a.count = count;
    a.type = type;
    m_.accessors.push_back(std::move(a));
    return static_cast<int>(m_.accessors.size()) - 1;
  }
  std::size_t used() const { return at_; }

 private:
  tinygltf::Model& m_;
  std::size_t bytes_;
  std::size_t at_ = 0;
};

std::size_t aligned(std::size_t n) { return (n + 3) & ~std::size_t{3}; }

struct ShapeAccessors {
  int positions = -1, indices = -1;
};

ShapeAccessors add_shape_geometry(BufferBuilder& b, tinygltf::Model& m, const Shape& shape) {
  const auto& pos = shape.mesh.positions;
  const auto& tri = shape.mesh.triangles;
  auto [pv, pp] = b.view(pos.size() * 12, TINYGLTF_TARGET_ARRAY_BUFFER);
  std::vector<double> lo(3, 1e300), hi(3, -1e300);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const float f[3] = {static_cast<float>(pos[i].x()), static_cast<float>(pos[i].y()), static_cast<float>(pos[i].z())};
    std::memcpy(pp + i * 12, f, 12);
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], static_cast<double>(f[c])), hi[c] = std::max(hi[c], static_cast<double>(f[c]));
  }
  auto [iv, ip] = b.view(tri.size() * 12, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  std::memcpy(ip, tri.data(), tri.size() * 12);
  ShapeAccessors s;
  s.positions = b.accessor(pv, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, pos.size(), TINYGLTF_TYPE_VEC3);
  m.accessors[s.positions].minValues = lo;
  m.accessors[s.positions].maxValues = hi;
  s.indices = b.accessor(iv, 0, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, tri.size() * 3, TINYGLTF_TYPE_SCALAR);
  return s;
}

int add_material(tinygltf::Model& m, const std::array<float, 3>& c) {
  tinygltf::Material mat;
  char name[64];
  std::snprintf(name, sizeof name, "colour_%zu", m.materials.size());
  mat.name = name;
  mat.pbrMetallicRoughness.baseColorFactor = {srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2]), 1.0};
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 1.0;
  mat.doubleSided = true;  // flat shapes turn their backs to the camera as they rotate
  // The display colour as given, for tools that want it back exactly.
  tinygltf::Value::Array srgb{tinygltf::Value(static_cast<double>(c[0])), tinygltf::Value(static_cast<double>(c[1])),
                              tinygltf::Value(static_cast<double>(c[2]))};
  mat.extras = tinygltf::Value(tinygltf::Value::Object{{"lightplan_srgb", tinygltf::Value(srgb)}});
  m.materials.push_back(std::move(mat));
  return static_cast<int>(m.materials.size()) - 1;
}

void add_animation(BufferBuilder& b, tinygltf::Model& m, const PoseTrack& tr) {
  const std::size_t n = tr.instances, f = static_cast<std::size_t>(tr.frames);
  auto [tv, tp] = b.view(f * 4, 0);
  for (std::size_t k = 0; k < f; ++k) {
    const float t = static_cast<float>(static_cast<double>(k) / tr.fps);
    std::memcpy(tp + 4 * k, &t, 4);
  }
  const int time = b.accessor(tv, 0, TINYGLTF_COMPONENT_TYPE_FLOAT, f, TINYGLTF_TYPE_SCALAR);
  float last = 0.0f;
  std::memcpy(&last, tp + 4 * (f - 1), 4);
  m.accessors[time].minValues = {0.0};
  m.accessors[time].maxValues = {static_cast<double>(last)};

  // Streamed keys (none in the track) are written by the caller where these views say.
  const std::size_t keys = n * f;
  auto [trv, trp] = b.view(keys * 12, 0);
  auto [rov, rop] = b.view(keys * 16, 0);
  auto [scv, scp] = b.view(keys * 12, 0);
  if (!tr.translation.empty()) {
    std::memcpy(trp, tr.translation.data(), keys * 12);
    std::memcpy(rop, tr.rotation.data(), keys * 16);
    std::memcpy(scp, tr.scale.data(), keys * 12);
  }

  tinygltf::Animation anim;
  anim.name = "lightplan";
  anim.samplers.reserve(3 * n);
  anim.channels.reserve(3 * n);
  m.accessors.reserve(m.accessors.size() + 3 * n);
  const struct { int view; int type; std::size_t width; const char* path; } kinds[3] = {
      {trv, TINYGLTF_TYPE_VEC3, 12, "translation"}, {rov, TINYGLTF_TYPE_VEC4, 16, "rotation"}, {scv, TINYGLTF_TYPE_VEC3, 12, "scale"}};
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& kind : kinds) {
      tinygltf::AnimationSampler s;
      s.input = time;
      s.output = b.accessor(kind.view, i * f * kind.width, TINYGLTF_COMPONENT_TYPE_FLOAT, f, kind.type);
      s.interpolation = "LINEAR";
      anim.samplers.push_back(std::move(s));
      tinygltf::AnimationChannel c;
      c.sampler = static_cast<int>(anim.samplers.size()) - 1;
      c.target_node = static_cast<int>(i);
      c.target_path = kind.path;
      anim.channels.push_back(std::move(c));
    }
  }
  m.animations.push_back(std::move(anim));
}

}  // namespace

tinygltf::Model build_gltf_scene(const Pattern& base, const ShapeSet& shapes, const PoseTrack& tr, const SceneFrame& frame,
                                 GltfSceneInfo* info) {
  if (tr.instances != base.instances.size()) throw std::logic_error("build_gltf_scene: track and pattern differ");
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = std::string("lightplan ") + build::version;

  std::vector<bool> used(shapes.size(), false);
  for (const auto& in : base.instances) {
    if (in.shape < 0 || static_cast<std::size_t>(in.shape) >= shapes.size())
      throw std::logic_error("build_gltf_scene: instance shape index out of range");
    used[in.shape] = true;
  }
  std::size_t bytes = 0;
  for (std::size_t s = 0; s < shapes.size(); ++s)
    if (used[s]) bytes += aligned(shapes[s]->mesh.positions.size() * 12) + aligned(shapes[s]->mesh.triangles.size() * 12);
  const bool animated = tr.fps > 0.0 && tr.instances > 0;  // sampled from poses, even a single frame
  if (animated) bytes += aligned(tr.frames * 4);
  const std::size_t held = bytes;
  const std::size_t keys = animated ? tr.instances * static_cast<std::size_t>(tr.frames) * kKeyBytes : 0;
  if (animated && !tr.translation.empty() && tr.translation.size() * 4 + tr.rotation.size() * 4 + tr.scale.size() * 4 != keys)
    throw std::logic_error("build_gltf_scene: the track's keys do not match its size");
  bytes += keys;
  BufferBuilder b(m, bytes, tr.translation.empty() ? held : bytes);

  std::vector<ShapeAccessors> geometry(shapes.size());
  for (std::size_t s = 0; s < shapes.size(); ++s)
    if (used[s]) geometry[s] = add_shape_geometry(b, m, *shapes[s]);

  std::map<std::array<float, 3>, int> material_of;
  std::map<std::pair<int, int>, int> mesh_of;  // (shape, material) -> mesh
  m.nodes.reserve(tr.instances + 1);
  for (std::size_t i = 0; i < tr.instances; ++i) {
    const Instance& in = base.instances[i];
    auto [mat_it, new_mat] = material_of.try_emplace(in.color, 0);
    if (new_mat) mat_it->second = add_material(m, in.color);
    auto [mesh_it, new_mesh] = mesh_of.try_emplace({in.shape, mat_it->second}, 0);
    if (new_mesh) {
      tinygltf::Mesh mesh;
      mesh.name = "shape" + std::to_string(in.shape) + "_colour" + std::to_string(mat_it->second);
      tinygltf::Primitive prim;
      prim.attributes["POSITION"] = geometry[in.shape].positions;
      prim.indices = geometry[in.shape].indices;
      prim.material = mat_it->second;
      prim.mode = TINYGLTF_MODE_TRIANGLES;
      mesh.primitives.push_back(std::move(prim));
      m.meshes.push_back(std::move(mesh));
      mesh_it->second = static_cast<int>(m.meshes.size()) - 1;
    }
    tinygltf::Node node;
    char name[32];
    std::snprintf(name, sizeof name, "instance_%05zu", i);
    node.name = name;
    node.mesh = mesh_it->second;
    const NodeTrs& t = tr.first[i];
    node.translation.assign(t.translation.begin(), t.translation.end());
    node.rotation.assign(t.rotation.begin(), t.rotation.end());
    node.scale.assign(t.scale.begin(), t.scale.end());
    m.nodes.push_back(std::move(node));
  }

  const OrthoCamera oc = ortho_camera(frame, tr.max_scale_px);
  tinygltf::Camera cam;
  cam.name = "camera";
  cam.type = "orthographic";
  cam.orthographic.xmag = oc.xmag;
  cam.orthographic.ymag = oc.ymag;
  cam.orthographic.znear = oc.znear;
  cam.orthographic.zfar = oc.zfar;
  m.cameras.push_back(cam);
  tinygltf::Node cam_node;
  cam_node.name = "camera";
  cam_node.camera = 0;
  cam_node.translation = {0.0, 0.0, oc.z};  // looking down -Z, +Y up: glTF's camera rest pose
  m.nodes.push_back(std::move(cam_node));

  if (animated) add_animation(b, m, tr);
  if (b.used() != bytes) throw std::logic_error("glTF buffer size miscomputed");

  tinygltf::Scene scene;
  scene.name = "lightplan";
  scene.nodes.resize(m.nodes.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i) scene.nodes[i] = static_cast<int>(i);
  scene.extras = tinygltf::Value(tinygltf::Value::Object{
      {"lightplan_width", tinygltf::Value(frame.width)},
      {"lightplan_height", tinygltf::Value(frame.height)},
      {"lightplan_metres_per_pixel", tinygltf::Value(frame.metres_per_pixel)},
      {"lightplan_frames", tinygltf::Value(static_cast<int>(tr.frames))},
      {"lightplan_fps", tinygltf::Value(tr.fps)}});
  m.scenes.push_back(std::move(scene));
  m.defaultScene = 0;
  if (bytes == 0) m.buffers.clear();  // a buffer must have byteLength >= 1

  if (info) {
    info->nodes = m.nodes.size();
    info->meshes = m.meshes.size();
    info->materials = m.materials.size();
    info->accessors = m.accessors.size();
    info->buffer_bytes = bytes;
    info->keys_offset = held;
  }
  return m;
}

}  // namespace lp
