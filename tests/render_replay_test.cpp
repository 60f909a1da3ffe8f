// The browser replay (render/replay.hpp): the page's encoding, its size for a long run, that it
// fetches nothing, and a real browser (Debian's chromium, headless, WebGL through SwiftShader)
// drawing the snake where the trajectory puts it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "figures/plot_data.hpp"
#include "render/png.hpp"
#include "render/render_scene.hpp"
#include "render/replay.hpp"
#include "test_temp_dir.hpp"

namespace fs = std::filesystem;
using snake::test::TempDir;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A run folder of the paper's scene with a made-up motion: `rows` samples at 100 Hz of the
// straight snake sliding along x, and `contacts` ground contacts per sample.
void fake_run(const TempDir& d, int rows, int contacts) {
  fs::copy_file(std::string(SNAKESIM_ASSETS) + "/scenes/paper.json", d.path / "scene.json");
  const int n = 11;
  std::ofstream tr(d.path / "trajectory.csv");
  tr << "t,x_cg,y_cg,z_cg";
  for (int i = 1; i <= n; ++i)
    for (const char* c : {"x_", "y_", "z_", "e0_", "e1_", "e2_", "e3_"}) tr << "," << c << i;
  tr << "\n";
  const double s = std::sqrt(0.5);  // the link axis e_z^B along e_x^I: a 90 deg turn about y
  for (int k = 0; k < rows; ++k) {
    const double t = 0.01 * k, x = 0.05 * t;
    tr << t << "," << x << ",0,0.0795";
    for (int i = 0; i < n; ++i)
      tr << "," << x + 0.269 * (i - 5) << ",0,0.0795," << s << ",0," << s << ",0";
    tr << "\n";
  }
  std::ofstream ct(d.path / "contacts.csv");
  ct << "t,link,target,x,y,z,nx,ny,nz,fn,ft_x,ft_y,ft_z,gap,mode\n";
  for (int k = 0; k < rows; ++k)
    for (int c = 0; c < contacts; ++c)
      ct << 0.01 * k << "," << 1 + c / 2 << ",ground_front," << 0.1 * c << ",0.01,0,0,0,1,"
         << 30.0 + c << ",1.5,-0.25,0,-1e-05,slip\n";
}

}  // namespace

TEST(Replay, Base64IsRfc4648) {
  const char* in[] = {"", "f", "fo", "foo", "foob", "fooba", "foobar"};
  const char* out[] = {"", "Zg==", "Zm8=", "Zm9v", "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"};
  for (int k = 0; k < 7; ++k)
    EXPECT_EQ(snake::render::base64(in[k], std::strlen(in[k])), out[k]) << in[k];
  const unsigned char high[] = {0xff, 0xfe, 0x00};
  EXPECT_EQ(snake::render::base64(high, 3), "//4A");
}

TEST(Replay, TwentySecondsAtHundredHertzWithContactsIsUnderFiveMegabytesAndFetchesNothing) {
  std::string why;
  if (!snake::render::three_js_present(why)) GTEST_SKIP() << why;
  TempDir d("replay_size_");
  fake_run(d, 2001, 22);
  snake::render::ReplayResult r;
  std::string err;
  ASSERT_TRUE(snake::render::write_replay(d.path.string(), r, err)) << err;
  EXPECT_EQ(r.samples, 2001);
  EXPECT_EQ(r.contacts, 2001L * 22);
  EXPECT_LT(r.bytes, 5u * 1000u * 1000u);
  const std::string page = slurp(d.path / "replay.html");
  EXPECT_EQ(page.size(), r.bytes);
  // The markup outside the scripts: every src and href is data: or within the page, and no
  // <link> or <script src> pulls anything in.
  std::string markup;  // (not std::regex over the page: libstdc++'s recursion overflows the stack)
  for (std::size_t at = 0;;) {
    const std::size_t open = page.find("<script", at);
    const std::size_t body = open == std::string::npos ? open : page.find('>', open);
    const std::size_t close = body == std::string::npos ? body : page.find("</script>", body);
    if (close == std::string::npos) {
      markup += page.substr(at);
      break;
    }
    markup += page.substr(at, body + 1 - at);
    at = close;
  }
  EXPECT_LT(markup.size(), 20000u);  // the scripts were all cut out
  std::smatch m;
  std::string rest = markup;
  int refs = 0;
  while (std::regex_search(rest, m, std::regex("(src|href)\\s*=\\s*[\"']?([^\"' >]*)"))) {
    const std::string v = m[2];
    EXPECT_TRUE(v.rfind("data:", 0) == 0 || v.rfind("#", 0) == 0) << m[0];
    ++refs;
    rest = m.suffix();
  }
  EXPECT_EQ(refs, 0) << "the page has no src or href at all";
  EXPECT_EQ(markup.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("@@"), std::string::npos) << "a template marker was left";
}

TEST(Replay, MissingFilesNameTheFile) {
  TempDir d("replay_bad_");
  snake::render::ReplayResult r;
  std::string err;
  EXPECT_FALSE(snake::render::write_replay(d.path.string(), r, err));
  EXPECT_NE(err.find("scene.json"), std::string::npos) << err;
  EXPECT_FALSE(r.write_failed);
  fs::copy_file(std::string(SNAKESIM_ASSETS) + "/scenes/paper.json", d.path / "scene.json");
  EXPECT_FALSE(snake::render::write_replay(d.path.string(), r, err));
  EXPECT_NE(err.find("trajectory.csv"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d.path / "replay.html"));
  EXPECT_FALSE(snake::render::write_replay(d.path.string(), r, err, "/nonexistent/three"));
  EXPECT_NE(err.find("libjs-three"), std::string::npos) << err;
}

// `snakesim run --view`, the page copied alone into an empty folder, chromium's screenshot at
// #t=1: the projected centres of the orange links land on orange pixels, and the console has
// the page's ready line and no error.
TEST(Replay, ChromiumDrawsTheSnakeWhereTheTrajectoryPutsIt) {
  if (std::system("command -v chromium > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "chromium is not installed (tools/install_deps.sh installs it): the browser "
                    "test of the replay did not run";
  TempDir d("replay_browser_");
  const fs::path run = d.path / "run", alone = d.path / "alone";
  const std::string cmd = std::string(SNAKESIM_EXE) + " run " + SNAKESIM_ASSETS +
                          "/scenes/paper.json --duration 1.2 --outputs all --view --quiet --out " +
                          run.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  fs::create_directories(alone);
  fs::copy_file(run / "replay.html", alone / "replay.html");
  const fs::path shot = d.path / "shot.png", log = d.path / "console.txt";
  const std::string browse =
      "timeout 180 chromium --headless --no-sandbox --use-gl=swiftshader "
      "--enable-unsafe-swiftshader --hide-scrollbars --window-size=1280,720 "
      "--virtual-time-budget=8000 --enable-logging=stderr --user-data-dir=" +
      (d.path / "profile").string() + " --screenshot=" + shot.string() + " 'file://" +
      (alone / "replay.html").string() + "#t=1' > " + log.string() + " 2>&1";
  ASSERT_EQ(std::system(browse.c_str()), 0) << browse << "\n" << slurp(log);
  const std::string console = slurp(log);
  EXPECT_NE(console.find("snakesim replay ready"), std::string::npos) << console;
  EXPECT_NE(console.find("t = 1.000 s"), std::string::npos) << "#t=1 not honoured\n" << console;
  std::istringstream lines(console);
  // Every console line is the page's ready line or SwiftShader's note on the screenshot's
  // ReadPixels; anything else (an uncaught exception, a three.js warning) fails.
  for (std::string line; std::getline(lines, line);) {
    if (line.find("CONSOLE") == std::string::npos && line.find("Uncaught") == std::string::npos)
      continue;
    EXPECT_TRUE(line.find("snakesim replay ready") != std::string::npos ||
                line.find("GL Driver Message (OpenGL, Performance") != std::string::npos)
        << line;
  }

  int w = 0, h = 0;
  std::vector<std::uint8_t> rgb;
  std::string err;
  ASSERT_TRUE(snake::render::read_png(shot.string(), w, h, rgb, err)) << err;
  ASSERT_EQ(w, 1280);
  ASSERT_EQ(h, 720);
  auto orange = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= w || y >= h) return false;
    const std::uint8_t* p = &rgb[3 * (std::size_t(y) * std::size_t(w) + std::size_t(x))];
    return p[0] > 90 && p[0] > 1.4 * p[1] && p[1] > 1.5 * p[2];
  };
  // The sample at t = 1 from the run's trajectory and the frames' follow camera at its CG.
  snake::io::CsvTable tab;
  ASSERT_TRUE(snake::io::read_csv_table((run / "trajectory.csv").string(), tab, err)) << err;
  std::size_t row = 0;
  double t = 0.0;
  for (std::size_t r = 0; r < tab.rows.size(); ++r)
    if (snake::io::csv_number(tab.rows[r], tab.column("t"), t) && t <= 1.0 + 1e-9) row = r;
  auto num = [&](const std::string& c) {
    double v = 0.0;
    EXPECT_TRUE(snake::io::csv_number(tab.rows[row], tab.column(c), v)) << c;
    return v;
  };
  snake::render::RenderOptions ro;
  const auto cam =
      snake::render::make_camera(ro, Eigen::Vector3d(num("x_cg"), num("y_cg"), num("z_cg")));
  int hits = 0, tried = 0;
  for (int i = 1; i <= 9; i += 2) {  // links 1, 3, .., 9: orange (link 11 is the red head)
    double px = 0, py = 0;
    const Eigen::Vector3d r_G(num("x_" + std::to_string(i)), num("y_" + std::to_string(i)),
                              num("z_" + std::to_string(i)));
    ASSERT_TRUE(snake::render::project_to_pixel(cam, w, h, r_G, px, py));
    ++tried;
    const int x = int(px), y = int(py);
    bool hit = false;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) hit = hit || orange(x + dx, y + dy);
    hits += hit;
    EXPECT_TRUE(hit) << "link " << i << " projects to (" << x << ", " << y << ")";
  }
  EXPECT_EQ(hits, tried);
  // and the picture is not orange everywhere: the corners are sky or ground
  EXPECT_FALSE(orange(20, 200));
  EXPECT_FALSE(orange(w - 20, 200));
  EXPECT_FALSE(orange(20, h - 60));
  std::error_code ec;  // keep the screenshot for a look (build/replay_test_shot.png)
  fs::copy_file(shot, fs::path(SNAKESIM_EXE).parent_path() / "replay_test_shot.png",
                fs::copy_options::overwrite_existing, ec);
}
