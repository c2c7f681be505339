#include "tests/support/gltf_reproject.h"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "framework/objective/mean_abs_difference.h"
#include "framework/shape/gltf_loader.h"

namespace lp::test {

namespace fs = std::filesystem;

namespace {

bool exists(const std::string& p, void*) { return fs::exists(p); }
std::string expand(const std::string& p, void*) { return p; }  // never through a shell
bool read(std::vector<unsigned char>* out, std::string* err, const std::string& p, void*) {
  std::ifstream f(p, std::ios::binary);
  if (!f) {
    *err = "cannot open " + p;
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(f), {});
  return true;
}
bool write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

}  // namespace

tinygltf::Model read_gltf_model(const fs::path& path) {
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks(tinygltf::FsCallbacks{&exists, &expand, &read, &write, nullptr});
  tinygltf::Model m;
  std::string err, warn;
  const bool ok = path.extension() == ".glb" ? loader.LoadBinaryFromFile(&m, &err, &warn, path.string())
                                             : loader.LoadASCIIFromFile(&m, &err, &warn, path.string());
  if (!ok || !err.empty()) throw std::runtime_error("tinygltf: " + path.string() + ": " + err);
  return m;
}

std::vector<float> accessor_floats(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors.at(index);
  const tinygltf::BufferView& v = m.bufferViews.at(a.bufferView);
  const std::size_t comps = static_cast<std::size_t>(tinygltf::GetNumComponentsInType(a.type));
  if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || (v.byteStride != 0 && v.byteStride != comps * 4))
    throw std::runtime_error("accessor " + std::to_string(index) + " is not packed float");
  const auto& data = m.buffers.at(v.buffer).data;
  const std::size_t at = v.byteOffset + a.byteOffset, n = a.count * comps;
  if (at + n * 4 > data.size() || a.byteOffset + n * 4 > v.byteLength)
    throw std::runtime_error("accessor " + std::to_string(index) + " overruns its view");
  std::vector<float> out(n);
  std::memcpy(out.data(), data.data() + at, n * 4);
  return out;
}

std::vector<std::uint8_t> reproject_gltf(const fs::path& path, int width, int height) {
  const tinygltf::Model m = read_gltf_model(path);
  const tinygltf::Node* cam_node = nullptr;
  for (const auto& n : m.nodes)
    if (n.camera >= 0) cam_node = &n;
  if (!cam_node) throw std::runtime_error(path.string() + ": no camera node");
  const tinygltf::Camera& cam = m.cameras.at(cam_node->camera);
  if (cam.type != "orthographic") throw std::runtime_error(path.string() + ": camera is not orthographic");
  if (!cam_node->rotation.empty() || !cam_node->matrix.empty() || !cam_node->children.empty())
    throw std::runtime_error(path.string() + ": the reprojection expects an unrotated camera node");
  const double cx = cam_node->translation.empty() ? 0.0 : cam_node->translation[0];
  const double cy = cam_node->translation.empty() ? 0.0 : cam_node->translation[1];
  const double cz = cam_node->translation.empty() ? 0.0 : cam_node->translation[2];
  const double sx = 0.5 * width / cam.orthographic.xmag, sy = 0.5 * height / cam.orthographic.ymag;

  // World positions from the project's reader; the projection to pixels is done here, so the
  // rasterizer sees a pre-projected mesh placed by the identity instance (screen = (v.x, -v.y)).
  GltfMesh world = load_gltf(path);
  auto shape = std::make_shared<Shape>();
  shape->spec = path.string();
  shape->mesh = std::move(world.mesh);
  for (auto& p : shape->mesh.positions) {
    const double depth = cz - p.z();  // the camera looks down -Z: everything must lie in its depth range
    if (!(depth >= cam.orthographic.znear && depth <= cam.orthographic.zfar))
      throw std::runtime_error(path.string() + ": a vertex at depth " + std::to_string(depth) + " is clipped");
    const double px = 0.5 * width + (p.x() - cx) * sx;
    const double py = 0.5 * height - (p.y() - cy) * sy;
    p = Eigen::Vector3d(px, -py, p.z());
  }
  Pattern pattern;
  pattern.width = width;
  pattern.height = height;
  pattern.shapes = {shape->spec};
  Instance identity;
  identity.scale = 1.0;
  pattern.instances = {identity};
  RasterScratch scratch;
  return render_mask(pattern, ShapeSet{shape}, scratch);
}

}  // namespace lp::test
