// snakesim figures --out DIR: the paper's Fig. 6 (four top-view snapshots) and Fig. 7 (x_CG and
// y_CG against t) from the paper's scene, plus the CG paths with and without obstacles and the
// contact timeline; every figure as PNG and a vector file, with its data as CSV.
// snakesim plot RUN_DIR: the Fig. 7-style plots and the contact timeline of any run's folder.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/app_common.hpp"
#include "apps/commands.hpp"
#include "apps/progress_observer.hpp"
#include "apps/render_plugin.hpp"
#include "figures/footprint.hpp"
#include "figures/plot.hpp"
#include "output/output_file.hpp"
#include "output/run_writers.hpp"

#ifndef SNAKESIM_ASSETS
#define SNAKESIM_ASSETS "assets"
#endif

namespace snake::app {

namespace {

struct FiguresArgs {
  std::string out;
  std::string scene = std::string(SNAKESIM_ASSETS) + "/scenes/paper.json";
  std::string open_scene = std::string(SNAKESIM_ASSETS) + "/scenes/open_ground.json";
  double duration = -1.0;
  int width = 1600, height = 480;
  bool quiet = false;
  std::string title;  // --title: replaces the figures' own titles
};

// " (scene paper.json)": every figure says which scene made it.
std::string scene_note(const std::string& scene_path) {
  return " (scene " + std::filesystem::path(scene_path).filename().string() + ")";
}

// The ground rectangle that holds the start, the obstacles and ~4 m of travel along +x.
render::ViewRect figure_rect(const io::Scene& s) {
  double length = s.model.n * s.model.link.L;  // the straight snake's joint-to-joint length
  if (!s.model.uniform()) {
    length = 0.0;
    for (int i = 0; i < s.model.n; ++i) length += s.model.body(i).L;
  }
  const double half = 0.5 * length;
  render::ViewRect r{s.start.position.x() - half - 0.5, s.start.position.y() - 1.2,
                     s.start.position.x() + half + 2.0, s.start.position.y() + 1.2};
  double x_obstacles = r.x_max;
  for (const Obstacle& o : s.model.obstacles) {
    const double rad =
        o.shape == Obstacle::Shape::Cylinder ? o.radius : 0.5 * o.size.head<2>().norm();
    r.x_min = std::min(r.x_min, o.center.x() - rad - 0.3);
    x_obstacles = std::max(x_obstacles, o.center.x() + rad);
    r.y_min = std::min(r.y_min, o.center.y() - rad - 0.3);
    r.y_max = std::max(r.y_max, o.center.y() + rad + 0.3);
  }
  r.x_max = std::max(r.x_max, x_obstacles + 1.5);  // room for the head beyond the last obstacle
  return r;
}

// 0 when the run completed, else the command's exit code (2 unusable folder, 3 the run went
// wrong or an output failed, 130/143 interrupted).
int run_quiet(const io::Scene& scene, const std::string& dir, std::vector<RunObserver*> extra,
              bool quiet, RunResult& res, std::atomic<bool>& stop) {
  std::string err;
  io::FolderLock lock;
  if (!lock.acquire(dir, err)) {
    std::cerr << "snakesim figures: " << err << "\n";
    return 2;
  }
  std::unique_ptr<ProgressObserver> progress;
  if (!quiet) {
    progress =
        std::make_unique<ProgressObserver>(scene.options.run.duration, io::ProgressMode::Auto);
    extra.push_back(progress.get());
  }
  RunRequest req;
  req.command_line = command_line();
  req.out_dir = dir;
  req.extra_observers = extra;
  res = run_to_dir(scene, req, err, &stop);
  if (res.reason == StopReason::Interrupted) {
    std::cerr << "snakesim figures: " << scene.path << ": " << res.message << "\n";
    return interrupted_exit_code();
  }
  if (!err.empty()) {
    std::cerr << "snakesim figures: " << err << "\n";
    return 3;
  }
  if (res.reason != StopReason::Completed) {
    std::cerr << "snakesim figures: " << scene.path << ": run stopped: " << res.message << "\n";
    return 3;
  }
  return 0;
}

int figures_command(const FiguresArgs& a) {
  // SIGINT/SIGTERM as in `run`: the current run stops at once, what is complete is kept, no
  // temporary is left, exit 130/143.
  std::atomic<bool>& stop = install_stop_signals();
  auto interrupted = [&] {
    if (!stop.load()) return false;
    std::cerr << "snakesim figures: interrupted\n";
    return true;
  };
  io::Scene paper, open;
  if (!load_scene_or_report(a.scene, paper) || !load_scene_or_report(a.open_scene, open)) return 2;
  if (a.duration > 0.0) paper.options.run.duration = open.options.run.duration = a.duration;
  const double D = paper.options.run.duration;
  std::string err;
  io::FolderLock out_lock;
  if (!out_lock.acquire(a.out, err)) {
    std::cerr << "snakesim figures: --out " << err << "\n";
    return 2;
  }
  if (!check_frame_size(a.width, a.height, err)) {
    std::cerr << "snakesim figures: " << err << "\n";
    return 2;
  }
  // Fig. 6 snapshots at t = 0, D/3, 2D/3, D: a top-view frame recorder at 3/D frames per second,
  // and the snapshot states themselves as CSV (the trajectory writer at the same rate).
  render::RenderOptions ro;
  ro.width = a.width;
  ro.height = a.height;
  ro.camera = render::CameraPreset::Top;
  ro.top_view = figure_rect(paper);
  ro.show_timestamp = false;
  ro.show_scale = false;  // the composed figure has axes in the figure's font instead
  // The ground rectangle each snapshot shows (the view rectangle grown to the image's aspect).
  const render::Camera top = render::make_camera(ro, Vec3::Zero());
  const double half_w = top.ortho_half_height * a.width / double(a.height);
  const std::string snap_dir = a.out + "/paper/snapshots";
  std::unique_ptr<Recorder> rec;
  try {
    rec = std::make_unique<Recorder>(snap_dir, ro, 3.0 / D);
  } catch (const std::exception& e) {
    std::cerr << "snakesim figures: " << e.what() << "\n";
    return 2;
  }
  io::TrajectoryWriter fig6_data(a.out + "/fig6.csv", 3.0 / D);
  RunResult rp, ro_res;
  std::vector<RunObserver*> fig6_obs;
  fig6_obs.push_back(rec->get());
  fig6_obs.push_back(&fig6_data);
  if (const int rc = run_quiet(paper, a.out + "/paper", fig6_obs, a.quiet, rp, stop)) return rc;
  if (!rec->finish()) {
    std::cerr << "snakesim figures: " << rec->error() << "\n";
    return 3;
  }
  if (interrupted()) return interrupted_exit_code();
  if (const int rc = run_quiet(open, a.out + "/open_ground", {}, a.quiet, ro_res, stop)) return rc;
  if (interrupted()) return interrupted_exit_code();

  std::vector<io::Snapshot> snaps;
  for (int k = 0; k < rec->frames() && k < 4; ++k) {
    char name[64], label[64];
    std::snprintf(name, sizeof name, "/frame_%05d.png", k);
    std::snprintf(label, sizeof label, "t = %.1f s", k * D / 3.0);
    io::Snapshot sn{snap_dir + name, label};
    sn.has_extent = true;
    sn.extent[0] = top.target.x() - half_w, sn.extent[1] = top.target.x() + half_w;
    sn.extent[2] = top.target.y() - top.ortho_half_height;
    sn.extent[3] = top.target.y() + top.ortho_half_height;
    snaps.push_back(sn);
  }
  bool ok = io::compose_snapshots(snaps, a.out + "/fig6.png", a.out + "/fig6.pdf", err);
  ok = ok && !stop.load() &&
       io::plot_cg(a.out + "/paper/trajectory.csv", a.out, "fig7",
                   a.title.empty()
                       ? "Fig. 7: position of the CG of the snake robot" + scene_note(a.scene)
                       : a.title,
                   err);
  std::vector<io::CgPathRun> paths(2);
  paths[0].label = "with obstacles";
  paths[0].trajectory_csv = a.out + "/paper/trajectory.csv";
  paths[1].label = "open ground";
  paths[1].trajectory_csv = a.out + "/open_ground/trajectory.csv";
  // The scene's terrain (none in the paper's) as height colours under the paths.
  ok = ok && !stop.load() &&
       io::plot_cg_paths(paths, a.out, "cg_paths", err, io::obstacle_footprints(paper.model),
                         a.title.empty()
                             ? "CG path with and without obstacles" + scene_note(a.scene) +
                                   " and " + std::filesystem::path(a.open_scene).filename().string()
                             : a.title,
                         io::terrain_heights(paper.model));
  ok = ok && !stop.load() &&
       io::plot_contact_timeline(a.out + "/paper/events.csv", paper.model.n,
                                 static_cast<int>(paper.model.obstacles.size()), rp.t_end, a.out,
                                 "contacts", err);
  // A Ctrl-C kills gnuplot too (one process group): the figure then fails, as interrupted.
  if (interrupted()) return interrupted_exit_code();
  if (!ok) {
    std::cerr << "snakesim figures: " << err << "\n";
    return 3;
  }
  if (!a.quiet) {
    std::printf("figures in %s: fig6.png/.pdf/.csv, fig7.png/.svg/.csv, cg_paths.*, contacts.*\n",
                a.out.c_str());
    std::printf("  CG advance along x in %.1f s: %.3f m with obstacles, %.3f m on open ground\n", D,
                rp.cg_end.x() - rp.cg_start.x(), ro_res.cg_end.x() - ro_res.cg_start.x());
  }
  return 0;
}

// The scene of a run folder when --scene is not given: its resolved scene.json, else the
// scene file that summary.json names. "" when neither is there.
std::string run_scene(const std::string& dir) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(dir + "/scene.json", ec)) return dir + "/scene.json";
  std::ifstream in(dir + "/summary.json", std::ios::binary);
  if (!in) return "";
  const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
  if (s.is_discarded() || !s.contains("scene") || !s["scene"].is_string()) return "";
  return s["scene"].get<std::string>();
}

int plot_command(const std::string& dir, std::string out, std::string scene_path,
                 const std::string& title) {
  if (out.empty()) out = dir + "/plots";
  io::RunPlotOptions po;
  if (scene_path.empty()) scene_path = run_scene(dir);
  // The titles name the run folder and the scene that made it (summary.json's `scene`, else
  // the one given), unless --title is given.
  po.title = title;
  if (po.title.empty()) {
    std::error_code ec;
    po.title =
        std::filesystem::weakly_canonical(std::filesystem::absolute(dir), ec).filename().string();
    std::ifstream in(dir + "/summary.json", std::ios::binary);
    const nlohmann::json sj = nlohmann::json::parse(in, nullptr, false);
    const std::string made_by =
        !sj.is_discarded() && sj.contains("scene") && sj["scene"].is_string()
            ? sj["scene"].get<std::string>()
            : scene_path;
    if (!made_by.empty()) po.title += scene_note(made_by);
  }
  if (!scene_path.empty()) {
    io::Scene s;
    if (!load_scene_or_report(scene_path, s)) return 2;
    po.n_links = s.model.n;
    po.n_obstacles = static_cast<int>(s.model.obstacles.size());
    po.obstacles = io::obstacle_footprints(s.model);
    po.terrain = io::terrain_heights(s.model);
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(dir + "/trajectory.csv", ec)) {  // bad input: exit 2
    std::cerr << "snakesim plot: " << dir << ": not a run folder (no trajectory.csv)\n";
    return 2;
  }
  std::string err;
  std::vector<std::string> written, skipped;
  bool tool_failed = false;
  if (!io::plot_run(dir, out, po, err, &written, &skipped, &tool_failed)) {
    std::cerr << "snakesim plot: " << err << "\n";
    return tool_failed ? 3 : 2;  // gnuplot missing or failing: 3; a bad CSV of DIR: 2
  }
  for (const std::string& w : written) std::printf("%s\n", w.c_str());
  for (const std::string& w : skipped)
    std::fprintf(stderr, "snakesim plot: skipped %s\n", w.c_str());
  return 0;
}

}  // namespace

void add_figures_command(CLI::App& app) {
  auto a = std::make_shared<FiguresArgs>();
  auto* cmd = app.add_subcommand("figures", "Reproduce the paper's Fig. 6 and Fig. 7 (and more)");
  cmd->add_option("--out", a->out, "Output folder")->required();
  cmd->add_option("--scene", a->scene, "Scene with obstacles")->capture_default_str();
  cmd->add_option("--open-scene", a->open_scene, "The same snake on open ground")
      ->capture_default_str();
  cmd->add_option("--duration", a->duration, "Simulated time [s] (default: the scenes')")
      ->check(kPositiveFinite);
  cmd->add_option("--width", a->width, "Snapshot width [px]")
      ->capture_default_str()
      ->check(kPositiveInt);
  cmd->add_option("--height", a->height, "Snapshot height [px]")
      ->capture_default_str()
      ->check(kPositiveInt);
  cmd->add_flag("--quiet", a->quiet, "No progress and no summary");
  cmd->add_option("--title", a->title,
                  "Title of Fig. 7 and the CG paths (default: their own, naming the scene)");
  cmd->callback([a] { set_exit_code(figures_command(*a)); });
}

void add_plot_command(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto scene = std::make_shared<std::string>();
  auto title = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand(
      "plot", "Plot a run's output folder (CG against t, CG path, contact timeline)");
  cmd->add_option("dir", *dir, "Run output folder (with trajectory.csv and events.csv)")
      ->required();
  cmd->add_option("--out", *out, "Where the plots go (default: DIR/plots)");
  cmd->add_option("--scene", *scene,
                  "The run's scene, to draw its obstacles (default: DIR/scene.json, else the scene "
                  "summary.json names)");
  cmd->add_option("--title", *title,
                  "What the figures' titles name (default: the run folder and its scene)");
  cmd->callback(
      [dir, out, scene, title] { set_exit_code(plot_command(*dir, *out, *scene, *title)); });
}

}  // namespace snake::app
