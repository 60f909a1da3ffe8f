// End to end: the run folder explains itself (scene.json, columns.json, the summary's version,
// command line, scene path, distances, energy, propulsion), --outputs and --velocities choose
// what is written, and a run leaves nothing of an earlier run's outputs behind.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/files.hpp"
#include "tests/test_temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kExe = SNAKESIM_EXE;
const std::string kScenes = std::string(SNAKESIM_ASSETS) + "/scenes";

using snake::test::csv_fields;
using snake::test::first_line;
using snake::test::read_file;
using snake::test::TempDir;

long count_lines(const fs::path& p) {
  const std::string t = read_file(p);
  return static_cast<long>(std::count(t.begin(), t.end(), '\n'));
}

// Runs snakesim with `args` (each quoted), output to `log`; returns the exit code.
int snakesim(const std::vector<std::string>& args, const fs::path& log) {
  std::string cmd = "'" + kExe + "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  cmd += " >'" + log.string() + "' 2>&1 </dev/null";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

json read_json(const fs::path& p) { return json::parse(read_file(p)); }

TEST(RunFolder, ExplainsItselfAndDescribesEveryColumn) {
  TempDir d;
  const fs::path out = d.path / "out";
  const std::string scene = kScenes + "/paper.json";
  ASSERT_EQ(snakesim({"run", scene, "--out", out.string(), "--duration", "0.3", "--quiet"},
                     d.path / "log"),
            0)
      << read_file(d.path / "log");
  for (const char* f : {"trajectory.csv", "events.csv", "joints.csv", "energy.csv", "summary.json",
                        "scene.json", "columns.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::exists(out / "contacts.csv"));  // not in the default outputs
  const json s = read_json(out / "summary.json");
  EXPECT_FALSE(s.value("version", std::string()).empty());
  const std::string cl = s.value("command_line", std::string());
  EXPECT_NE(cl.find(" run "), std::string::npos) << cl;
  EXPECT_NE(cl.find("--duration 0.3"), std::string::npos) << cl;
  EXPECT_EQ(s.value("scene", std::string()), fs::path(scene).lexically_normal().string());
  EXPECT_TRUE(fs::path(s.value("scene", std::string())).is_absolute());
  const std::vector<double> a = s["cg_start"], b = s["cg_end"];
  const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
  EXPECT_NEAR(s.value("distance", -1.0), std::hypot(dx, dy), 1e-15);
  EXPECT_NEAR(s.value("distance_3d", -1.0), std::sqrt(dx * dx + dy * dy + dz * dz), 1e-15);
  EXPECT_GT(s.value("wall_seconds", 0.0), 0.0);
  EXPECT_GT(s.value("step_microseconds", 0.0), 0.0);
  EXPECT_LT(s.value("step_microseconds", 0.0) * 1e-6 * s.value("steps", 0.0),
            s.value("wall_seconds", 0.0));
  const json& e = s["energy"];
  for (const char* k : {"kinetic_start", "kinetic_end", "potential_start", "potential_end",
                        "actuator_work", "actuator_energy", "friction_loss", "impact_loss",
                        "balance_error", "max_abs_balance_error"})
    EXPECT_TRUE(e.contains(k)) << k;
  EXPECT_GT(e.value("actuator_energy", 0.0), 0.0);
  EXPECT_GT(e.value("friction_loss", 0.0), 0.0);
  const double total_mass = 77.0, g = 9.81;
  EXPECT_NEAR(s.value("cost_of_transport", 0.0),
              e.value("actuator_energy", 0.0) / (total_mass * g * s.value("distance", 1.0)), 1e-12);
  ASSERT_EQ(s["propulsion"]["sources"].size(), 11u);  // the ground and ten obstacles
  EXPECT_EQ(s["propulsion"]["sources"][0].value("source", std::string()), "ground");
  EXPECT_EQ(s["propulsion"]["sources"][3].value("source", std::string()), "obstacle_3");

  // columns.json: every column of every CSV, in file order.
  const json cols = read_json(out / "columns.json");
  for (const char* f : {"trajectory.csv", "events.csv", "joints.csv", "energy.csv"}) {
    ASSERT_TRUE(cols.contains(f)) << f;
    const std::vector<std::string> header = csv_fields(first_line(out / f));
    ASSERT_EQ(cols[f].size(), header.size()) << f;
    for (std::size_t k = 0; k < header.size(); ++k) {
      EXPECT_EQ(cols[f][k].value("name", std::string()), header[k]) << f;
      EXPECT_TRUE(cols[f][k].contains("unit"));
      EXPECT_FALSE(cols[f][k].value("meaning", std::string()).empty());
    }
  }
  EXPECT_FALSE(cols.contains("contacts.csv"));

  // scene.json is a valid scene that reproduces the run.
  ASSERT_EQ(snakesim({"validate", (out / "scene.json").string()}, d.path / "log"), 0)
      << read_file(d.path / "log");
  const json sc = read_json(out / "scene.json");
  EXPECT_EQ(sc["obstacles"].size(), 10u);
  EXPECT_DOUBLE_EQ(sc["simulation"].value("duration", 0.0), 0.3);  // resolved: the override
  EXPECT_DOUBLE_EQ(sc["solver"].value("max_fallback_iterations", 0.0), 5000.0);  // a default
  const fs::path again = d.path / "again";
  ASSERT_EQ(snakesim({"run", (out / "scene.json").string(), "--out", again.string(), "--quiet"},
                     d.path / "log"),
            0);
  EXPECT_EQ(read_file(again / "trajectory.csv"), read_file(out / "trajectory.csv"));
}

TEST(RunFolder, OutputsChooseTheCsvsAndVelocitiesAddU) {
  TempDir d;
  const std::string scene = kScenes + "/open_ground.json";
  const fs::path only = d.path / "only", all = d.path / "all", vel = d.path / "vel";
  ASSERT_EQ(snakesim({"run", scene, "--out", only.string(), "--duration", "0.1", "--quiet",
                      "--outputs", "trajectory"},
                     d.path / "log"),
            0);
  for (const char* f : {"events.csv", "joints.csv", "energy.csv", "contacts.csv"})
    EXPECT_FALSE(fs::exists(only / f)) << f;
  for (const char* f : {"trajectory.csv", "summary.json", "scene.json", "columns.json"})
    EXPECT_TRUE(fs::exists(only / f)) << f;
  ASSERT_EQ(snakesim({"run", scene, "--out", all.string(), "--duration", "0.1", "--quiet",
                      "--outputs", "all"},
                     d.path / "log"),
            0);
  for (const char* f : {"trajectory.csv", "events.csv", "joints.csv", "energy.csv", "contacts.csv"})
    EXPECT_TRUE(fs::exists(all / f)) << f;
  EXPECT_EQ(first_line(all / "contacts.csv"),
            "t,link,target,x,y,z,nx,ny,nz,fn,ft_x,ft_y,ft_z,gap,mode");
  EXPECT_GE(count_lines(all / "contacts.csv"), 10 * 22);  // 22 ground contacts a sample
  EXPECT_EQ(read_file(all / "trajectory.csv"), read_file(only / "trajectory.csv"));
  // Bad lists: exit 2, naming the option.
  for (const char* bad : {"trajectory,forces", "", "all,events"}) {
    const fs::path o = d.path / "bad";
    EXPECT_EQ(
        snakesim({"run", scene, "--out", o.string(), "--quiet", "--outputs", bad}, d.path / "log"),
        2)
        << bad;
    EXPECT_NE(read_file(d.path / "log").find("--outputs"), std::string::npos);
    EXPECT_FALSE(fs::exists(o / "trajectory.csv"));
  }
  // --velocities: the same columns first, then 6 per link.
  ASSERT_EQ(snakesim({"run", scene, "--out", vel.string(), "--duration", "0.1", "--quiet",
                      "--outputs", "trajectory", "--velocities"},
                     d.path / "log"),
            0);
  const std::vector<std::string> h0 = csv_fields(first_line(only / "trajectory.csv"));
  const std::vector<std::string> h1 = csv_fields(first_line(vel / "trajectory.csv"));
  ASSERT_EQ(h1.size(), h0.size() + 66);
  EXPECT_EQ(h1[h0.size()], "vx_1");
  EXPECT_EQ(h1.back(), "omega3_11");
  EXPECT_EQ(read_json(vel / "columns.json")["trajectory.csv"].size(), h1.size());
}

// joints.csv's reference columns are the gait's at the row's t for a table gait too (they
// were 0): reference_gait.csv's rows at 0, 0.05 and 0.10 s, and halfway between two rows the
// mean of the two (linear interpolation); the table is in degrees, the columns in radians.
TEST(RunFolder, JointsCsvReferencesOfATableGaitAreTheTable) {
  TempDir d;
  const fs::path out = d.path / "table";
  ASSERT_EQ(
      snakesim({"run", kScenes + "/reference_gait.json", "--out", out.string(), "--duration", "0.1",
                "--quiet", "--outputs", "joints", "--set", "simulation.sample_rate=40"},
               d.path / "log"),
      0)
      << read_file(d.path / "log");
  const snake::test::Csv joints = snake::test::read_csv(out / "joints.csv");
  const snake::test::Csv table = snake::test::read_csv(kScenes + "/reference_gait.csv");
  ASSERT_EQ(joints.rows.size(), 5u);  // t = 0, 0.025, 0.05, 0.075, 0.1
  ASSERT_GE(table.rows.size(), 3u);
  const double deg = 3.14159265358979323846 / 180.0;
  auto table_at = [&](std::size_t row, const std::string& col) {
    return std::stod(table.rows[row][static_cast<std::size_t>(table.col(col))]) * deg;
  };
  for (int j = 1; j <= 10; ++j) {
    const std::string h = "alpha_h_" + std::to_string(j), v = "alpha_v_" + std::to_string(j);
    const std::string hr = "alpha_h_ref_" + std::to_string(j),
                      vr = "alpha_v_ref_" + std::to_string(j);
    for (std::size_t k = 0; k < 5; ++k) {
      const auto& row = joints.rows[k];
      const double want_h =
          k % 2 == 0 ? table_at(k / 2, h) : 0.5 * (table_at(k / 2, h) + table_at(k / 2 + 1, h));
      const double want_v =
          k % 2 == 0 ? table_at(k / 2, v) : 0.5 * (table_at(k / 2, v) + table_at(k / 2 + 1, v));
      EXPECT_NEAR(std::stod(row[static_cast<std::size_t>(joints.col(hr))]), want_h, 1e-12)
          << hr << " at row " << k;
      EXPECT_NEAR(std::stod(row[static_cast<std::size_t>(joints.col(vr))]), want_v, 1e-12)
          << vr << " at row " << k;
    }
  }
  // Not all zero: the table's second joint starts at 7.66 deg.
  EXPECT_GT(std::stod(joints.rows[0][static_cast<std::size_t>(joints.col("alpha_h_ref_2"))]), 0.13);
}

TEST(RunFolder, RerunLeavesNothingOfTheEarlierRun) {
  TempDir d;
  const fs::path out = d.path / "out";
  const std::string scene = kScenes + "/open_ground.json";
  ASSERT_EQ(snakesim({"run", scene, "--out", out.string(), "--duration", "0.3", "--quiet",
                      "--outputs", "all", "--frames", "--width", "64", "--height", "36"},
                     d.path / "log"),
            0)
      << read_file(d.path / "log");
  ASSERT_TRUE(fs::exists(out / "frames" / "frame_00009.png"));
  std::ofstream(out / "video.mp4") << "an earlier run's video";
  std::ofstream(out / "notes.txt") << "the user's own file";
  // Fewer frames, fewer outputs, no --video: nothing of the first run survives.
  ASSERT_EQ(snakesim({"run", scene, "--out", out.string(), "--duration", "0.1", "--quiet",
                      "--outputs", "trajectory", "--frames", "--width", "64", "--height", "36"},
                     d.path / "log"),
            0)
      << read_file(d.path / "log");
  long frames = 0;
  for (const auto& e : fs::directory_iterator(out / "frames")) frames += e.is_regular_file();
  EXPECT_EQ(frames, 4);  // t = 0, 1/30, 2/30, 3/30
  for (const char* f : {"events.csv", "joints.csv", "energy.csv", "contacts.csv", "video.mp4"})
    EXPECT_FALSE(fs::exists(out / f)) << f;
  EXPECT_EQ(count_lines(out / "trajectory.csv"), 12);  // header and t = 0, 0.01, ..., 0.1
  EXPECT_TRUE(fs::exists(out / "notes.txt"));          // not an output: left alone
  // A run without frames after one with them.
  ASSERT_EQ(snakesim({"run", scene, "--out", out.string(), "--duration", "0.1", "--quiet"},
                     d.path / "log"),
            0);
  EXPECT_FALSE(fs::exists(out / "frames"));
}

// snakesim plot DIR without --scene: the scene comes from the folder; every figure as PNG,
// SVG and PDF with its data CSV, the study figures included.
TEST(RunFolder, PlotMakesEveryFigureFromTheFolderAlone) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  TempDir d;
  const fs::path out = d.path / "out";
  ASSERT_EQ(snakesim({"run", kScenes + "/paper.json", "--out", out.string(), "--duration", "1.0",
                      "--quiet", "--outputs", "all"},
                     d.path / "log"),
            0);
  ASSERT_EQ(snakesim({"plot", out.string()}, d.path / "log"), 0) << read_file(d.path / "log");
  for (const char* f :
       {"cg", "cg_path", "contacts", "joint_angles", "propulsion", "propulsion_impulse", "energy"})
    for (const char* ext : {".png", ".svg", ".pdf", ".csv"})
      EXPECT_GT(fs::file_size(out / "plots" / (std::string(f) + ext)), 100u) << f << ext;
  EXPECT_EQ(read_file(out / "plots" / "propulsion.pdf").substr(0, 5), "%PDF-");
  // The CG path figure drew the scene's ten obstacles (their numbers are in the SVG).
  const std::string svg = read_file(out / "plots" / "cg_path.svg");
  EXPECT_NE(svg.find(">10<"), std::string::npos);
  // joint_angles.csv: t and four angle columns per joint, in degrees.
  EXPECT_EQ(csv_fields(first_line(out / "plots" / "joint_angles.csv")).size(), 1u + 4 * 10);
  // Without the optional CSVs the figures that need them are skipped, the others made.
  fs::remove(out / "contacts.csv");
  fs::remove(out / "joints.csv");
  ASSERT_EQ(snakesim({"plot", out.string(), "--out", (d.path / "p2").string()}, d.path / "log"), 0);
  EXPECT_TRUE(fs::exists(d.path / "p2" / "energy.pdf"));
  EXPECT_FALSE(fs::exists(d.path / "p2" / "propulsion.png"));
  EXPECT_NE(read_file(d.path / "log").find("skipped propulsion"), std::string::npos);
}

// The top view of a terrain run: `snakesim plot` reads the run folder's scene.json, which keeps
// the terrain, and draws the heightfield as height colours under the CG path (issue 20).
TEST(RunFolder, PlotDrawsTheTerrainOfTheRun) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  TempDir d;
  const fs::path out = d.path / "out";
  ASSERT_EQ(snakesim({"run", kScenes + "/rubble.json", "--out", out.string(), "--duration", "0.05",
                      "--quiet"},
                     d.path / "log"),
            0)
      << read_file(d.path / "log");
  const nlohmann::json scene = nlohmann::json::parse(read_file(out / "scene.json"));
  ASSERT_EQ(scene["terrain"].size(), 1u);
  EXPECT_EQ(scene["terrain"][0]["type"], "heightfield");
  ASSERT_EQ(snakesim({"plot", out.string()}, d.path / "log"), 0) << read_file(d.path / "log");
  const std::string svg = read_file(out / "plots" / "cg_path.svg");
  EXPECT_NE(svg.find("terrain height [m]"), std::string::npos);  // the colour bar
  EXPECT_NE(svg.find("<image"), std::string::npos);              // the heightfield
  EXPECT_NE(svg.find("0.045<"), std::string::npos);  // colour bar up to the tallest stone, 4.9 cm
}

}  // namespace
