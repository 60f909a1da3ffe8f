// scene/mesh.hpp's load_mesh for the command line: the call goes to the mesh plugin
// (scene/mesh_plugin.hpp), loaded on the first mesh.
#include "base/plugin.hpp"
#include "scene/mesh.hpp"
#include "scene/mesh_plugin.hpp"

namespace snake::io {

namespace {
const MeshPlugin* mesh_plugin(std::string& error) {
  void* entry = plugin_symbol("mesh", "snakesim_mesh_plugin_v1", error);
  if (entry == nullptr) return nullptr;
  return reinterpret_cast<decltype(&snakesim_mesh_plugin_v1)>(entry)();
}
}  // namespace

bool load_mesh(const std::string& path, double scale, TriMesh& out, std::string& error) {
  std::string why;
  const MeshPlugin* p = mesh_plugin(why);
  if (p == nullptr) {
    error = path + ": cannot read meshes: " + why;
    return false;
  }
  return p->load_mesh(path, scale, out, error);
}

}  // namespace snake::io
