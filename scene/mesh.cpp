// Triangle meshes through assimp: every mesh of the file, node transforms applied, one TriMesh.
#include "scene/mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <system_error>

#include "base/input_file.hpp"
#include "scene/scene_limits.hpp"

namespace snake::io {
namespace {

// Appends the meshes of `node` and its children, with `parent` the accumulated transform.
void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, double scale,
                 TriMesh& out) {
  const aiMatrix4x4 T = parent * node.mTransformation;
  // Normals transform with the inverse transpose of the linear part.
  aiMatrix3x3 N(T);
  N.Inverse().Transpose();
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    const int base = static_cast<int>(out.vertices.size());
    const bool normals = mesh.HasNormals();
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = T * mesh.mVertices[v];
      out.vertices.emplace_back(scale * p.x, scale * p.y, scale * p.z);
      if (normals) {
        aiVector3D n = N * mesh.mNormals[v];
        const double len = n.Length();
        out.normals.emplace_back(len > 0 ? Eigen::Vector3d(n.x / len, n.y / len, n.z / len)
                                         : Eigen::Vector3d::UnitZ());
      }
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines survive aiProcess_Triangulate
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                 base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    append_node(scene, *node.mChildren[c], T, scale, out);
}

// An OBJ file with only what load_mesh uses: vertices and faces. assimp's OBJ parser looks
// every `o`/`g` object and `usemtl` material up by name in a list, quadratic in their number
// (200k one-triangle groups took 170 s, deaf to signals); all meshes are merged into one
// TriMesh here anyway, so names, groups, smoothing groups and materials are dropped first.
std::string obj_geometry_only(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t nl = text.find('\n', at);
    if (nl == std::string::npos) nl = text.size();
    std::size_t b = at;
    while (b < nl && (text[b] == ' ' || text[b] == '\t')) ++b;
    const bool keep = b + 1 < nl && (text[b] == 'v' || text[b] == 'f') &&
                      (text[b + 1] == ' ' || text[b + 1] == '\t' ||
                       (text[b] == 'v' && (text[b + 1] == 'n' || text[b + 1] == 't')));
    if (keep) out.append(text, at, nl - at).push_back('\n');
    at = nl + 1;
  }
  return out;
}

bool has_obj_extension(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext.size() == 4 && (ext[1] == 'o' || ext[1] == 'O') && (ext[2] == 'b' || ext[2] == 'B') &&
         (ext[3] == 'j' || ext[3] == 'J');
}

}  // namespace

bool load_mesh(const std::string& path, double scale, TriMesh& out, std::string& error) {
  out = TriMesh{};
  error.clear();
  if (!std::isfinite(scale) || scale <= 0.0) {
    error = "mesh scale must be > 0 for \"" + path + "\"";
    return false;
  }
  std::error_code ec;
  // assimp would report a directory or a missing file less clearly.
  if (!std::filesystem::is_regular_file(path, ec)) {
    error = "Unable to open file \"" + path + "\"";
    return false;
  }
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxMeshFileBytes) {
    error = "\"" + path + "\": mesh file is " + std::to_string(bytes) +
            " bytes, larger than the limit of 64 MB for meshes";
    return false;
  }
  Assimp::Importer importer;
  const unsigned flags =
      aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals;
  const aiScene* scene = nullptr;
  if (has_obj_extension(path)) {
    std::string text;
    if (!read_input_file(path, {kMaxMeshFileBytes, "meshes"}, text, error)) {
      error = "\"" + path + "\": " + error;
      return false;
    }
    const std::string geometry = obj_geometry_only(text);
    scene = importer.ReadFileFromMemory(geometry.data(), geometry.size(), flags, "obj");
  } else {
    scene = importer.ReadFile(path, flags);
  }
  if (scene == nullptr || scene->mRootNode == nullptr ||
      (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    error = importer.GetErrorString();
    if (error.empty()) error = "cannot read mesh";
    // Every message names the file, whatever assimp said.
    if (error.find(path) == std::string::npos) error = "\"" + path + "\": " + error;
    return false;
  }
  std::size_t faces = 0;
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) faces += scene->mMeshes[k]->mNumFaces;
  if (faces > kMaxMeshTriangles) {
    error = "\"" + path + "\": mesh has " + std::to_string(faces) +
            " faces, more than the limit of " + std::to_string(kMaxMeshTriangles) + " triangles";
    return false;
  }
  append_node(*scene, *scene->mRootNode, aiMatrix4x4(), scale, out);
  if (out.normals.size() != out.vertices.size()) out.normals.clear();
  for (const Eigen::Vector3d& v : out.vertices) {
    if (!v.allFinite()) {
      out = TriMesh{};
      error = "\"" + path + "\": mesh has a non-finite vertex";
      return false;
    }
  }
  if (out.triangles.empty()) {
    out = TriMesh{};
    error = "\"" + path + "\": mesh has no triangles";
    return false;
  }
  return true;
}

}  // namespace snake::io
