// The mesh reader as a plugin (base/plugin.hpp): snakesim_mesh.so holds scene/mesh.cpp and
// assimp; the command line's io::load_mesh (scene/mesh_lazy.cpp) loads it on the
// first mesh, so a run without meshes never loads assimp. Libraries and programs that link
// snakesim::snakesim call scene/mesh.cpp directly.
#pragma once

#include <string>

#include "scene/mesh.hpp"

namespace snake::io {

struct MeshPlugin {
  bool (*load_mesh)(const std::string& path, double scale, TriMesh& out, std::string& error);
};

}  // namespace snake::io

/// The plugin's one entry point.
extern "C" const snake::io::MeshPlugin* snakesim_mesh_plugin_v1();
