// Figures (figures/plot.hpp) and their data (figures/plot_data.hpp), on a small synthetic run:
// 3 links, 101 samples over 1 s, and a known list of contact events.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "base/png_header.hpp"
#include "figures/gnuplot.hpp"
#include "figures/plot.hpp"
#include "figures/plot_data.hpp"
#include "tests/test_temp_dir.hpp"

namespace fs = std::filesystem;
using namespace snake::io;

namespace {

// A fresh folder per test, removed at the end.
using snake::test::TempDir;

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines(const std::string& path) {
  std::vector<std::string> out;
  std::istringstream in(read(path));
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

constexpr int kLinks = 3;
constexpr int kRows = 101;
constexpr double kPi = 3.14159265358979323846;

double x_cg(double t) { return 0.5 * t; }
double y_cg(double t) { return 0.1 * std::sin(2 * kPi * t); }

// trajectory.csv as the contract has it: t,x_cg,y_cg,z_cg, then x_i..e3_i per link.
void write_trajectory(const std::string& path, double y_offset = 0.0) {
  std::ostringstream s;
  s.precision(17);
  s << "t,x_cg,y_cg,z_cg";
  for (int i = 1; i <= kLinks; ++i) {
    for (const char* c : {"x", "y", "z", "e0", "e1", "e2", "e3"}) s << "," << c << "_" << i;
  }
  s << "\n";
  for (int k = 0; k < kRows; ++k) {
    const double t = k * 0.01;
    s << t << "," << x_cg(t) << "," << y_cg(t) + y_offset << ",0.0795";
    for (int i = 1; i <= kLinks; ++i) {
      s << "," << x_cg(t) + 0.269 * (i - 2) << "," << y_cg(t) << ",0.0795,1,0,0,0";
    }
    s << "\n";
  }
  write(path, s.str());
}

// Events out of time order on purpose, with an unknown kind that must be skipped.
const char* kEvents =
    "t,kind,link,target\n"
    "0,contact_close,1,ground_rear\n"
    "0,stick,1,ground_rear\n"
    "0.2,slip,1,ground_rear\n"
    "0.5,contact_open,1,ground_rear\n"
    "0.1,contact_close,2,obstacle_1\n"
    "0.1,impact,2,obstacle_1\n"
    "0.4,contact_open,2,obstacle_1\n"
    "0.3,contact_close,3,ground_front\n"
    "0.6,slip,3,ground_front\n"
    "0.7,contact_open,2,ground_front\n"
    "0.8,stick,1,ground_front\n"
    "0.9,some_future_kind,1,ground_front\n";

// The intervals kEvents means, up to t_end = 1, in the documented order.
const std::vector<ContactInterval> kExpected = {
    {1, "ground_rear", "stick", 0.0, 0.2},    {1, "ground_rear", "slip", 0.2, 0.5},
    {1, "ground_front", "stick", 0.8, 1.0},   {2, "ground_front", "contact", 0.0, 0.7},
    {2, "obstacle_1", "impact", 0.1, 0.1},    {2, "obstacle_1", "contact", 0.1, 0.4},
    {3, "ground_front", "contact", 0.3, 0.6}, {3, "ground_front", "slip", 0.6, 1.0},
};

void expect_png(const std::string& path, int w, int h) {
  PngHeader png;
  std::string error;
  ASSERT_TRUE(read_png_header(path, png, error)) << error;
  EXPECT_EQ(png.width, w) << path;
  EXPECT_EQ(png.height, h) << path;
  EXPECT_GT(fs::file_size(path), 2000u) << path << " looks empty";
}

void expect_svg(const std::string& path) {
  const std::string s = read(path);
  EXPECT_NE(s.find("<svg"), std::string::npos) << path;
  EXPECT_NE(s.find("</svg>"), std::string::npos) << path << " is not complete";
}

void expect_no_part_files(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".part-"), std::string::npos) << e.path();
  }
}

#define SKIP_WITHOUT_GNUPLOT()                    \
  do {                                            \
    if (!gnuplot_available()) {                   \
      GTEST_SKIP() << "gnuplot is not installed"; \
    }                                             \
  } while (false)

}  // namespace

TEST(PlotData, ReadsTrajectoryByColumnName) {
  TempDir dir("snakesim_plot_read_");
  write_trajectory(dir / "trajectory.csv");
  CgSeries cg;
  std::string error;
  ASSERT_TRUE(read_cg_series(dir / "trajectory.csv", cg, error)) << error;
  EXPECT_EQ(cg.n_links, kLinks);
  ASSERT_EQ(cg.t.size(), static_cast<std::size_t>(kRows));
  EXPECT_DOUBLE_EQ(cg.t[50], 0.5);
  EXPECT_DOUBLE_EQ(cg.x_cg[50], 0.25);
  EXPECT_NEAR(cg.y_cg[25], 0.1, 1e-12);

  // Columns in another order, extra columns, CRLF line ends: found by name all the same.
  write(dir / "other.csv", "extra,y_cg,t,x_cg\r\n7,0.5,0,1\r\n8,0.25,1.5,2\r\n");
  ASSERT_TRUE(read_cg_series(dir / "other.csv", cg, error)) << error;
  EXPECT_EQ(cg.n_links, 0);
  ASSERT_EQ(cg.t.size(), 2u);
  EXPECT_EQ(cg.t[1], 1.5);
  EXPECT_EQ(cg.x_cg[1], 2.0);
  EXPECT_EQ(cg.y_cg[1], 0.25);
}

TEST(PlotData, BadInputsNameTheFile) {
  TempDir dir("snakesim_plot_bad_");
  CgSeries cg;
  std::vector<ContactEvent> events;
  std::string error;
  const std::string missing = dir / "nothing_here.csv";
  EXPECT_FALSE(read_cg_series(missing, cg, error));
  EXPECT_NE(error.find(missing), std::string::npos) << error;
  EXPECT_FALSE(read_events(missing, events, error));
  EXPECT_NE(error.find(missing), std::string::npos) << error;

  write(dir / "nocol.csv", "t,x_cg\n0,1\n");
  EXPECT_FALSE(read_cg_series(dir / "nocol.csv", cg, error));
  EXPECT_NE(error.find("'y_cg'"), std::string::npos) << error;

  write(dir / "short.csv", "t,x_cg,y_cg\n0,1,2\n0.1,1\n");
  EXPECT_FALSE(read_cg_series(dir / "short.csv", cg, error));
  EXPECT_NE(error.find(dir / "short.csv:3"), std::string::npos) << error;

  write(dir / "word.csv", "t,x_cg,y_cg\n0,1,abc\n");
  EXPECT_FALSE(read_cg_series(dir / "word.csv", cg, error));
  EXPECT_NE(error.find("word.csv:2"), std::string::npos) << error;

  write(dir / "empty.csv", "");
  EXPECT_FALSE(read_cg_series(dir / "empty.csv", cg, error));
  write(dir / "header_only.csv", "t,x_cg,y_cg\n");
  EXPECT_FALSE(read_cg_series(dir / "header_only.csv", cg, error));
  EXPECT_NE(error.find("no data rows"), std::string::npos) << error;

  write(dir / "badtarget.csv", "t,kind,link,target\n0,contact_close,1,wall\n");
  EXPECT_FALSE(read_events(dir / "badtarget.csv", events, error));
  EXPECT_NE(error.find("badtarget.csv:2"), std::string::npos) << error;
  write(dir / "badlink.csv", "t,kind,link,target\n0,contact_close,0,ground_rear\n");
  EXPECT_FALSE(read_events(dir / "badlink.csv", events, error));
  EXPECT_NE(error.find("'link'"), std::string::npos) << error;
}

TEST(PlotData, ObstacleNumbers) {
  EXPECT_EQ(obstacle_number("ground_front"), 0);
  EXPECT_EQ(obstacle_number("ground_rear"), 0);
  EXPECT_EQ(obstacle_number("obstacle_1"), 1);
  EXPECT_EQ(obstacle_number("obstacle_10"), 10);
  EXPECT_EQ(obstacle_number("obstacle_0"), -1);
  EXPECT_EQ(obstacle_number("obstacle_"), -1);
  EXPECT_EQ(obstacle_number("obstacle_2x"), -1);
  EXPECT_EQ(obstacle_number("ground"), -1);
}

TEST(PlotData, ContactIntervalsFromKnownEvents) {
  TempDir dir("snakesim_plot_intervals_");
  write(dir / "events.csv", kEvents);
  std::vector<ContactEvent> events;
  std::string error;
  ASSERT_TRUE(read_events(dir / "events.csv", events, error)) << error;
  EXPECT_EQ(events.size(), 11u);  // the unknown kind is skipped
  const auto got = contact_intervals(events, 1.0);
  ASSERT_EQ(got.size(), kExpected.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    SCOPED_TRACE("interval " + std::to_string(k));
    EXPECT_EQ(got[k].link, kExpected[k].link);
    EXPECT_EQ(got[k].target, kExpected[k].target);
    EXPECT_EQ(got[k].state, kExpected[k].state);
    EXPECT_DOUBLE_EQ(got[k].t_begin, kExpected[k].t_begin);
    EXPECT_DOUBLE_EQ(got[k].t_end, kExpected[k].t_end);
  }
}

TEST(PlotData, ContactIntervalEdgeCases) {
  // Repeated close and stick events change nothing; a close at the final time gives no bar.
  std::vector<ContactEvent> ev = {{0.0, "contact_close", 1, "ground_front"},
                                  {0.1, "contact_close", 1, "ground_front"},
                                  {0.2, "stick", 1, "ground_front"},
                                  {0.3, "stick", 1, "ground_front"},
                                  {1.0, "contact_close", 2, "ground_front"}};
  auto got = contact_intervals(ev, 1.0);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].state, "contact");
  EXPECT_DOUBLE_EQ(got[0].t_begin, 0.0);
  EXPECT_DOUBLE_EQ(got[0].t_end, 0.2);
  EXPECT_EQ(got[1].state, "stick");
  EXPECT_DOUBLE_EQ(got[1].t_end, 1.0);
  // t_end before the last event: closed contacts run to the last event.
  got = contact_intervals(
      {{0.0, "contact_close", 1, "obstacle_2"}, {2.0, "impact", 1, "obstacle_2"}}, 1.0);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_DOUBLE_EQ(got[0].t_end, 2.0);
  EXPECT_TRUE(contact_intervals({}, 1.0).empty());
}

TEST(PlotData, FormatNumberRoundTrips) {
  EXPECT_EQ(format_number(0.01), "0.01");
  EXPECT_EQ(format_number(-2.5), "-2.5");
  EXPECT_EQ(format_number(std::nan("")), "nan");
  const double v = 0.1 + 0.2;
  EXPECT_EQ(std::stod(format_number(v)), v);
}

TEST(PlotGnuplot, MessagesWhenMissingOrFailing) {
  std::string error;
  EXPECT_FALSE(run_gnuplot_program("/nonexistent/gnuplot", "print 1\n", error));
  EXPECT_NE(error.find("gnuplot is not installed"), std::string::npos) << error;
  EXPECT_FALSE(run_gnuplot_program("no-such-gnuplot-program", "print 1\n", error));
  EXPECT_NE(error.find("gnuplot is not installed"), std::string::npos) << error;

  SKIP_WITHOUT_GNUPLOT();
  EXPECT_TRUE(run_gnuplot("x = 1\n", error)) << error;
  EXPECT_FALSE(run_gnuplot("plot undefined_function_xyz(x)\n", error));
  EXPECT_NE(error.find("exit status 1"), std::string::npos) << error;
  EXPECT_NE(error.find("undefined function"), std::string::npos) << error;
  // A long script, and one that fails early while we still write: no hang, no SIGPIPE.
  std::string long_script;
  for (int i = 0; i < 6000; ++i)
    long_script += "x" + std::to_string(i) + " = " + std::to_string(i) + "\n";
  EXPECT_TRUE(run_gnuplot(long_script, error)) << error;
  EXPECT_FALSE(run_gnuplot("exit status 3\n" + long_script, error));
  EXPECT_NE(error.find("exit status 3"), std::string::npos) << error;
}

TEST(PlotGnuplot, Quoting) {
  EXPECT_EQ(gnuplot_quote("a'b"), "'a''b'");
  EXPECT_EQ(gnuplot_quote("x\ny"), "'x y'");
  EXPECT_EQ(gnuplot_quote("$a @b \\n"), "'$a @b \\n'");
  std::string error;
  EXPECT_TRUE(gnuplot_path_ok("/tmp/it's here.png", error));
  EXPECT_FALSE(gnuplot_path_ok("/tmp/a\nb.png", error));
  EXPECT_FALSE(gnuplot_path_ok("", error));
}

TEST(PlotFigures, CgFigureLikeFig7) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir("snakesim_plot_cg_");
  write_trajectory(dir / "trajectory.csv");
  const std::string out = dir / "figs";  // created by plot_cg
  std::string error;
  ASSERT_TRUE(plot_cg(dir / "trajectory.csv", out, "fig7", "Fig. 7 test", error)) << error;
  expect_png(out + "/fig7.png", 1280, 720);
  expect_svg(out + "/fig7.svg");
  const auto rows = lines(out + "/fig7.csv");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kRows + 1));
  EXPECT_EQ(rows[0], "t,x_cg,y_cg");
  EXPECT_EQ(rows[51].substr(0, 9), "0.5,0.25,");
  expect_no_part_files(out);
}

TEST(PlotFigures, CgPathsWithObstacles) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir("snakesim_plot_paths_");
  write_trajectory(dir / "a.csv");
  write_trajectory(dir / "b.csv", 0.3);
  std::string error;
  ASSERT_TRUE(plot_cg_paths(
      {{"with obstacles", dir / "a.csv"}, {"open ground, \"b\"", dir / "b.csv"}}, dir.str(),
      "paths", error, {{0.2, 0.25, 0.05, {}}, {0.4, -0.15, 0.1, {}}}, "CG paths"))
      << error;
  expect_png(dir / "paths.png", 1280, 720);
  expect_svg(dir / "paths.svg");
  const auto rows = lines(dir / "paths.csv");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(2 * kRows + 1));
  EXPECT_EQ(rows[0], "run,label,t,x_cg,y_cg");
  EXPECT_EQ(rows[1].substr(0, 21), "1,with obstacles,0,0,");
  EXPECT_EQ(rows[kRows + 1].substr(0, 23), "2,\"open ground, \"\"b\"\"\",");
  expect_no_part_files(dir.str());

  EXPECT_FALSE(plot_cg_paths({{"x", dir / "missing.csv"}}, dir.str(), "p2", error));
  EXPECT_NE(error.find(dir / "missing.csv"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "p2.png"));
}

// Terrain in the top view (issue 20): a heightfield as a height-coloured image under the paths
// and box tops as filled polygons, with a colour bar 'terrain height [m]' whose range spans
// every height (grid 1.5..3.0 m, a box top at 3.5 m: tics 1.5 to 3.5, which no axis has here).
TEST(PlotFigures, CgPathsDrawTerrainHeights) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir("snakesim_plot_terrain_");
  write_trajectory(dir / "a.csv");
  PlotTerrain grid;
  grid.x0 = -0.2, grid.y0 = -0.3, grid.cell = 0.1;
  grid.rows = 7, grid.cols = 9;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c)
      grid.heights.push_back(1.5 + 1.5 * (r * grid.cols + c) / 62.0);
  PlotTerrain box;
  box.polygons = {{{0.3, 0.1}, {0.5, 0.1}, {0.5, 0.2}}};
  box.polygon_heights = {3.5};
  std::string error;
  ASSERT_TRUE(
      plot_cg_paths({{"rubble", dir / "a.csv"}}, dir.str(), "t", error, {}, "terrain", {grid, box}))
      << error;
  ASSERT_TRUE(plot_cg_paths({{"flat", dir / "a.csv"}}, dir.str(), "flat", error)) << error;
  expect_png(dir / "t.png", 1280, 720);
  const std::string svg = read(dir / "t.svg"), flat = read(dir / "flat.svg");
  expect_svg(dir / "t.svg");
  EXPECT_NE(svg.find("terrain height [m]"), std::string::npos);   // the colour bar
  EXPECT_NE(svg.find("<image"), std::string::npos);               // the heightfield image
  EXPECT_NE(svg.find("1.5<"), std::string::npos);                 // colour range: lowest height
  EXPECT_NE(svg.find("3.5<"), std::string::npos);                 // ... to the box top
  EXPECT_EQ(flat.find("terrain height [m]"), std::string::npos);  // no terrain, no colour bar
  EXPECT_EQ(flat.find("<image"), std::string::npos);
  EXPECT_EQ(flat.find("3.5<"), std::string::npos);

  // plot_run's CG path figure (snakesim plot DIR: the scene's terrain) draws them too.
  write(dir / "trajectory.csv", read(dir / "a.csv"));
  write(dir / "events.csv", kEvents);
  RunPlotOptions options;
  options.terrain = {grid, box};
  ASSERT_TRUE(plot_run(dir.str(), dir / "plots", options, error)) << error;
  const std::string path_svg = read(dir / "plots/cg_path.svg");
  EXPECT_NE(path_svg.find("terrain height [m]"), std::string::npos);
  EXPECT_NE(path_svg.find("<image"), std::string::npos);
  EXPECT_NE(path_svg.find("3.5<"), std::string::npos);
}

TEST(PlotFigures, ContactTimelineIntervals) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir("snakesim_plot_timeline_");
  write(dir / "events.csv", kEvents);
  std::string error;
  ASSERT_TRUE(
      plot_contact_timeline(dir / "events.csv", kLinks, 2, 1.0, dir.str(), "contacts", error))
      << error;
  expect_png(dir / "contacts.png", 1280, 720);
  expect_svg(dir / "contacts.svg");
  const auto rows = lines(dir / "contacts.csv");
  ASSERT_EQ(rows.size(), kExpected.size() + 1);
  EXPECT_EQ(rows[0], "link,target,state,t_begin,t_end");
  for (std::size_t k = 0; k < kExpected.size(); ++k) {
    const auto& e = kExpected[k];
    EXPECT_EQ(rows[k + 1], std::to_string(e.link) + "," + e.target + "," + e.state + "," +
                               format_number(e.t_begin) + "," + format_number(e.t_end));
  }
  // A link or obstacle the scene does not have is an error naming the file.
  EXPECT_FALSE(plot_contact_timeline(dir / "events.csv", 2, 2, 1.0, dir.str(), "c2", error));
  EXPECT_NE(error.find("link 3"), std::string::npos) << error;
  EXPECT_FALSE(plot_contact_timeline(dir / "events.csv", 3, 0, 1.0, dir.str(), "c2", error));
  EXPECT_NE(error.find("obstacle_1"), std::string::npos) << error;
  EXPECT_FALSE(plot_contact_timeline(dir / "none.csv", 3, 0, 1.0, dir.str(), "c2", error));
  EXPECT_NE(error.find(dir / "none.csv"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "c2.png"));
  // No events at all (no ground, no obstacles) still makes an (empty) timeline.
  write(dir / "noevents.csv", "t,kind,link,target\n");
  ASSERT_TRUE(plot_contact_timeline(dir / "noevents.csv", 11, 0, 20.0, dir.str(), "empty", error))
      << error;
  expect_png(dir / "empty.png", 1280, 720);
}

TEST(PlotFigures, ComposeSnapshotsLikeFig6) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir("snakesim_plot_compose_");
  std::vector<Snapshot> shots;
  for (int k = 0; k < 4; ++k) {
    const std::string png = dir / ("snap" + std::to_string(k) + ".png");
    std::string error;
    ASSERT_TRUE(run_gnuplot("set terminal pngcairo size 320,180\nset output " + gnuplot_quote(png) +
                                "\nplot sin(x + " + std::to_string(k) + ") notitle\nset output\n",
                            error))
        << error;
    shots.push_back({png, "t = " + std::to_string(5 * (k + 1)) + ".0 s"});
  }
  std::string error;
  ASSERT_TRUE(compose_snapshots(shots, dir / "fig6.png", dir / "fig6.pdf", error)) << error;
  // 2x2 cells of 320x180 with a 44 px label band under each image and 8 px gaps.
  expect_png(dir / "fig6.png", 2 * 320 + 3 * 8, 2 * (180 + 44) + 3 * 8);
  EXPECT_EQ(read(dir / "fig6.pdf").substr(0, 5), "%PDF-");
  ASSERT_TRUE(compose_snapshots(shots, dir / "sub/fig6b.png", dir / "sub/fig6b.svg", error))
      << error;
  expect_svg(dir / "sub/fig6b.svg");
  expect_no_part_files(dir.str());

  // A missing snapshot, a bad vector extension, a corrupt PNG: errors, no outputs.
  auto bad = shots;
  bad[2].png_path = dir / "gone.png";
  EXPECT_FALSE(compose_snapshots(bad, dir / "x.png", dir / "x.pdf", error));
  EXPECT_NE(error.find(dir / "gone.png"), std::string::npos) << error;
  EXPECT_FALSE(compose_snapshots(shots, dir / "x.png", dir / "x.eps", error));
  std::string corrupt = read(shots[0].png_path).substr(0, 40);
  write(dir / "corrupt.png", corrupt);
  bad[2].png_path = dir / "corrupt.png";
  EXPECT_FALSE(compose_snapshots(bad, dir / "x.png", dir / "x.pdf", error));
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  EXPECT_FALSE(fs::exists(dir / "x.pdf"));
  expect_no_part_files(dir.str());
}

TEST(PlotFigures, PlotRunFolder) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir("snakesim_plot_run_");
  write_trajectory(dir / "trajectory.csv");
  write(dir / "events.csv", kEvents);
  std::string error;
  RunPlotOptions options;
  options.obstacles = {{0.3, 0.2, 0.05, {}}};
  std::vector<std::string> written;
  ASSERT_TRUE(plot_run(dir.str(), dir / "plots", options, error, &written)) << error;
  EXPECT_EQ(written.size(), 12u);
  for (const auto& f : written) EXPECT_TRUE(fs::exists(f)) << f;
  expect_png(dir / "plots/cg.png", 1280, 720);
  expect_png(dir / "plots/contacts.png", 1280, 720);
  // The timeline runs to the trajectory's last time (1.0 s).
  const auto rows = lines(dir / "plots/contacts.csv");
  ASSERT_EQ(rows.size(), kExpected.size() + 1);
  EXPECT_EQ(rows.back(), "3,ground_front,slip,0.6,1");

  ASSERT_TRUE(plot_run(dir.str(), dir / "plots2", 0, -1, error)) << error;
  fs::remove(dir / "events.csv");
  EXPECT_FALSE(plot_run(dir.str(), dir / "plots3", 0, -1, error));
  EXPECT_NE(error.find("events.csv"), std::string::npos) << error;
}

TEST(PlotFigures, QuotesInPaths) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir("snakesim_plot_quote_");
  const std::string odd = dir / "it's a $dir @x";
  fs::create_directories(odd);
  write_trajectory(odd + "/trajectory.csv");
  std::string error;
  ASSERT_TRUE(plot_cg(odd + "/trajectory.csv", odd, "fig7", "it's", error)) << error;
  expect_png(odd + "/fig7.png", 1280, 720);
  EXPECT_FALSE(plot_cg(odd + "/trajectory.csv", dir / "new\nline", "fig7", "", error));
}
