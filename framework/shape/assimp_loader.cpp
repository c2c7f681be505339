// Import through assimp behind the checks of assimp_precheck.cpp and the file system of
// assimp_io.cpp, then the flattening: the node tree walked from the root with each node's world
// transform (assimp has already copied COLLADA's instanced nodes into the tree, so a mesh comes
// once per node that uses it), counts checked against the limits before a vertex is copied.
#include "framework/shape/assimp_loader.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <Eigen/Geometry>

#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/shape/assimp_helper.h"
#include "framework/shape/assimp_internal.h"

namespace lp {

namespace {

using namespace assimp_detail;

constexpr const char* kExtensions[] = {".fbx", ".obj", ".dae", ".ply", ".stl", ".3ds"};

std::string one_line(std::string s) {
  for (auto& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

template <class T>
bool meta(const aiScene& s, const char* key, T& out) {
  return s.mMetaData != nullptr && s.mMetaData->Get(key, out);
}

// FBX keeps its axes and unit in GlobalSettings (assimp passes them on as scene metadata and
// leaves the data as stored): the file's right, up and front axes become glTF's +X, +Y and +Z,
// and UnitScaleFactor (centimetres per unit) makes metres. Other importers convert themselves
// (COLLADA's <up_axis> and <unit>, 3DS's Z up) or have no such notion (OBJ, PLY, STL).
Eigen::Matrix3d file_frame(const aiScene& s, const std::string& name) {
  int axis[3] = {0, 1, 2}, sign[3] = {1, 1, 1};
  const char* axis_key[3] = {"CoordAxis", "UpAxis", "FrontAxis"};
  const char* sign_key[3] = {"CoordAxisSign", "UpAxisSign", "FrontAxisSign"};
  if (!meta(s, "UpAxis", axis[1])) return Eigen::Matrix3d::Identity();
  for (int k = 0; k < 3; ++k) {
    meta(s, axis_key[k], axis[k]);
    meta(s, sign_key[k], sign[k]);
    if (axis[k] < 0 || axis[k] > 2)
      fail_input(name, std::string("GlobalSettings ") + axis_key[k] + " = " + std::to_string(axis[k]) +
                           ": expected 0, 1 or 2");
    if (sign[k] != 1 && sign[k] != -1)
      fail_input(name,
                 std::string("GlobalSettings ") + sign_key[k] + " = " + std::to_string(sign[k]) + ": expected 1 or -1");
  }
  if (axis[0] == axis[1] || axis[1] == axis[2] || axis[0] == axis[2])
    fail_input(name, "GlobalSettings CoordAxis, UpAxis and FrontAxis (" + std::to_string(axis[0]) + ", " +
                         std::to_string(axis[1]) + ", " + std::to_string(axis[2]) + ") must be three different axes");
  double unit = 1.0;
  float unit_f = 1.0f;
  if (meta(s, "UnitScaleFactor", unit_f)) unit = unit_f;
  else meta(s, "UnitScaleFactor", unit);
  if (!std::isfinite(unit) || !(unit > 0.0))
    fail_input(name, "GlobalSettings UnitScaleFactor = " + quote_number(unit) + ": expected a positive number");
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) m(k, axis[k]) = sign[k] * unit / 100.0;
  return m;
}

Eigen::Affine3d to_eigen(const aiMatrix4x4& a) {
  Eigen::Affine3d t;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t.matrix()(r, c) = a[r][c];
  return t;
}

class Flattener {
 public:
  Flattener(const aiScene& s, const std::string& name, const AssimpLimits& limits)
      : s_(s), name_(name), limits_(limits) {}
  AssimpMesh run();

 private:
  [[noreturn]] void fail(const std::string& what) const { fail_input(name_, what); }
  void count(const aiNode* n, int depth);
  void visit(const aiNode* n, const Eigen::Affine3d& parent);
  void add_mesh(unsigned index, const Eigen::Affine3d& world);
  void warn_ignored();

  const aiScene& s_;
  const std::string& name_;
  const AssimpLimits& limits_;
  std::size_t nodes_ = 0, triangles_ = 0, vertices_ = 0, skipped_ = 0;
  AssimpMesh out_;
};

// The whole tree is counted before anything is copied, so the limits hold before allocation.
void Flattener::count(const aiNode* n, int depth) {
  if (depth > kMaxNodeDepth) fail("node hierarchy deeper than " + std::to_string(kMaxNodeDepth) + " levels");
  if (++nodes_ > limits_.max_nodes) fail("more than " + std::to_string(limits_.max_nodes) + " nodes (the limit)");
  for (unsigned i = 0; i < n->mNumMeshes; ++i) {
    const unsigned m = n->mMeshes[i];
    if (m >= s_.mNumMeshes || s_.mMeshes[m] == nullptr)
      fail("node " + one_line(n->mName.C_Str()) + ": mesh " + std::to_string(m) + " does not exist");
    triangles_ += s_.mMeshes[m]->mNumFaces;
    vertices_ += s_.mMeshes[m]->mNumVertices;
    if (triangles_ > limits_.max_triangles)
      fail("more than " + std::to_string(limits_.max_triangles) +
           " triangles (the limit; LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
    if (vertices_ > 3 * limits_.max_triangles + 2)
      fail("more than " + std::to_string(3 * limits_.max_triangles + 2) +
           " vertices (the limit; LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  }
  for (unsigned c = 0; c < n->mNumChildren; ++c) {
    if (n->mChildren == nullptr || n->mChildren[c] == nullptr)
      fail("node " + one_line(n->mName.C_Str()) + ": child " + std::to_string(c) + " is missing");
    count(n->mChildren[c], depth + 1);
  }
}

void Flattener::add_mesh(unsigned index, const Eigen::Affine3d& world) {
  const aiMesh& m = *s_.mMeshes[index];
  const std::string who = "mesh " + std::to_string(index);
  const auto base = static_cast<std::uint32_t>(out_.mesh.positions.size());
  if (m.mNumVertices > 0 && m.mVertices == nullptr) fail(who + ": has no positions");
  for (unsigned v = 0; v < m.mNumVertices; ++v) {
    const Eigen::Vector3d q(m.mVertices[v].x, m.mVertices[v].y, m.mVertices[v].z);
    if (!q.allFinite()) fail(who + ": vertex " + std::to_string(v) + " is not finite");
    const Eigen::Vector3d w = world * q;
    if (!w.allFinite()) fail(who + ": vertex " + std::to_string(v) + " is not finite after its node transform");
    out_.mesh.positions.push_back(w);
  }
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    const aiFace& face = m.mFaces[f];
    if (face.mNumIndices != 3 || face.mIndices == nullptr) {
      ++skipped_;
      continue;
    }
    for (int k = 0; k < 3; ++k)
      if (face.mIndices[k] >= m.mNumVertices)
        fail(who + ": face " + std::to_string(f) + ": index " + std::to_string(face.mIndices[k]) + " >= vertex count " +
             std::to_string(m.mNumVertices));
    out_.mesh.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
  }
}

void Flattener::visit(const aiNode* n, const Eigen::Affine3d& parent) {
  const Eigen::Affine3d local = to_eigen(n->mTransformation);
  if (!local.matrix().allFinite()) fail("node " + one_line(n->mName.C_Str()) + ": transform is not finite");
  const Eigen::Affine3d world = parent * local;
  for (unsigned i = 0; i < n->mNumMeshes; ++i) add_mesh(n->mMeshes[i], world);
  for (unsigned c = 0; c < n->mNumChildren; ++c) visit(n->mChildren[c], world);
}

// What a glTF shape ignores silently by never reading it, said once per kind.
void Flattener::warn_ignored() {
  std::size_t materials = 0, textures = s_.mNumTextures, skins = 0, animations = s_.mNumAnimations;
  std::string outside;  // the first texture path that leaves the folder: never read, said so
  for (unsigned i = 0; i < s_.mNumMaterials; ++i) {
    const aiMaterial* mat = s_.mMaterials[i];
    if (mat == nullptr) continue;
    aiString mname;
    if (mat->Get(AI_MATKEY_NAME, mname) != AI_SUCCESS || std::string(mname.C_Str()) != AI_DEFAULT_MATERIAL_NAME)
      ++materials;
    for (int t = aiTextureType_DIFFUSE; t <= AI_TEXTURE_TYPE_MAX; ++t)
      for (unsigned k = 0; k < mat->GetTextureCount(static_cast<aiTextureType>(t)); ++k) {
        aiString path;
        if (mat->GetTexture(static_cast<aiTextureType>(t), k, &path) != AI_SUCCESS) continue;
        ++textures;
        if (const std::string p = texture_problem(path.C_Str()); !p.empty() && outside.empty()) outside = p;
      }
  }
  for (unsigned i = 0; i < s_.mNumMeshes; ++i) {
    if (s_.mMeshes[i]->mNumBones > 0) ++skins;
    if (s_.mMeshes[i]->mNumAnimMeshes > 0) ++animations;
  }
  auto warn = [&](std::size_t n, const std::string& what) {
    if (n > 0) out_.warnings.push_back(name_ + ": " + what + " ignored (" + std::to_string(n) + ")");
  };
  warn(materials, "materials");
  if (!outside.empty())
    out_.warnings.push_back(name_ + ": textures ignored (" + std::to_string(textures) + "; " + outside +
                            ", never read)");
  else warn(textures, "textures");
  warn(skins, "skins (meshes with bones)");
  warn(animations, "animations and morph targets");
  if (skipped_ > 0)
    out_.warnings.push_back(name_ + ": " + std::to_string(skipped_) + " points and lines skipped (not triangles)");
}

AssimpMesh Flattener::run() {
  if (s_.mRootNode == nullptr) fail("has no node hierarchy");
  count(s_.mRootNode, 0);
  out_.mesh.positions.reserve(vertices_);
  out_.mesh.triangles.reserve(triangles_);
  Eigen::Affine3d frame = Eigen::Affine3d::Identity();
  frame.linear() = file_frame(s_, name_);
  visit(s_.mRootNode, frame);
  warn_ignored();
  if (out_.mesh.triangles.empty())
    fail(skipped_ > 0 ? "no triangles (" + std::to_string(skipped_) + " points and lines skipped)" : "no triangles");
  return std::move(out_);
}

}  // namespace

namespace assimp_detail {

AssimpMesh import_assimp_here(std::string_view bytes, const std::string& name, const std::filesystem::path& base_dir,
                              const AssimpLimits& limits) {
  const std::string ext = lower_extension(name);
  Assimp::Importer importer;
  // The shape is known to assimp by a plain name of the right extension: the importer is chosen
  // by it, and the files it names resolve against the shape's folder, never the working folder.
  const std::string main = "shape" + ext;
  auto* io = new ConfinedIO(main, bytes, base_dir, limits.max_file_bytes);
  importer.SetIOHandler(io);                                            // the importer owns it
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);  // bones never become triangles
  importer.SetPropertyBool(AI_CONFIG_FBX_CONVERT_TO_M, false);          // file_frame() scales, once
  const unsigned flags = aiProcess_Triangulate | aiProcess_ValidateDataStructure;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(main, flags);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    fail_input(name, "assimp: " + one_line(e.what()));
  }
  if (!io->refusal().empty()) fail_input(name, io->refusal());
  if (scene == nullptr) {
    std::string why = one_line(importer.GetErrorString());
    // Assimp names the file by the name it was given; the user knows it by theirs.
    const std::string own = std::filesystem::path(name).filename().string();
    for (std::size_t at = 0; (at = why.find(main, at)) != std::string::npos; at += own.size())
      why.replace(at, main.size(), own);
    if (why.empty()) why = "the importer refused the file";
    fail_input(name, "cannot be read as " + ext.substr(1) + ": " + why);
  }
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) fail_input(name, "no triangles (the file holds no meshes)");
  return Flattener(*scene, name, limits).run();
}

}  // namespace assimp_detail

bool is_assimp_shape(const std::string& path) {
  const std::string e = lower_extension(path);
  return std::find(std::begin(kExtensions), std::end(kExtensions), e) != std::end(kExtensions);
}

const char* assimp_extensions() { return ".fbx .obj .dae .ply .stl .3ds"; }

std::size_t default_max_assimp_bytes() {
  return static_cast<std::size_t>(std::min<std::uint64_t>(memory_budget() / kAssimpBytesPerFileByte, 512u << 20));
}

AssimpMesh load_assimp_bytes(const std::string& bytes, const std::string& name, const std::filesystem::path& base_dir,
                             const AssimpLimits& limits) {
  if (bytes.empty()) fail_input(name, "empty file");
  if (bytes.size() > limits.max_file_bytes)
    fail_input(name, std::to_string(bytes.size()) + " bytes exceeds the limit of " +
                         std::to_string(limits.max_file_bytes) + " bytes");
  const std::string ext = lower_extension(name);
  if (!is_assimp_shape(name))
    fail_input(name, "not a shape format read through assimp (expected " + std::string(assimp_extensions()) + ")");
  precheck(bytes, name, ext, limits);

  return run_isolated(bytes, name, base_dir, limits);
}

AssimpMesh load_assimp(const std::filesystem::path& path, const AssimpLimits& limits) {
  const Activity reading("reading the shape " + path.string());
  const std::string name = path.string();
  const std::string bytes = read_regular_file(path, limits.max_file_bytes, name);
  std::filesystem::path base = path.parent_path();
  if (base.empty()) base = ".";
  return load_assimp_bytes(bytes, name, base, limits);
}

}  // namespace lp
