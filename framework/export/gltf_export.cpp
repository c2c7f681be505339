#include "framework/export/gltf_export.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>

#include <tiny_gltf.h>

#include "framework/core/error.h"
#include "framework/export/gltf_buffer.h"
#include "framework/export/gltf_model.h"
#include "lightplan/build_info.h"

namespace lp {

namespace fs = std::filesystem;
using gltf_detail::BufferLayout;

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

namespace gltf_detail {

namespace {

// Views and accessors over the one buffer, whose bytes are written elsewhere (BufferFile).
class Views {
 public:
  explicit Views(tinygltf::Model& m) : m_(m) {}
  int view(std::size_t offset, std::size_t bytes, int target) {
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = offset;
    v.byteLength = bytes;
    v.target = target;
    m_.bufferViews.push_back(v);
    return static_cast<int>(m_.bufferViews.size()) - 1;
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

 private:
  tinygltf::Model& m_;
};

struct ShapeAccessors {
  int positions = -1, indices = -1;
};

ShapeAccessors add_shape_geometry(Views& b, tinygltf::Model& m, const BufferLayout::Shape& sh) {
  const auto& pos = sh.shape->mesh.positions;
  const auto& tri = sh.shape->mesh.triangles;
  std::vector<double> lo(3, 1e300), hi(3, -1e300);
  for (const auto& p : pos)
    for (int c = 0; c < 3; ++c) {
      const double f = static_cast<float>(p[c]);  // the stored value's bounds
      lo[c] = std::min(lo[c], f), hi[c] = std::max(hi[c], f);
    }
  ShapeAccessors s;
  s.positions = b.accessor(b.view(sh.positions, pos.size() * 12, TINYGLTF_TARGET_ARRAY_BUFFER), 0,
                           TINYGLTF_COMPONENT_TYPE_FLOAT, pos.size(), TINYGLTF_TYPE_VEC3);
  m.accessors[s.positions].minValues = lo;
  m.accessors[s.positions].maxValues = hi;
  s.indices = b.accessor(b.view(sh.indices, tri.size() * 12, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER), 0,
                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, tri.size() * 3, TINYGLTF_TYPE_SCALAR);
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

void add_animation(Views& b, tinygltf::Model& m, const BufferLayout& lay, double last_time) {
  const std::size_t n = lay.instances, f = static_cast<std::size_t>(lay.frames);
  const int time = b.accessor(b.view(lay.times, f * 4, 0), 0, TINYGLTF_COMPONENT_TYPE_FLOAT, f, TINYGLTF_TYPE_SCALAR);
  m.accessors[time].minValues = {0.0};
  m.accessors[time].maxValues = {last_time};
  const int trv = b.view(lay.translation, n * f * 12, 0), rov = b.view(lay.rotation, n * f * 16, 0),
            scv = b.view(lay.scale, n * f * 12, 0);
  tinygltf::Animation anim;
  anim.name = "lightplan";
  anim.samplers.reserve(3 * n);
  anim.channels.reserve(3 * n);
  m.accessors.reserve(m.accessors.size() + 3 * n);
  const struct {
    int view;
    int type;
    std::size_t width;
    const char* path;
  } kinds[3] = {{trv, TINYGLTF_TYPE_VEC3, 12, "translation"},
                {rov, TINYGLTF_TYPE_VEC4, 16, "rotation"},
                {scv, TINYGLTF_TYPE_VEC3, 12, "scale"}};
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

// One mesh per (scene shape, colour), made when an instance first needs it.
class MeshesByShapeAndColour {
 public:
  MeshesByShapeAndColour(tinygltf::Model& m, const std::vector<ShapeAccessors>& geometry)
      : m_(m), geometry_(geometry) {}
  int mesh(int shape, const std::array<float, 3>& color) {
    auto [mat_it, new_mat] = material_of_.try_emplace(color, 0);
    if (new_mat) mat_it->second = add_material(m_, color);
    auto [mesh_it, new_mesh] = mesh_of_.try_emplace({shape, mat_it->second}, 0);
    if (new_mesh) {
      tinygltf::Mesh mesh;
      mesh.name = "shape" + std::to_string(shape) + "_colour" + std::to_string(mat_it->second);
      tinygltf::Primitive prim;
      prim.attributes["POSITION"] = geometry_[shape].positions;
      prim.indices = geometry_[shape].indices;
      prim.material = mat_it->second;
      prim.mode = TINYGLTF_MODE_TRIANGLES;
      mesh.primitives.push_back(std::move(prim));
      m_.meshes.push_back(std::move(mesh));
      mesh_it->second = static_cast<int>(m_.meshes.size()) - 1;
    }
    return mesh_it->second;
  }

 private:
  tinygltf::Model& m_;
  const std::vector<ShapeAccessors>& geometry_;
  std::map<std::array<float, 3>, int> material_of_;
  std::map<std::pair<int, int>, int> mesh_of_;  // (scene shape, material) -> mesh
};

// A node per instance, every layer's in order, at its first frame's pose.
void add_instance_nodes(tinygltf::Model& m, const std::vector<ExportLayer>& layers,
                        const std::vector<ShapeAccessors>& geometry, const TrackSummary& tr, bool layered) {
  MeshesByShapeAndColour meshes(m, geometry);
  m.nodes.reserve(tr.instances + layers.size() + 1);
  int first_shape = 0;
  std::size_t i = 0;
  for (const ExportLayer& l : layers) {
    for (std::size_t k = 0; k < l.base->instances.size(); ++k, ++i) {
      const Instance& in = l.base->instances[k];
      tinygltf::Node node;
      char name[32];
      std::snprintf(name, sizeof name, "instance_%05zu", k);
      node.name = layered ? l.name + "/" + name : std::string(name);
      // The name keeps the index (scripts find nodes by it); the identity rides along, so a DCC
      // tool can match an instance across two exports of a pattern edited in between.
      if (l.base->has_ids)
        node.extras =
            tinygltf::Value(tinygltf::Value::Object{{"lightplan_id", tinygltf::Value(static_cast<double>(in.id))}});
      node.mesh = meshes.mesh(first_shape + in.shape, in.color);
      const NodeTrs& t = tr.first[i];
      node.translation.assign(t.translation.begin(), t.translation.end());
      node.rotation.assign(t.rotation.begin(), t.rotation.end());
      node.scale.assign(t.scale.begin(), t.scale.end());
      m.nodes.push_back(std::move(node));
    }
    first_shape += static_cast<int>(l.shapes->size());
  }
}

// The scene's root nodes: a group per layer of a layered scene, else the instances themselves.
std::vector<int> instance_roots(tinygltf::Model& m, const std::vector<ExportLayer>& layers, const TrackSummary& tr,
                                bool layered) {
  std::vector<int> roots;
  if (!layered) {
    for (std::size_t k = 0; k < tr.instances; ++k) roots.push_back(static_cast<int>(k));
    return roots;
  }
  std::size_t first = 0;
  for (const ExportLayer& l : layers) {
    tinygltf::Node group;
    group.name = l.name;
    for (std::size_t k = 0; k < l.base->instances.size(); ++k) group.children.push_back(static_cast<int>(first + k));
    first += l.base->instances.size();
    m.nodes.push_back(std::move(group));
    roots.push_back(static_cast<int>(m.nodes.size()) - 1);
  }
  return roots;
}

// The orthographic camera that frames the render; returns its node.
int add_camera(tinygltf::Model& m, const SceneFrame& frame, const TrackSummary& tr) {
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
  return static_cast<int>(m.nodes.size()) - 1;
}

// The one scene, with the render's size, scale, frames and layers as its extras.
void add_scene(tinygltf::Model& m, const std::vector<ExportLayer>& layers, const TrackSummary& tr,
               const SceneFrame& frame, std::vector<int> roots, bool layered) {
  tinygltf::Scene scene;
  scene.name = "lightplan";
  scene.nodes = std::move(roots);
  tinygltf::Value::Array names;
  for (const ExportLayer& l : layers) names.emplace_back(l.name);
  tinygltf::Value::Object extras{{"lightplan_width", tinygltf::Value(frame.width)},
                                 {"lightplan_height", tinygltf::Value(frame.height)},
                                 {"lightplan_metres_per_pixel", tinygltf::Value(frame.metres_per_pixel)},
                                 {"lightplan_frames", tinygltf::Value(static_cast<int>(tr.frames))},
                                 {"lightplan_fps", tinygltf::Value(tr.fps)}};
  if (layered) extras["lightplan_layers"] = tinygltf::Value(names);
  scene.extras = tinygltf::Value(extras);
  m.scenes.push_back(std::move(scene));
  m.defaultScene = 0;
}

}  // namespace

tinygltf::Model build_model(const std::vector<ExportLayer>& layers, const BufferLayout& lay, const TrackSummary& tr,
                            const SceneFrame& frame) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = std::string("lightplan ") + build::version;
  Views b(m);
  std::vector<ShapeAccessors> geometry(lay.shapes.size());
  for (std::size_t s = 0; s < lay.shapes.size(); ++s)
    if (lay.shapes[s].positions != kUnused) geometry[s] = add_shape_geometry(b, m, lay.shapes[s]);
  const bool layered = layers.size() > 1 || !layers.front().name.empty();
  add_instance_nodes(m, layers, geometry, tr, layered);
  std::vector<int> roots = instance_roots(m, layers, tr, layered);
  roots.push_back(add_camera(m, frame, tr));
  if (lay.animated)
    add_animation(b, m, lay, static_cast<double>(static_cast<float>(static_cast<double>(lay.frames - 1) / tr.fps)));
  add_scene(m, layers, tr, frame, std::move(roots), layered);
  return m;
}

}  // namespace gltf_detail

}  // namespace lp
