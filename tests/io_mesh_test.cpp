// scene/mesh: OBJ and ASCII STL through assimp; errors name the file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scene/mesh.hpp"
#include "tests/test_temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

using snake::test::TempDir;

// Unit cube, quads: 8 shared vertices, 12 triangles after triangulation.
const char* kCubeObj = R"(# unit cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
)";

// Tetrahedron: 4 facets. STL gives each facet its own normal, so the joined vertices stay
// per facet (12).
const char* kTetStl = R"(solid tet
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 0.577 0.577 0.577
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid tet
)";

TEST(MeshLoad, ObjCube) {
  TempDir dir;
  const std::string file = dir.write("cube.obj", kCubeObj);
  snake::io::TriMesh mesh;
  std::string error;
  ASSERT_TRUE(snake::io::load_mesh(file, 1.0, mesh, error)) << error;
  EXPECT_EQ(mesh.vertices.size(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 12u);
  EXPECT_EQ(mesh.normals.size(), mesh.vertices.size());
  for (const Eigen::Vector3d& n : mesh.normals) EXPECT_NEAR(n.norm(), 1.0, 1e-6);
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(t[k], 0);
      EXPECT_LT(t[k], static_cast<int>(mesh.vertices.size()));
    }
}

TEST(MeshLoad, ScaleMultipliesVertices) {
  TempDir dir;
  const std::string file = dir.write("cube.obj", kCubeObj);
  snake::io::TriMesh mesh;
  std::string error;
  ASSERT_TRUE(snake::io::load_mesh(file, 0.25, mesh, error)) << error;
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e9), lo = Eigen::Vector3d::Constant(1e9);
  for (const Eigen::Vector3d& v : mesh.vertices) {
    hi = hi.cwiseMax(v);
    lo = lo.cwiseMin(v);
  }
  EXPECT_NEAR((hi - lo).maxCoeff(), 0.25, 1e-12);
  EXPECT_NEAR((hi - lo).minCoeff(), 0.25, 1e-12);
}

TEST(MeshLoad, AsciiStlTetrahedron) {
  TempDir dir;
  const std::string file = dir.write("tet.stl", kTetStl);
  snake::io::TriMesh mesh;
  std::string error;
  ASSERT_TRUE(snake::io::load_mesh(file, 1.0, mesh, error)) << error;
  EXPECT_EQ(mesh.triangles.size(), 4u);
  EXPECT_EQ(mesh.vertices.size(), 12u);
}

TEST(MeshLoad, MissingFileNamesTheFile) {
  TempDir dir;
  const std::string file = (dir.path / "rock.obj").string();
  snake::io::TriMesh mesh;
  std::string error;
  EXPECT_FALSE(snake::io::load_mesh(file, 1.0, mesh, error));
  EXPECT_EQ(error, "Unable to open file \"" + file + "\"");
  EXPECT_TRUE(mesh.vertices.empty());
}

TEST(MeshLoad, GarbageFileNamesTheFile) {
  TempDir dir;
  std::string bytes;
  for (int k = 0; k < 300; ++k) bytes.push_back(static_cast<char>((k * 37 + 11) % 256));
  const std::string file = dir.write("junk.bin", bytes);
  snake::io::TriMesh mesh;
  std::string error;
  EXPECT_FALSE(snake::io::load_mesh(file, 1.0, mesh, error));
  EXPECT_NE(error.find(file), std::string::npos) << error;
}

TEST(MeshLoad, ObjWithoutFacesIsAnError) {
  TempDir dir;
  const std::string file = dir.write("junk.obj", "garbage garbage 1 2 3\n");
  snake::io::TriMesh mesh;
  std::string error;
  EXPECT_FALSE(snake::io::load_mesh(file, 1.0, mesh, error));
  EXPECT_NE(error.find(file), std::string::npos) << error;
}

TEST(MeshLoad, EmptyFileAndBadScale) {
  TempDir dir;
  const std::string file = dir.write("empty.stl", "");
  snake::io::TriMesh mesh;
  std::string error;
  EXPECT_FALSE(snake::io::load_mesh(file, 1.0, mesh, error));
  EXPECT_NE(error.find(file), std::string::npos) << error;
  const std::string cube = dir.write("cube.obj", kCubeObj);
  EXPECT_FALSE(snake::io::load_mesh(cube, 0.0, mesh, error));
  EXPECT_NE(error.find(cube), std::string::npos) << error;
}

}  // namespace
