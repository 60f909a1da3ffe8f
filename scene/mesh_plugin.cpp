// snakesim_mesh.so's entry point (built with scene/mesh.cpp and assimp; see scene/mesh_plugin.hpp).
#include "scene/mesh_plugin.hpp"

extern "C" __attribute__((visibility("default"))) const snake::io::MeshPlugin*
snakesim_mesh_plugin_v1() {
  static const snake::io::MeshPlugin api{&snake::io::load_mesh};
  return &api;
}
