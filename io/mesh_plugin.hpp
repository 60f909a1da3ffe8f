// The mesh reader as a plugin (io/plugin.hpp): snakesim_mesh.so holds io/mesh.cpp and assimp;
// the command line's io::load_mesh and io::is_convex (io/mesh_lazy.cpp) load it on the first
// mesh, so a run without meshes never loads assimp. Libraries and programs that link
// snakesim::snakesim call io/mesh.cpp directly.
#pragma once

#include <string>

#include "io/mesh.hpp"

namespace snake::io {

struct MeshPlugin {
  bool (*load_mesh)(const std::string& path, double scale, TriMesh& out, std::string& error);
  bool (*is_convex)(const TriMesh& mesh, std::string& why);
};

}  // namespace snake::io

/// The plugin's one entry point.
extern "C" const snake::io::MeshPlugin* snakesim_mesh_plugin_v1();
