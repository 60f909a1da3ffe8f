// Frames per second of the renderer at 1280x720: the paper's snake (n = 11, undulating) among
// 10 cylinders, follow camera. Render alone, render + PNG encode, and the FrameWriter pipeline
// (render on this thread, PNG on the worker). The floor: 30 fps with PNG on two cores.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/kinematics.hpp"
#include "engine/state.hpp"
#include "render/frame_writer.hpp"
#include "render/osmesa_renderer.hpp"
#include "render/png.hpp"
#include "render/render_scene.hpp"

namespace {

using namespace snake;
using namespace snake::render;

Model bench_model() {
  Model m;
  for (int k = 0; k < 10; ++k) {  // two staggered rows like the paper's Fig. 6
    Obstacle o;
    o.center = Eigen::Vector2d(-2.0 + 0.9 * (k / 2), (k % 2 == 0 ? 0.45 : -0.45));
    o.radius = 0.2;
    m.obstacles.push_back(o);
  }
  return m;
}

// The snake in a lateral-undulation shape: link headings theta_i = 30 deg sin(50 deg i).
State bench_state(const Model& m) {
  State s = initial_state(m, StartParams{});
  Eigen::Vector3d joint(-0.5 * m.n * m.link.L, 0.0, m.link.L_SC);
  for (int i = 0; i < m.n; ++i) {
    const double th = 0.5236 * std::sin(0.8727 * i);
    const Eigen::Vector3d ez(std::cos(th), std::sin(th), 0.0);
    Eigen::Matrix3d R;
    R.col(2) = ez;
    R.col(1) = Eigen::Vector3d::UnitZ();
    R.col(0) = R.col(1).cross(R.col(2));
    s.q.segment<3>(7 * i) = joint + 0.5 * m.link.L * ez;
    s.q.segment<4>(7 * i + 3) = euler_parameters(R);
    joint += m.link.L * ez;
  }
  s.t = 3.25;
  return s;
}

// CPU seconds of the whole process (every llvmpipe and PNG thread): with a loaded machine
// the wall-clock fps is noisy, the CPU time per frame much less so.
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

RenderScene bench_scene(CameraPreset cam) {
  const Model m = bench_model();
  RenderOptions o;
  o.width = 1280;
  o.height = 720;
  o.camera = cam;
  std::vector<ContactForce> f(1);
  f[0].link = 3;
  f[0].target = 4;
  f[0].point = Eigen::Vector3d(-0.2, 0.3, 0.08);
  f[0].normal_force = Eigen::Vector3d(0.0, -30.0, 0.0);
  o.show_forces = true;
  return build_render_scene(m, bench_state(m), f, o);
}

void BM_Render(benchmark::State& st) {
  const RenderScene s = bench_scene(CameraPreset(st.range(0)));
  OsmesaRenderer r(1280, 720, int(st.range(1)));
  std::vector<std::uint8_t> rgb;
  r.render(s, rgb);                                              // warm up
  if (const char* dir = std::getenv("SNAKESIM_BENCH_FRAMES")) {  // look at what is measured
    std::string err;
    write_png(std::string(dir) + "/bench_cam" + std::to_string(st.range(0)) + "_msaa" +
                  std::to_string(st.range(1)) + ".png",
              1280, 720, rgb, err);
  }
  const double c0 = process_cpu_seconds();
  for (auto _ : st) {
    r.render(s, rgb);
    benchmark::DoNotOptimize(rgb.data());
  }
  st.counters["cpu_ms_per_frame"] = 1e3 * (process_cpu_seconds() - c0) / double(st.iterations());
  st.counters["fps"] = benchmark::Counter(double(st.iterations()), benchmark::Counter::kIsRate);
  st.counters["triangles"] = double(r.last_triangle_count());
}

void BM_RenderPng(benchmark::State& st) {
  const RenderScene s = bench_scene(CameraPreset::Follow);
  OsmesaRenderer r(1280, 720, int(st.range(0)));
  std::vector<std::uint8_t> rgb, png;
  std::string err;
  r.render(s, rgb);
  const double c0 = process_cpu_seconds();
  for (auto _ : st) {
    r.render(s, rgb);
    encode_png(1280, 720, rgb.data(), png, err);
    benchmark::DoNotOptimize(png.data());
  }
  st.counters["cpu_ms_per_frame"] = 1e3 * (process_cpu_seconds() - c0) / double(st.iterations());
  st.counters["fps"] = benchmark::Counter(double(st.iterations()), benchmark::Counter::kIsRate);
  st.counters["png_bytes"] = double(png.size());
}

void BM_PngEncodeOnly(benchmark::State& st) {
  const RenderScene s = bench_scene(CameraPreset::Follow);
  OsmesaRenderer r(1280, 720);
  std::vector<std::uint8_t> rgb, png;
  std::string err;
  r.render(s, rgb);
  for (auto _ : st) {
    encode_png(1280, 720, rgb.data(), png, err);
    benchmark::DoNotOptimize(png.data());
  }
  st.counters["fps"] = benchmark::Counter(double(st.iterations()), benchmark::Counter::kIsRate);
}

void BM_Pipeline(benchmark::State& st) {
  const RenderScene s = bench_scene(CameraPreset::Follow);
  OsmesaRenderer r(1280, 720, int(st.range(0)));
  const std::string dir =
      (std::filesystem::temp_directory_path() / "snakesim_render_bench").string();
  std::filesystem::remove_all(dir);
  long frames = 0;
  const double c0 = process_cpu_seconds();
  {
    FrameWriter fw(dir, 1280, 720, 3);
    for (auto _ : st) {
      std::vector<std::uint8_t> b = fw.acquire();
      r.render(s, b);
      fw.submit(std::move(b));
      ++frames;
    }
    std::string err;
    if (!fw.finish(err)) st.SkipWithError(err.c_str());  // the last <= 3 frames drain untimed
  }
  st.counters["fps"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
  st.counters["cpu_ms_per_frame"] =
      1e3 * (process_cpu_seconds() - c0) / double(std::max(frames, 1L));
  std::filesystem::remove_all(dir);
}

}  // namespace

// Args: camera (0 follow, 1 top, 2 side), MSAA samples (0: FXAA, the default).
BENCHMARK(BM_Render)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK(BM_PngEncodeOnly)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_RenderPng)->Arg(0)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_Pipeline)->Arg(0)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

namespace {
// Where the time goes: Args = (MSAA samples, shadows on, ground on, objects on).
void BM_RenderParts(benchmark::State& st) {
  RenderScene s = bench_scene(CameraPreset::Follow);
  s.lights.shadows = st.range(1) != 0;
  s.ground.enabled = st.range(2) != 0;
  if (st.range(3) == 0) {
    s.capsules.clear();
    s.spheres.clear();
    s.cylinders.clear();
    s.boxes.clear();
    s.arrows.clear();
  }
  OsmesaRenderer r(1280, 720, int(st.range(0)));
  std::vector<std::uint8_t> rgb;
  r.render(s, rgb);
  const double c0 = process_cpu_seconds();
  for (auto _ : st) r.render(s, rgb);
  st.counters["cpu_ms_per_frame"] = 1e3 * (process_cpu_seconds() - c0) / double(st.iterations());
}
}  // namespace
BENCHMARK(BM_RenderParts)
    ->Args({0, 0, 0, 0})
    ->Args({0, 0, 0, 1})
    ->Args({0, 1, 0, 1})
    ->Args({0, 0, 1, 0})
    ->Args({0, 1, 1, 0})
    ->Args({4, 0, 0, 0})
    ->Args({4, 0, 0, 1})
    ->Args({4, 0, 1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);
