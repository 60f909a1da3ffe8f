// Start-up (README, "Start-up"): the command line loads the renderer (OSMesa, LLVM), assimp
// and Open MPI only when a run needs them, from its plugins (base/plugin.hpp). Checked with the
// dynamic loader's own list of the files it opens (LD_DEBUG=files), not with a clock.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/files.hpp"
#include "tests/test_temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kExe = SNAKESIM_EXE;
const std::string kScenes = std::string(SNAKESIM_ASSETS) + "/scenes";

struct Loaded {
  int code = -1;
  std::string files;  // the loader's "file=..." lines
  // A library by its soname (file=libX...) or a plugin by its file name (file=/dir/snakesim_X.so).
  bool has(const std::string& lib) const {
    return files.find("file=" + lib) != std::string::npos ||
           files.find("/" + lib) != std::string::npos;
  }
};

// Runs snakesim with LD_DEBUG=files (the loader writes to stderr; stdout is dropped).
Loaded run_traced(const std::string& args) {
  Loaded r;
  const std::string cmd = "LD_DEBUG=files '" + kExe + "' " + args + " 2>&1 >/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p) != nullptr) {
    const std::string line = buf.data();
    if (line.find("file=") != std::string::npos) r.files += line;
  }
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

using snake::test::TempDir;

TEST(CliStartup, HelpValidateAndRunLoadNoRendererAssimpOrMpi) {
  TempDir d;
  const std::string one_step = " --duration 0.001 --quiet --out " + (d.path / "one").string();
  struct Case {
    std::string args;
    bool fcl;  // FCL's detector: terrain, meshes, more than 16 obstacles, or --detector fcl
  };
  for (const Case& c : {Case{"--help", false}, Case{"validate " + kScenes + "/paper.json", false},
                        Case{"run " + kScenes + "/open_ground.json" + one_step, false},
                        Case{"run " + kScenes + "/paper.json" + one_step, false},
                        Case{"run " + kScenes + "/paper.json" + one_step + " --detector fcl", true},
                        Case{"run " + kScenes + "/dense_field.json" + one_step, true}}) {
    const Loaded r = run_traced(c.args);
    EXPECT_EQ(r.code, 0) << c.args;
    EXPECT_TRUE(r.has("libc.so")) << c.args << ": LD_DEBUG=files traced nothing?\n" << r.files;
    for (const char* lib : {"libOSMesa", "libLLVM", "libassimp", "libmpi", "snakesim_render",
                            "snakesim_mesh", "snakesim_mpi", "libpng", "libdeflate"})
      EXPECT_FALSE(r.has(lib)) << c.args << " loaded " << lib << ":\n" << r.files;
    EXPECT_EQ(r.has("libfcl"), c.fcl) << c.args << ":\n" << r.files;
    EXPECT_EQ(r.has("snakesim_fcl.so"), c.fcl) << c.args << ":\n" << r.files;
  }
}

// --detector auto takes every pair for a few cylinders and boxes, FCL for more: the same
// contacts in the same order, so every output is the same bytes (sim/detector.hpp).
TEST(CliStartup, AutoBruteAndFclDetectorsWriteTheSameBytes) {
  TempDir d;
  const fs::path boxes = d.path / "boxes.json";
  // Two boxes and a cylinder that the paper gait touches within 1.5 s (each obstacle has
  // 65-105 rows in contacts.csv).
  std::ofstream(boxes) << R"({"obstacles": [
      {"shape": "box", "center": [0.3, 0.32], "size": [0.3, 0.2, 0.3], "yaw_deg": 20},
      {"shape": "box", "center": [-0.4, -0.3], "size": [0.4, 0.2, 0.05], "yaw_deg": -35},
      {"shape": "cylinder", "center": [0.9, -0.3], "radius": 0.15}]})";
  for (const std::string& scene : {kScenes + "/paper.json", boxes.string()}) {
    std::string first;
    for (const char* kind : {"auto", "brute", "fcl"}) {
      const fs::path out = d.path / (fs::path(scene).stem().string() + "_" + kind);
      const std::string cmd = "'" + kExe + "' run '" + scene + "' --duration 1.5 --quiet " +
                              "--outputs all --detector " + kind + " --out '" + out.string() + "'";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
      const std::string bytes = snake::test::read_file(out / "contacts.csv");
      const std::string all = bytes + snake::test::read_file(out / "trajectory.csv") +
                              snake::test::read_file(out / "events.csv");
      EXPECT_NE(bytes.find("obstacle_2"), std::string::npos) << scene << ": no obstacle contact";
      if (first.empty()) {
        first = all;
      } else {
        EXPECT_EQ(all, first) << scene << ": --detector " << kind << " differs from auto";
      }
    }
  }
}

TEST(CliStartup, MeshSceneLoadsAssimpOnly) {
  TempDir d;
  const fs::path scene = d.path / "mesh.json";
  std::ofstream(scene) << R"({"obstacles": [{"shape": "mesh", "file": ")"
                       << std::string(SNAKESIM_ASSETS) + "/meshes/hex_prism.obj"
                       << R"(", "center": [3, 3]}]})";
  const Loaded r = run_traced("validate " + scene.string());
  EXPECT_EQ(r.code, 0) << r.files;
  EXPECT_TRUE(r.has("libassimp")) << r.files;
  EXPECT_TRUE(r.has(std::string(fs::path(kExe).parent_path() / "snakesim_mesh.so"))) << r.files;
  EXPECT_FALSE(r.has("libOSMesa")) << r.files;
}

TEST(CliStartup, FramesLoadTheRendererFromBesideTheExecutable) {
  TempDir d;
  const Loaded r = run_traced("run " + kScenes + "/paper.json --out " + (d.path / "f").string() +
                              " --duration 0.1 --quiet --frames --width 64 --height 48 --fps 10");
  EXPECT_EQ(r.code, 0) << r.files;
  EXPECT_TRUE(r.has(std::string(fs::path(kExe).parent_path() / "snakesim_render.so"))) << r.files;
  EXPECT_TRUE(r.has("libOSMesa")) << r.files;
  EXPECT_FALSE(r.has("libmpi")) << r.files;
  EXPECT_TRUE(fs::exists(d.path / "f" / "frames" / "frame_00000.png"));
}

TEST(CliStartup, AMissingPluginIsAClearErrorNotACrash) {
  TempDir d;
  // SNAKESIM_PLUGIN_DIR is looked in first; an empty folder there still finds the real plugin
  // beside the executable, so point the executable's copy elsewhere: copy it alone.
  const fs::path exe = d.path / "snakesim";
  fs::copy_file(kExe, exe);
  const std::string cmd = "'" + exe.string() + "' run " + kScenes + "/paper.json --out " +
                          (d.path / "f").string() +
                          " --duration 0.01 --quiet --frames --width 64 --height 48 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  const int st = pclose(p);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 2) << out;
  EXPECT_NE(out.find("snakesim_render.so could not be loaded"), std::string::npos) << out;
}

}  // namespace
