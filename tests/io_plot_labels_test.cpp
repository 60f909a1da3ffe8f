// The figures' words and numbers (issue 28): labelled axes, legends and panel names, interval
// means of the propulsion, the energy's second panel, the sweep plot's metric and axis names.
// Checked in the files: the CSV beside each figure and the text of its SVG.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "figures/plot.hpp"
#include "figures/plot_data.hpp"
#include "figures/sweep_plot.hpp"
#include "test_temp_dir.hpp"

namespace fs = std::filesystem;
using snake::test::TempDir;

namespace {

bool have_gnuplot() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(PlotLabels, JointAnglesNameTheTimeAxisThePanelsAndTheReferences) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  TempDir d("plot_joints_");
  std::ofstream j(d.path / "joints.csv");
  j << "t";
  for (int k = 1; k <= 2; ++k)
    j << ",alpha_h_" << k << ",alpha_v_" << k << ",alpha_h_ref_" << k << ",alpha_v_ref_" << k
      << ",tau_h_" << k << ",tau_v_" << k;
  j << "\n";
  for (int r = 0; r <= 100; ++r) {
    const double t = 0.01 * r;
    j << t;
    for (int k = 1; k <= 2; ++k)
      j << "," << std::sin(t + k) << ",0," << std::sin(t + k) << ",0,1,0";
    j << "\n";
  }
  j.close();
  std::string err;
  ASSERT_TRUE(snake::io::plot_joint_angles((d.path / "joints.csv").string(), d.path.string(),
                                           "joint_angles", "Joint angles: my run", err))
      << err;
  const std::string svg = slurp(d.path / "joint_angles.svg");
  for (const char* s : {"t [s]", "joint 1 [deg]", "joint 2 [deg]", "alpha_h reference",
                        "alpha_v reference", "Joint angles: my run"})
    EXPECT_NE(svg.find(s), std::string::npos) << s;
  EXPECT_TRUE(fs::exists(d.path / "joint_angles.png"));
}

TEST(PlotLabels, PropulsionIsIntervalMeansOnePanelPerObstacle) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  TempDir d("plot_prop_");
  std::ofstream c(d.path / "contacts.csv");
  c << "t,link,target,x,y,z,nx,ny,nz,fn,ft_x,ft_y,ft_z,gap,mode\n";
  // obstacle 1: 10 N along +x at every sample of [0, 0.2); obstacle 3: a spike of 100 N at
  // one sample of the second interval; ground rows do not count.
  for (int r = 0; r < 20; ++r) {
    const double t = 0.01 * r;
    c << t << ",1,obstacle_1,0,0,0,1,0,0,10,0,0,0,0,stick\n";
    c << t << ",2,ground_front,0,0,0,0,0,1,50,5,0,0,0,slip\n";
    if (r == 15) c << t << ",3,obstacle_3,0,0,0,1,0,0,100,0,0,0,0,stick\n";
  }
  c.close();
  std::string err;
  ASSERT_TRUE(snake::io::plot_propulsion((d.path / "contacts.csv").string(), 1.0, 0.0,
                                         d.path.string(), "propulsion", "Propulsion: my run", err))
      << err;
  snake::io::CsvTable tab;
  ASSERT_TRUE(snake::io::read_csv_table((d.path / "propulsion.csv").string(), tab, err)) << err;
  ASSERT_EQ(tab.header, (std::vector<std::string>{"t", "obstacle_1", "obstacle_3"}));
  ASSERT_EQ(tab.rows.size(), 2u);  // two 0.1 s intervals
  double v = 0.0;
  ASSERT_TRUE(snake::io::csv_number(tab.rows[0], 0, v));
  EXPECT_NEAR(v, 0.05, 1e-12);  // the interval's centre
  ASSERT_TRUE(snake::io::csv_number(tab.rows[1], 1, v));
  EXPECT_NEAR(v, 10.0, 1e-12);
  ASSERT_TRUE(snake::io::csv_number(tab.rows[1], 2, v));
  EXPECT_NEAR(v, 10.0, 1e-12);  // 100 N at one of ten samples
  ASSERT_TRUE(snake::io::csv_number(tab.rows[0], 2, v));
  EXPECT_EQ(v, 0.0);
  const std::string svg = slurp(d.path / "propulsion.svg");
  for (const char* s : {"obstacle 1", "obstacle 3", "t [s]", "over 0.1 s intervals",
                        "Propulsion: my run", "rgb( 31, 119, 180)", "rgb(255, 127,  14)"})
    EXPECT_NE(svg.find(s), std::string::npos) << s;
}

TEST(PlotLabels, EnergyHasAPanelAfterTheStartTransientAndWordedLegend) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  TempDir d("plot_energy_");
  std::ofstream e(d.path / "energy.csv");
  e << "t,kinetic,potential,actuator_work,actuator_energy,friction_loss,impact_loss,"
       "balance_error\n";
  for (int r = 0; r <= 300; ++r) {
    const double t = 0.01 * r;
    e << t << "," << (t < 0.2 ? 500.0 : 1.0) << ",0," << t << "," << 2 * t << "," << t << ",0,0\n";
  }
  e.close();
  std::string err;
  ASSERT_TRUE(snake::io::plot_energy((d.path / "energy.csv").string(), d.path.string(), "energy",
                                     "Energy: my run", err))
      << err;
  const std::string svg = slurp(d.path / "energy.svg");
  for (const char* s :
       {"whole run", "from t = 1 s", "lost to friction", "balance error (ideally 0)",
        "kinetic + potential, change since t = 0", "Energy: my run"})
    EXPECT_NE(svg.find(s), std::string::npos) << s;
}

// A sweep folder by hand: results.csv with two amplitudes, two repeats each, and sweep.json
// naming its scene.
TEST(PlotLabels, SweepPlotTakesAnyResultsColumnAndProgressAlongADirection) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  TempDir d("plot_sweep_");
  d.write("scene.json", R"({"snake": {"start": {"position": [1.0, 2.0]}}})");
  d.write("sweep.json", "{\"scene\": \"" + (d.path / "scene.json").string() +
                            "\", \"set\": {}, \"axes\": {\"gait.amplitude_deg\": [20, 30]}}");
  d.write("results.csv",
          "case,repeat,gait.amplitude_deg,status,stop_reason,x_cg_end,y_cg_end,distance,"
          "mean_speed,cost_of_transport,max_penetration,unconverged_steps,steps,message\n"
          "0,0,20,ok,completed,2,3,1,0.1,5,0,0,10,\n"
          "0,1,20,ok,completed,2,5,1,0.3,5,0,0,10,\n"
          "1,0,30,ok,completed,3,2,2,0.5,5,0,0,10,\n"
          "1,1,30,failed,nan,nan,nan,nan,nan,nan,nan,0,10,\"a, message\"\n");
  std::string err;
  snake::io::SweepPlotOptions o;
  o.metric = "mean_speed";
  ASSERT_TRUE(snake::io::plot_sweep(d.path.string(), d.path.string(), "speed", o, err)) << err;
  snake::io::CsvTable tab;
  ASSERT_TRUE(snake::io::read_csv_table((d.path / "speed.csv").string(), tab, err)) << err;
  ASSERT_EQ(tab.rows.size(), 2u);
  double v = 0.0;
  ASSERT_TRUE(snake::io::csv_number(tab.rows[0], tab.column("mean_speed_mean"), v));
  EXPECT_NEAR(v, 0.2, 1e-12);
  ASSERT_TRUE(snake::io::csv_number(tab.rows[1], tab.column("repeats"), v));
  EXPECT_EQ(v, 1.0);  // the failed run does not count
  std::string svg = slurp(d.path / "speed.svg");
  EXPECT_NE(svg.find("gait amplitude A_h [deg]"), std::string::npos);
  EXPECT_NE(svg.find("mean speed [m/s]"), std::string::npos);
  EXPECT_NE(svg.find("(scene scene.json)"), std::string::npos) << "the title names the scene";

  o.metric = "progress_along:90";  // along +y from the scene's start (1, 2)
  ASSERT_TRUE(snake::io::plot_sweep(d.path.string(), d.path.string(), "up", o, err)) << err;
  ASSERT_TRUE(snake::io::read_csv_table((d.path / "up.csv").string(), tab, err)) << err;
  ASSERT_TRUE(snake::io::csv_number(tab.rows[0], tab.column("progress_along:90_mean"), v));
  EXPECT_NEAR(v, 2.0, 1e-12);  // (3 - 2 + 5 - 2) / 2
  ASSERT_TRUE(snake::io::csv_number(tab.rows[1], tab.column("progress_along:90_mean"), v));
  EXPECT_NEAR(v, 0.0, 1e-12);

  o.metric = "no_such_column";
  EXPECT_FALSE(snake::io::plot_sweep(d.path.string(), d.path.string(), "bad", o, err));
  EXPECT_NE(err.find("no column no_such_column"), std::string::npos) << err;
  o.metric = "status";
  EXPECT_FALSE(snake::io::plot_sweep(d.path.string(), d.path.string(), "bad", o, err));
  EXPECT_NE(err.find("not numeric"), std::string::npos) << err;
}

// Fig. 6 with the snapshots' ground rectangles: axes in metres in the figure's font (2.8 % of
// the figure's width: 7 pt at a print width of 8.5 cm), not the renderer's pixel font.
TEST(PlotLabels, SnapshotsWithExtentsGetTickLabelsInMetres) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  TempDir d("plot_fig6_");
  std::vector<snake::io::Snapshot> shots;
  for (int k = 0; k < 4; ++k) {
    const std::string png = (d.path / ("s" + std::to_string(k) + ".png")).string();
    ASSERT_EQ(std::system(("gnuplot -e \"set terminal pngcairo size 400,120; set output '" + png +
                           "'; plot sin(x) notitle\"")
                              .c_str()),
              0);
    snake::io::Snapshot s{png, "t = " + std::to_string(k) + " s"};
    s.has_extent = true;
    s.extent[0] = -2.0, s.extent[1] = 8.0, s.extent[2] = -1.5, s.extent[3] = 1.5;
    shots.push_back(s);
  }
  std::string err;
  ASSERT_TRUE(snake::io::compose_snapshots(shots, (d.path / "fig6.png").string(),
                                           (d.path / "fig6.svg").string(), err))
      << err;
  const std::string svg = slurp(d.path / "fig6.svg");
  for (const char* s : {">x [m]<", "> 0<", ">-1<", ">t = 3 s<"})
    EXPECT_NE(svg.find(s), std::string::npos) << s;
  // one column; the font 2.8 % of its width (a 400 px image, 8 px gaps: 11.4, at least 12)
  EXPECT_NE(svg.find("font-size=\"12.00\""), std::string::npos);
  int w = 0, h = 0;
  std::ifstream png(d.path / "fig6.png", std::ios::binary);
  unsigned char hdr[24] = {};
  png.read(reinterpret_cast<char*>(hdr), 24);
  w = (hdr[16] << 24) | (hdr[17] << 16) | (hdr[18] << 8) | hdr[19];
  h = (hdr[20] << 24) | (hdr[21] << 16) | (hdr[22] << 8) | hdr[23];
  EXPECT_EQ(w, int(5.0 * 12) + 400 + 2 * 8);
  EXPECT_GT(h, 4 * 120);
}
