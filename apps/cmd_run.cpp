// snakesim run SCENE.json --out DIR [options]: simulate and write trajectory.csv, events.csv,
// summary.json (and frames/, video.mp4 on request).
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <new>
#include <vector>

#include "apps/app_common.hpp"
#include "apps/commands.hpp"
#include "apps/progress_observer.hpp"
#include "apps/render_plugin.hpp"
#include "output/output_file.hpp"
#include "render/replay.hpp"
#include "render/video.hpp"
#include "render/video_stream.hpp"
#include "scene/scene_limits.hpp"

namespace snake::app {

namespace {

struct RunArgs {
  std::string scene, out;
  double duration = -1.0, dt = -1.0, sample_rate = -1.0;
  bool frames = false, video = false, quiet = false;
  int fps = 30, width = 1280, height = 720;
  std::string camera = "follow";
  std::vector<std::string> sets;
  std::vector<double> camera_position, camera_target;  // --camera fixed: X,Y,Z [m]
  double follow_distance = 4.6, follow_elevation = 35.0, follow_azimuth = -62.0;  // m, deg, deg
  std::string detector = "auto";
  bool show_forces = false, no_timestamp = false;
  bool strict = false;  // exit 3 when a step did not converge
  std::string outputs = "trajectory,events,joints,energy";
  bool velocities = false;
  bool view = false;  // --view: DIR/replay.html after the run
};

int run_command(const RunArgs& a) {
  const auto started = std::chrono::steady_clock::now();
  // From the start, so a Ctrl-C while the scene loads still ends the run cleanly (exit 130).
  std::atomic<bool>& g_interrupt = install_stop_signals();
  // The fixed camera's points belong to --camera fixed, and it needs its eye.
  if (a.camera != "fixed" && (!a.camera_position.empty() || !a.camera_target.empty())) {
    std::cerr << "snakesim run: --camera-position and --camera-target need --camera fixed\n";
    return 2;
  }
  if (a.camera == "fixed" && a.camera_position.empty()) {
    std::cerr << "snakesim run: --camera fixed needs --camera-position X,Y,Z\n";
    return 2;
  }
  io::Scene scene;
  if (!load_scene_or_report(a.scene, a.sets, scene)) return 2;
  if (a.duration > 0.0) scene.options.run.duration = a.duration;
  if (a.dt > 0.0) scene.options.step.dt = a.dt;
  if (a.dt > 0.0 && a.dt > io::pd_stability_dt(scene.model))
    std::fprintf(stderr,
                 "warning: --dt %g s is above the stability limit %.3g s of the PD joint "
                 "control (README, \"Time step\"): expect the run to blow up\n",
                 a.dt, io::pd_stability_dt(scene.model));
  if (a.sample_rate > 0.0) scene.options.run.sample_rate = a.sample_rate;
  if (scene.options.run.duration / scene.options.step.dt >
      1e12) {  // the step count must fit a long
    std::cerr << "snakesim run: " << a.scene << ": simulation.duration / simulation.dt: more than "
              << "1e12 steps\n";
    return 2;
  }
  // --video needs ffmpeg: say so before simulating, not after (bad input: exit 2).
  if (a.video && !render::ffmpeg_available()) {
    std::cerr << "snakesim run: --video: ffmpeg is not installed (not found on PATH); install it "
                 "(tools/install_deps.sh) or use --frames for PNG frames only\n";
    return 2;
  }
  // The scene's limits again with the overrides (e.g. --dt 1e-3 with a sample rate of 1e4).
  const auto limits = io::check_scene_limits(scene);
  for (const auto& [field, message] : limits)
    std::cerr << "snakesim run: " << a.scene << ": " << field << ": " << message
              << " (with the command line's --duration/--dt/--sample-rate)\n";
  if (!limits.empty()) return 2;
  std::string err;
  // The output folder is created, checked (files can be made in it) and locked before the
  // first step: an unusable --out or a second run into the same folder is bad input (exit 2).
  io::FolderLock out_lock;
  if (!out_lock.acquire(a.out, err)) {
    std::cerr << "snakesim run: --out " << err << "\n";
    return 2;
  }
  RunRequest req;
  req.command_line = command_line();
  req.started = started;
  if (!io::parse_outputs(a.outputs, req.outputs, err)) {
    std::cerr << "snakesim run: " << err << "\n";
    return 2;
  }
  if (a.view && !req.outputs.trajectory) {
    std::cerr << "snakesim run: --view needs trajectory in --outputs (the replay draws it)\n";
    return 2;
  }
  if (a.view && !render::three_js_present(err)) {
    std::cerr << "snakesim run: --view: " << err << "\n";
    return 2;
  }
  if (!make_dirs(a.out, err)) {  // an output folder that cannot be used: bad input
    std::cerr << "snakesim run: " << err << "\n";
    return 2;
  }
  // Nothing of an earlier run survives into this one (every output the run owns is removed
  // first; other files in the folder are left alone).
  if (!io::remove_owned_outputs(a.out, err)) {
    std::cerr << "snakesim run: " << err << "\n";
    return 2;  // the folder cannot be used
  }
  req.out_dir = a.out;
  req.detector = a.detector;
  req.velocities = a.velocities;
  req.defer_summary = true;
  const bool frames = a.frames || a.video;
  std::unique_ptr<render::VideoStream> video;  // --video: encoded while the run goes on
  std::unique_ptr<Recorder> recorder;
  if (frames) {
    render::RenderOptions ro;
    ro.width = a.width;
    ro.height = a.height;
    ro.show_forces = a.show_forces;
    ro.show_timestamp = !a.no_timestamp;
    if (!render::camera_from_name(a.camera, ro.camera)) {
      std::cerr << "snakesim run: --camera: unknown camera \"" << a.camera
                << "\" (expected follow, top, side, fixed)\n";
      return 2;
    }
    ro.follow_distance = a.follow_distance;
    ro.follow_elevation_deg = a.follow_elevation;
    ro.follow_azimuth_deg = a.follow_azimuth;
    if (a.camera_position.size() == 3)
      ro.fixed_eye = Vec3(a.camera_position[0], a.camera_position[1], a.camera_position[2]);
    ro.fixed_target = a.camera_target.size() == 3
                          ? Vec3(a.camera_target[0], a.camera_target[1], a.camera_target[2])
                          : Vec3(scene.start.position.x(), scene.start.position.y(), 0.0);
    if ((ro.fixed_eye - ro.fixed_target).norm() < 1e-6 &&
        ro.camera == render::CameraPreset::Fixed) {
      std::cerr << "snakesim run: --camera-position: must differ from --camera-target\n";
      return 2;
    }
    // OSMesa's real maximum and a memory budget, before any step (a black or aborted
    // recording after the whole run otherwise).
    if (!check_frame_size(a.width, a.height, err)) {
      std::cerr << "snakesim run: " << err << "\n";
      return 2;
    }
    try {
      // --video alone writes no PNG files: the frames go to ffmpeg as they are.
      recorder = std::make_unique<Recorder>(a.frames ? a.out + "/frames" : "", ro, a.fps);
      if (a.video) {
        video =
            std::make_unique<render::VideoStream>(a.out + "/video.mp4", a.width, a.height, a.fps);
        recorder->set_video(video.get());
      }
    } catch (const std::exception& e) {  // DIR/frames cannot be used, ffmpeg does not start
      std::cerr << "snakesim run: " << (video || !a.video ? "" : "--video: ") << e.what() << "\n";
      return 2;
    }
    req.extra_observers.push_back(recorder->get());
  }
  std::unique_ptr<ProgressObserver> progress;
  if (!a.quiet) {
    progress =
        std::make_unique<ProgressObserver>(scene.options.run.duration, io::ProgressMode::Auto);
    req.extra_observers.push_back(progress.get());
  }
  RunResult r;
  LedgerTotals totals;
  try {
    r = run_to_dir(scene, req, err, &g_interrupt, &totals);
  } catch (const std::bad_alloc&) {  // the writers clean up
    std::cerr << "snakesim run: " << a.scene
              << ": out of memory for this scene (snake.links = " << scene.model.n << ", "
              << scene.model.obstacles.size() << " obstacles)\n";
    return 3;
  } catch (const std::exception& e) {  // e.g. a size check of the engine (std::length_error)
    std::cerr << "snakesim run: " << a.scene << ": " << e.what() << "\n";
    return 3;
  }
  if (recorder && !recorder->finish() && err.empty()) err = recorder->error();
  // summary.json last, so its wall_seconds covers the whole command (video included).
  auto summary = [&] {
    std::string e;
    if (!write_summary(scene, req, r, totals, e)) {
      std::cerr << "snakesim run: " << e << "\n";
      return false;
    }
    return true;
  };
  if (r.reason == StopReason::WriteFailed || !err.empty()) {
    // An output could not be written: the run stopped at once; what was complete is kept.
    summary();  // into the space reserved before the run: it says write_failed
    std::cerr << "snakesim run: write_failed: " << (err.empty() ? r.message : err)
              << " (complete rows up to t = " << r.t_end << " s are in " << a.out << ")\n";
    return 3;
  }
  if (video && g_interrupt.load() && r.reason == StopReason::Completed) {
    video->abort();
    std::cerr << "snakesim run: interrupted before the video was finished (no video.mp4)\n";
    return interrupted_exit_code();
  }
  if (video && !g_interrupt.load()) {
    std::string msg;
    if (!video->finish(msg, &g_interrupt)) {
      std::cerr << "snakesim run: --video: " << msg << "\n";
      summary();
      // Interrupted while ffmpeg finishes: no video; 130 / 143. Else ffmpeg failed: 3.
      return g_interrupt.load() ? interrupted_exit_code() : 3;
    }
    if (!a.quiet)
      std::printf("  video: %s/video.mp4 (%d frames at %d fps)\n", a.out.c_str(), video->frames(),
                  a.fps);
  }
  if (!summary()) return 3;  // an output could not be written
  // The replay of what was written (also of a run that stopped early: the trajectory up to then).
  if (a.view && r.reason != StopReason::Interrupted && write_replay_or_report(a.out, a.quiet) != 0)
    return 3;
  if (!a.quiet) {
    const Vec3 d = r.cg_end - r.cg_start;
    std::printf("%s: %ld steps, t = %.3f s in %.2f s wall (%.1f us/step)\n", a.scene.c_str(),
                r.steps, r.t_end, r.wall_seconds, r.steps ? 1e6 * r.wall_seconds / r.steps : 0.0);
    std::printf("  CG moved %.4f m (dx %.4f, dy %.4f), mean speed %.4f m/s\n", d.head<2>().norm(),
                d.x(), d.y(), r.t_end > 0 ? d.head<2>().norm() / r.t_end : 0.0);
    std::printf(
        "  solver: mean %.2f, max %d iterations, max residual %.3g N s, %ld unconverged, "
        "%ld fallback steps\n",
        r.mean_iterations, r.max_iterations, r.max_residual, r.unconverged_steps, r.fallback_steps);
    std::printf("  max penetration %.3g m, max joint gap %.3g m\n", r.max_penetration,
                r.max_joint_gap);
  }
  if (r.unconverged_steps > 0) {
    // Even with --quiet: a result with unconverged steps must never look fine.
    std::fprintf(stderr,
                 "snakesim run: warning: %ld of %ld steps did not converge to solver.tolerance "
                 "%.3g N s (longest run %ld steps in a row; worst residual %.3g N s in the step "
                 "ending at t = %.6g s); the results are not accurate to it%s\n",
                 r.unconverged_steps, r.steps, scene.options.step.tolerance,
                 r.longest_unconverged_run, r.max_residual, r.max_residual_t,
                 a.strict && r.reason == StopReason::Completed ? " (--strict: exit 3)" : "");
  }
  if (r.reason != StopReason::Completed) {
    std::cerr << "snakesim run: stopped: " << r.message << " (outputs up to then are in " << a.out
              << ")\n";
    // 128 + the signal: 130 for Ctrl-C (SIGINT), 143 for SIGTERM.
    return r.reason == StopReason::Interrupted ? interrupted_exit_code() : 3;
  }
  if (a.strict && r.unconverged_steps > 0) return 3;
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Simulate a scene and write its outputs");
  cmd->add_option("scene", a->scene, "Scene file (JSON)")->required();
  cmd->add_option("--out", a->out, "Output folder")->required();
  add_set_option(cmd, a->sets);
  cmd->add_option("--duration", a->duration, "Simulated time [s] (default: the scene's)")
      ->check(kPositiveFinite);
  cmd->add_option("--dt", a->dt, "Time step [s] (default: the scene's)")->check(kPositiveFinite);
  cmd->add_option("--sample-rate", a->sample_rate,
                  "trajectory.csv rows per second [Hz] (default: the scene's)")
      ->check(kPositiveFinite);
  cmd->add_flag("--frames", a->frames, "Also write PNG frames to DIR/frames/");
  cmd->add_option("--fps", a->fps, "Frames per second")->capture_default_str()->check(kPositiveInt);
  cmd->add_option("--width", a->width, "Frame width [px]")
      ->capture_default_str()
      ->check(kPositiveInt);
  cmd->add_option("--height", a->height, "Frame height [px]")
      ->capture_default_str()
      ->check(kPositiveInt);
  cmd->add_option("--camera", a->camera, "Camera: follow, top, side, fixed")
      ->capture_default_str()
      ->check(CLI::IsMember({"follow", "top", "side", "fixed"}));  // checked even without --frames
  cmd->add_option("--camera-position", a->camera_position, "--camera fixed: eye position X,Y,Z [m]")
      ->delimiter(',')
      ->expected(3)
      ->check(kFinite);
  cmd->add_option("--camera-target", a->camera_target,
                  "--camera fixed: looked-at point X,Y,Z [m] (default: the start position, z = 0)")
      ->delimiter(',')
      ->expected(3)
      ->check(kFinite);
  cmd->add_option("--follow-distance", a->follow_distance,
                  "follow, side: eye distance from the CG [m]")
      ->capture_default_str()
      ->check(kPositiveFinite);
  cmd->add_option("--follow-elevation", a->follow_elevation,
                  "follow: eye elevation above the horizon [deg]")
      ->capture_default_str()
      ->check(CLI::Range(-89.0, 89.0));
  cmd->add_option("--follow-azimuth", a->follow_azimuth,
                  "follow: eye direction seen from the CG, from e_x [deg]")
      ->capture_default_str()
      ->check(kFinite);
  cmd->add_flag("--video", a->video,
                "Also encode DIR/video.mp4 with ffmpeg while the run goes on (PNG files only "
                "with --frames)");
  cmd->add_flag("--view", a->view,
                "Also write DIR/replay.html, the browser replay (snakesim view)");
  cmd->add_flag("--quiet", a->quiet, "No progress bar and no summary");
  cmd->add_flag("--strict", a->strict, "Exit 3 when any step did not converge to solver.tolerance");
  cmd->add_flag("--show-forces", a->show_forces, "Frames: draw contact force arrows");
  cmd->add_flag("--no-timestamp", a->no_timestamp, "Frames: no time stamp overlay");
  add_detector_option(cmd, a->detector);
  cmd->add_option("--outputs", a->outputs,
                  "Comma list of trajectory, events, joints, contacts, energy, or all "
                  "(summary.json and scene.json are always written)")
      ->capture_default_str();
  cmd->add_flag("--velocities", a->velocities,
                "trajectory.csv also has every link's u (v in I, omega in B)");
  cmd->callback([a] { set_exit_code(run_command(*a)); });
}

}  // namespace snake::app
