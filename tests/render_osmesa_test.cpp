// The OSMesa renderer, PNG files, the frame writer and the video encoder, checked on pixels.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <new>

#include "engine/kinematics.hpp"
#include "engine/state.hpp"
#include "render/frame_recorder.hpp"
#include "render/frame_writer.hpp"
#include "render/osmesa_renderer.hpp"
#include "render/png.hpp"
#include "render/render_scene.hpp"

namespace {

namespace fs = std::filesystem;
using namespace snake;
using namespace snake::render;

constexpr int W = 160, H = 120;

// The paper's snake lying straight along x with its CG at the origin, one cylinder beside it.
Model test_model() {
  Model m;
  Obstacle o;
  o.center = Eigen::Vector2d(0.9, 0.5);
  o.radius = 0.2;
  m.obstacles.push_back(o);
  return m;
}

State test_state(const Model& m, double height = 0.0) {
  StartParams s;
  s.height = height;
  return initial_state(m, s);
}

RenderOptions small(CameraPreset cam) {
  RenderOptions o;
  o.width = W;
  o.height = H;
  o.camera = cam;
  o.show_timestamp = false;
  return o;
}

struct Px {
  int r, g, b;
  double luma() const { return 0.299 * r + 0.587 * g + 0.114 * b; }
};
Px pixel(const std::vector<std::uint8_t>& rgb, int x, int y) {
  const std::size_t i = (std::size_t(y) * W + std::size_t(x)) * 3u;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}
Px pixel_at(const std::vector<std::uint8_t>& rgb, const Camera& cam, const Eigen::Vector3d& p) {
  double x = 0, y = 0;
  EXPECT_TRUE(project_to_pixel(cam, W, H, p, x, y));
  EXPECT_TRUE(x >= 0 && x < W && y >= 0 && y < H) << "point projects outside the image";
  return pixel(rgb, std::clamp(int(x), 0, W - 1), std::clamp(int(y), 0, H - 1));
}
std::string str(const Px& p) {
  return "(" + std::to_string(p.r) + "," + std::to_string(p.g) + "," + std::to_string(p.b) + ")";
}

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("snakesim_render_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

OsmesaRenderer& renderer() {
  static OsmesaRenderer r(W, H);
  return r;
}

TEST(RenderOsmesa, TopViewPixels) {
  const Model m = test_model();
  const State st = test_state(m);
  const RenderScene s = build_render_scene(m, st, {}, small(CameraPreset::Top));
  std::vector<std::uint8_t> rgb;
  renderer().render(s, rgb);
  ASSERT_EQ(rgb.size(), std::size_t(W) * H * 3);
  std::string e;
  write_png((fs::temp_directory_path() / "snakesim_render_top.png").string(), W, H, rgb, e);

  // The ground far from everything is light grey.
  const Px g = pixel_at(rgb, s.camera, Eigen::Vector3d(-1.5, -1.2, 0.0));
  EXPECT_GT(g.luma(), 150) << str(g);
  // The CG is the centre of link 6 (index 5, the dark colour; its top carries the sun's
  // highlight); link 5 (index 4) is orange, the head (index 10) red.
  const Eigen::Vector3d cg = center_of_gravity(m, st.q);
  const Px c = pixel_at(rgb, s.camera, cg);
  EXPECT_LT(c.luma(), g.luma() - 50) << "CG pixel " << str(c) << " vs ground " << str(g);
  EXPECT_LT(std::abs(c.r - c.b), 25) << str(c);
  const Px o = pixel_at(rgb, s.camera, link_pose(st.q, 4).r_G + Eigen::Vector3d(0.0, 0.04, 0.0));
  EXPECT_GT(o.r, o.g + 30) << str(o);
  EXPECT_GT(o.g, o.b + 20) << str(o);
  const Px h = pixel_at(rgb, s.camera, link_pose(st.q, 10).r_G + Eigen::Vector3d(0.0, 0.04, 0.0));
  EXPECT_GT(h.r, h.g + 80) << str(h);
  EXPECT_GT(h.r, h.b + 80) << str(h);
  // The obstacle is blue-grey.
  const Px ob = pixel_at(rgb, s.camera, Eigen::Vector3d(0.9, 0.5, 0.5));
  EXPECT_GT(ob.b, ob.r + 25) << str(ob);
  EXPECT_LT(std::abs(g.r - g.b), 30) << str(g);
}

TEST(RenderOsmesa, BackgroundWithoutGround) {
  Model m = test_model();
  m.has_ground = false;
  const RenderScene s = build_render_scene(m, test_state(m), {}, small(CameraPreset::Side));
  std::vector<std::uint8_t> rgb;
  renderer().render(s, rgb);
  // Top row: the sky's top colour; bottom row: its bottom colour (the gradient is exact).
  for (int x : {2, W / 2, W - 3}) {
    const Px t = pixel(rgb, x, 0), b = pixel(rgb, x, H - 1);
    EXPECT_NEAR(t.r, 255 * s.background_top.x(), 3) << str(t);
    EXPECT_NEAR(t.g, 255 * s.background_top.y(), 3) << str(t);
    EXPECT_NEAR(t.b, 255 * s.background_top.z(), 3) << str(t);
    EXPECT_NEAR(b.r, 255 * s.background_bottom.x(), 3) << str(b);
    EXPECT_NEAR(b.b, 255 * s.background_bottom.z(), 3) << str(b);
  }
  // ... and the snake is in the middle, not background.
  const Px c = pixel(rgb, W / 2, H / 2);
  EXPECT_GT(std::abs(c.b - int(255 * s.background_top.z())) +
                std::abs(c.r - int(255 * s.background_top.x())),
            60)
      << str(c);
}

// A snake held 0.25 m above the ground in the follow view: the ground where the sun's ray
// through the middle link lands must be darker with shadows on than with shadows off, while
// ground far from everything is the same in both.
TEST(RenderOsmesa, ShadowOnTheGround) {
  const Model m = test_model();
  const State st = test_state(m, 0.25);
  RenderScene s = build_render_scene(m, st, {}, small(CameraPreset::Follow));
  const Eigen::Vector3d L = s.lights.sun_direction.normalized();
  const Eigen::Vector3d P = link_pose(st.q, 5).r_G;
  const Eigen::Vector3d shadow = P - (P.z() / L.z()) * L;  // on z = 0
  std::vector<std::uint8_t> lit, dark;
  renderer().render(s, dark);
  s.lights.shadows = false;
  renderer().render(s, lit);
  std::string e;
  write_png((fs::temp_directory_path() / "snakesim_render_shadow.png").string(), W, H, dark, e);
  const Px a = pixel_at(dark, s.camera, shadow), b = pixel_at(lit, s.camera, shadow);
  EXPECT_LT(a.luma(), 0.8 * b.luma()) << "shadowed " << str(a) << " vs unshadowed " << str(b);
  EXPECT_GT(b.luma(), 120) << "the shadow point should be open ground: " << str(b);
  const Px fa = pixel(dark, 3, H - 3), fb = pixel(lit, 3, H - 3);
  EXPECT_NEAR(fa.luma(), fb.luma(), 2.0) << str(fa) << " " << str(fb);
}

TEST(RenderOsmesa, DeterministicAndSized) {
  const Model m = test_model();
  RenderOptions o = small(CameraPreset::Follow);
  o.show_timestamp = true;
  const RenderScene s = build_render_scene(m, test_state(m), {}, o);
  std::vector<std::uint8_t> a, b;
  renderer().render(s, a);
  renderer().render(s, b);
  ASSERT_EQ(a.size(), std::size_t(W) * H * 3);
  EXPECT_TRUE(a == b) << "two renders of one state differ";
  // A second renderer of another size returns its own size.
  OsmesaRenderer other(64, 48, 0);
  std::vector<std::uint8_t> c;
  other.render(s, c);
  EXPECT_EQ(c.size(), 64u * 48u * 3u);
  EXPECT_THROW(OsmesaRenderer(0, 10), std::runtime_error);
}

TEST(RenderOsmesa, PngRoundTrip) {
  const fs::path d = temp_dir("png");
  std::vector<std::uint8_t> rgb(std::size_t(W) * H * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = std::uint8_t((i * 7 + i / 480) & 0xFF);
  std::string err;
  const std::string path = (d / "x.png").string();
  ASSERT_TRUE(write_png(path, W, H, rgb, err)) << err;
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  int w = 0, h = 0;
  std::vector<std::uint8_t> back;
  ASSERT_TRUE(read_png(path, w, h, back, err)) << err;
  EXPECT_EQ(w, W);
  EXPECT_EQ(h, H);
  EXPECT_TRUE(back == rgb);
  // Failure names the file and leaves nothing behind.
  const std::string bad = (d / "missing_dir" / "y.png").string();
  EXPECT_FALSE(write_png(bad, W, H, rgb, err));
  EXPECT_NE(err.find("y.png"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(bad));
  EXPECT_FALSE(fs::exists(bad + ".tmp"));
  fs::remove_all(d);
}

TEST(RenderOsmesa, FrameWriterWritesNumberedFrames) {
  const fs::path d = temp_dir("frames");
  const int N = 7;
  {
    FrameWriter fw((d / "frames").string(), W, H, 2);
    for (int k = 0; k < N; ++k) {
      std::vector<std::uint8_t> b = fw.acquire();
      b.assign(std::size_t(W) * H * 3, std::uint8_t(10 * k));
      fw.submit(std::move(b));
    }
    std::string err;
    ASSERT_TRUE(fw.finish(err)) << err;
    EXPECT_EQ(fw.frames_submitted(), N);
  }
  int count = 0;
  for (const auto& e : fs::directory_iterator(d / "frames")) {
    (void)e;
    ++count;
  }
  EXPECT_EQ(count, N);  // no .tmp files left
  for (int k = 0; k < N; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    int w = 0, h = 0;
    std::vector<std::uint8_t> back;
    std::string err;
    ASSERT_TRUE(read_png((d / "frames" / name).string(), w, h, back, err)) << err;
    EXPECT_EQ(w, W);
    EXPECT_EQ(h, H);
    EXPECT_EQ(back[0], std::uint8_t(10 * k));  // in order
  }
  // A wrong-size frame is reported by finish().
  FrameWriter bad((d / "bad").string(), W, H);
  bad.write(std::vector<std::uint8_t>(10, 0));
  std::string err;
  EXPECT_FALSE(bad.finish(err));
  EXPECT_NE(err.find("frame_00000.png"), std::string::npos) << err;
  fs::remove_all(d);
}

// Issue 18, item 11: nothing escapes the PNG writer thread. An encoder that throws bad_alloc
// (or something that is not a std::exception) fails that frame only: finish() reports it, the
// frames before and after are written, and the process is not terminated.
bool encoder_failing_frames_1_and_3(const std::string& path, int w, int h,
                                    const std::vector<std::uint8_t>& rgb, std::string& err) {
  if (path.find("frame_00001.png") != std::string::npos) throw std::bad_alloc();
  if (path.find("frame_00003.png") != std::string::npos) throw 42;
  return write_png(path, w, h, rgb, err);
}

TEST(RenderOsmesa, FrameWriterSurvivesBadAllocInItsThread) {
  const fs::path d = temp_dir("frames_oom");
  FrameWriter fw((d / "frames").string(), W, H, 2, &encoder_failing_frames_1_and_3);
  for (int k = 0; k < 5; ++k) fw.write(std::vector<std::uint8_t>(std::size_t(W) * H * 3, 7));
  std::string err;
  EXPECT_FALSE(fw.finish(err));
  EXPECT_NE(err.find("frame_00001.png: std::bad_alloc"), std::string::npos) << err;
  EXPECT_NE(err.find("frame_00003.png: unknown error"), std::string::npos) << err;
  for (int k : {0, 2, 4}) EXPECT_TRUE(fs::exists(d / "frames" / FrameWriter::frame_name(k))) << k;
  for (int k : {1, 3}) EXPECT_FALSE(fs::exists(d / "frames" / FrameWriter::frame_name(k))) << k;
  fs::remove_all(d);
}

TEST(RenderOsmesa, FrameRecorderRendersSamples) {
  const fs::path d = temp_dir("recorder");
  const Model m = test_model();
  State st = test_state(m);
  RenderOptions o = small(CameraPreset::Follow);
  o.show_timestamp = true;
  FrameRecorder rec((d / "frames").string(), o, 30.0);
  EXPECT_DOUBLE_EQ(rec.sample_rate(), 30.0);
  rec.on_start(m, Options{}, st);
  for (int k = 0; k < 3; ++k) {
    st.t = k / 30.0;
    rec.on_sample(m, st, {});
  }
  rec.on_sample(m, st, {});  // the final time repeating the last sample: no extra frame
  rec.on_finish(m, st, RunResult{});
  EXPECT_TRUE(rec.ok()) << rec.error();
  EXPECT_EQ(rec.frames(), 3);
  int w = 0, h = 0;
  std::vector<std::uint8_t> back;
  std::string err;
  ASSERT_TRUE(read_png((d / "frames" / "frame_00002.png").string(), w, h, back, err)) << err;
  EXPECT_EQ(w, W);
  EXPECT_EQ(h, H);
  EXPECT_FALSE(fs::exists(d / "frames" / "frame_00003.png"));
  fs::remove_all(d);
}

}  // namespace
