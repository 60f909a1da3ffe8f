// README.md's scene field reference against the loader's own table of keys (SceneLoad::keys:
// every key the scene loader looks up), so the documentation cannot drift from the code.
//
// HOW TO ADD A SCENE KEY
//   1. Read it in its section's file (scene/scene_sections.hpp) with an ObjectReader getter
//   (number, string, object, get...):
//      the getter records it in SceneLoad::keys.
//   2. Add a row to a README.md table whose header is exactly
//        | field | default | unit | meaning |
//      The first column names the key(s) in backticks: a full dotted path first, then
//      optionally more keys of the same parent without the prefix, e.g.
//        | `simulation.duration`, `dt`, `sample_rate` | 20, 0.001, 100 | s, s, Hz | ... |
//      Array elements are written `obstacles[].radius`.
//   3. A key read only under a choice (an obstacle shape, a gait type, a terrain piece type)
//      is looked up only when a scene makes that choice: add one line making it to
//      kCoverageScenes below (the scene need not be valid; the lookups are what counts).
// A section (an object such as `snake.start`) needs no row of its own, but may have one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "scene/scene_json.hpp"
#include "tests/support/files.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kReadme = fs::path(SNAKESIM_ASSETS).parent_path() / "README.md";
const fs::path kScenes = fs::path(SNAKESIM_ASSETS) / "scenes";

// Scenes that together make every choice the loader branches on (see step 3 above).
const std::vector<std::string> kCoverageScenes = {
    "{}",
    R"({"ground": {}, "gait": {"type": "none"}})",
    R"({"obstacles": [{"shape": "cylinder"}, {"shape": "box"}, {"shape": "mesh"}]})",
    R"({"terrain": [{"type": "box"}, {"type": "heightfield"}, {"type": "mesh"}]})",
    R"({"obstacle_field": {"type": "random"}})",
    R"({"obstacle_field": {"type": "rows"}})",
};

using snake::test::read_file;

// "obstacles[]" and "obstacles" are the same section.
std::string normalise(std::string k) {
  if (k.size() > 2 && k.compare(k.size() - 2, 2, "[]") == 0) k.resize(k.size() - 2);
  return k;
}

// The keys of README.md's field tables, each with the line that documents it.
std::map<std::string, int> readme_keys(const std::string& text) {
  std::map<std::string, int> keys;
  std::istringstream in(text);
  std::string line;
  bool in_table = false;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("| field | default | unit | meaning |", 0) == 0) {
      in_table = true;
      continue;
    }
    if (line.empty() || line[0] != '|') {
      in_table = false;
      continue;
    }
    if (!in_table || line.rfind("|---", 0) == 0) continue;
    const size_t end = line.find('|', 1);
    const std::string first =
        line.substr(1, end == std::string::npos ? std::string::npos : end - 1);
    std::string prefix;
    size_t pos = 0;
    bool first_name = true;
    while (true) {
      const size_t a = first.find('`', pos);
      if (a == std::string::npos) break;
      const size_t b = first.find('`', a + 1);
      if (b == std::string::npos) break;
      std::string name = first.substr(a + 1, b - a - 1);
      pos = b + 1;
      if (first_name) {
        const size_t dot = name.rfind('.');
        prefix = dot == std::string::npos ? std::string() : name.substr(0, dot + 1);
        first_name = false;
      } else if (name.find('.') == std::string::npos) {
        name = prefix + name;
      }
      keys.emplace(normalise(name), number);
    }
  }
  return keys;
}

std::set<std::string> loader_keys() {
  std::set<std::string> keys;
  for (const std::string& text : kCoverageScenes) {
    const snake::io::SceneLoad r = snake::io::parse_scene(text, "coverage.json", ".");
    keys.insert(r.keys.begin(), r.keys.end());
  }
  for (const auto& e : fs::directory_iterator(kScenes)) {
    if (e.path().extension() != ".json") continue;
    const snake::io::SceneLoad r = snake::io::load_scene(e.path().string());
    keys.insert(r.keys.begin(), r.keys.end());
  }
  std::set<std::string> out;
  for (const std::string& k : keys) out.insert(normalise(k));
  return out;
}

bool is_section(const std::string& k, const std::set<std::string>& keys) {
  for (const std::string& other : keys)
    if (other.size() > k.size() && other.compare(0, k.size(), k) == 0 &&
        (other[k.size()] == '.' || other[k.size()] == '['))
      return true;
  return false;
}

TEST(SceneKeys, LoaderRecordsTheKeysItLooksUp) {
  const snake::io::SceneLoad r = snake::io::parse_scene(
      R"({"obstacles": [{"center": [5, 0], "radius": 0.1}]})", "t.json", ".");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.keys.count("snake.radius"), 1u);
  EXPECT_EQ(r.keys.count("snake.start.heading_deg"), 1u);
  EXPECT_EQ(r.keys.count("obstacles[].radius"), 1u);
  EXPECT_EQ(r.keys.count("obstacles[].size"), 0u);  // a box's key; this one is a cylinder
  EXPECT_EQ(r.keys.count("obstacles[0].radius"), 0u);
}

TEST(SceneKeys, ParserOfTheReadmeTables) {
  const std::map<std::string, int> k = readme_keys(
      "| field | default | unit | meaning |\n|---|---|---|---|\n"
      "| `simulation.duration`, `dt` | 20, 0.001 | s | x |\n"
      "| `obstacles[]` | [] | | y |\n| `obstacles[].radius` | | m | `not.a.key` |\n\n"
      "| other | table |\n| `ignored.key` | x |\n");
  EXPECT_EQ(k.size(), 4u);
  EXPECT_EQ(k.count("simulation.duration"), 1u);
  EXPECT_EQ(k.count("simulation.dt"), 1u);
  EXPECT_EQ(k.count("obstacles"), 1u);
  EXPECT_EQ(k.count("obstacles[].radius"), 1u);
  EXPECT_EQ(k.at("simulation.dt"), 3);
}

// Every key the loader accepts has a README row.
TEST(SceneKeys, EveryLoaderKeyIsDocumentedInTheReadme) {
  const std::string text = read_file(kReadme);
  ASSERT_FALSE(text.empty()) << "cannot read " << kReadme;
  const std::map<std::string, int> documented = readme_keys(text);
  const std::set<std::string> accepted = loader_keys();
  ASSERT_GT(accepted.size(), 40u);
  for (const std::string& k : accepted) {
    if (documented.count(k) != 0 || is_section(k, accepted)) continue;
    ADD_FAILURE() << "scene key `" << k << "` is read by the loader (scene/scene.cpp) but "
                  << kReadme.string() << " has no row for it: add one to a table headed "
                  << "'| field | default | unit | meaning |' (section \"Scene files\"); "
                  << "see the comment at the top of tests/io_scene_keys_test.cpp";
  }
}

// Every key the README documents is one the loader accepts.
TEST(SceneKeys, EveryReadmeKeyIsReadByTheLoader) {
  const std::string text = read_file(kReadme);
  ASSERT_FALSE(text.empty()) << "cannot read " << kReadme;
  const std::map<std::string, int> documented = readme_keys(text);
  ASSERT_GT(documented.size(), 40u);
  const std::set<std::string> accepted = loader_keys();
  for (const auto& [k, line] : documented) {
    if (accepted.count(k) != 0) continue;
    ADD_FAILURE() << kReadme.string() << ":" << line << ": documents scene key `" << k
                  << "`, but the loader (scene/scene.cpp) never reads it: fix or remove the row, "
                  << "or, if the key is read only under a choice (an obstacle shape, a gait "
                  << "type), add a scene making that choice to kCoverageScenes in "
                  << "tests/io_scene_keys_test.cpp";
  }
}

// The keys scene_to_json writes (a run folder's scene.json), flattened as the loader names them:
// "a.b", objects in arrays "obstacles[].radius"; arrays of numbers are values.
void written_keys(const nlohmann::json& j, const std::string& prefix, std::set<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string k = prefix.empty() ? it.key() : prefix + "." + it.key();
    out.insert(k);
    if (it->is_object()) {
      written_keys(*it, k, out);
    } else if (it->is_array()) {
      for (const auto& e : *it)
        if (e.is_object()) written_keys(e, k + "[]", out);
    }
  }
}

// Valid scenes making every choice the loader branches on (every gait type, obstacle shape,
// terrain type, both ground laws), with the files they need from assets/.
std::vector<std::string> valid_coverage_scenes() {
  const std::string a = SNAKESIM_ASSETS;
  return {
      R"({"gait": {"type": "none"}, "ground": {"friction_along": 0.1, "friction_across": 0.3}})",
      R"({"gait": {"type": "sidewinding"}, "ground": null})",
      R"({"gait": {"type": "rolling"}, "ground": {"slope_deg": 3}})",
      R"({"gait": {"type": "reference", "file": ")" + a + R"(/scenes/reference_gait.csv"}})",
      R"({"obstacles": [{"shape": "cylinder", "center": [2, 2], "radius": 0.1},
          {"shape": "box", "center": [3, 3], "size": [1, 1, 1]},
          {"shape": "mesh", "file": ")" +
          a + R"(/meshes/hex_prism.obj", "center": [4, 4]}]})",
      R"({"terrain": [{"type": "box", "center": [5, 5], "size": [1, 1, 0.1]},
          {"type": "heightfield", "file": ")" +
          a + R"(/scenes/rubble_heights.csv", "origin": [9, 9]},
          {"type": "mesh", "file": ")" +
          a + R"(/meshes/hex_prism.obj", "position": [6, 6, 0]}]})",
  };
}

// scene.json repeats a run only if the writer writes every key the loader reads: the loader's
// keys, the writer's keys and (above) the README's are one set. Not written: `description`
// (free text), `obstacle_field` (its cylinders are written as `obstacles`) and
// `external_controller` (written by sim/run_dir.cpp only into the scene.json of a run that a
// program's controller drove, so that nobody mistakes it for a plain scene run).
TEST(SceneKeys, TheWriterWritesEveryKeyTheLoaderReads) {
  std::set<std::string> read, written;
  std::vector<snake::io::SceneLoad> loads;
  for (const std::string& text : valid_coverage_scenes())
    loads.push_back(snake::io::parse_scene(text, "coverage.json", "."));
  for (const auto& e : fs::directory_iterator(kScenes))
    if (e.path().extension() == ".json") loads.push_back(snake::io::load_scene(e.path().string()));
  for (const snake::io::SceneLoad& r : loads) {
    const std::string text = snake::io::scene_to_json(r.scene).dump();
    ASSERT_TRUE(r.ok) << text;
    for (const std::string& k : r.keys) read.insert(normalise(k));
    std::set<std::string> w;
    written_keys(snake::io::scene_to_json(r.scene), "", w);
    for (const std::string& k : w) written.insert(normalise(k));
    // The written scene reads back with no key left unread and none unknown.
    const snake::io::SceneLoad back =
        snake::io::parse_scene(snake::io::scene_to_json(r.scene).dump(), "back.json", ".");
    EXPECT_TRUE(back.ok) << text;
  }
  for (const std::string& k : read) {
    if (k == "description" || k == "external_controller" || k.rfind("obstacle_field", 0) == 0 ||
        is_section(k, read))
      continue;
    EXPECT_EQ(written.count(k), 1u)
        << "the loader reads `" << k << "` but scene/scene_json.cpp never writes it";
  }
  for (const std::string& k : written)
    EXPECT_EQ(read.count(k), 1u) << "scene/scene_json.cpp writes `" << k
                                 << "`, a key the loader does not read";
}

}  // namespace
