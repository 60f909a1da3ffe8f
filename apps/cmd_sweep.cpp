// snakesim sweep SWEEP.json --out DIR [-j N]: runs every case and repeat of a sweep
// (sweep/sweep_spec.hpp) in-process, N threads per process, and under mpirun / srun over the MPI
// ranks with dynamic scheduling: rank 0 hands out jobs, writes the files and runs jobs on its
// own threads while it waits. DIR gets results.csv, timing.csv, summary.csv and sweep.json
// (sweep/sweep_results.hpp), rewritten under temporary names as rows complete, so an interrupted
// sweep leaves complete rows and a rerun runs only the rest.
#include <sys/stat.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <new>
#include <sstream>
#include <thread>

#include "apps/app_common.hpp"
#include "apps/commands.hpp"
#include "apps/sweep_job.hpp"
#include "apps/sweep_mpi.hpp"
#include "apps/sweep_pool.hpp"
#include "apps/sweep_progress.hpp"
#include "base/input_file.hpp"
#include "engine/kinematics.hpp"
#include "engine/ledger.hpp"
#include "engine/runner.hpp"
#include "output/output_file.hpp"
#include "scene/scene_override.hpp"
#include "sweep/sweep_results.hpp"
#include "sweep/sweep_spec.hpp"

namespace snake::app {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The stop flag that SIGINT / SIGTERM raise (apps/app_common.hpp: the one signal handler).
std::atomic<bool>& g_interrupt = stop_flag();

// results.csv and timing.csv of a million runs are ~300 MB; larger is not our file.
constexpr std::uintmax_t kMaxSweepTableBytes = 1u << 30;

// A file of the sweep folder that an earlier sweep wrote (sweep.json, results.csv,
// timing.csv): absent is empty; anything but a regular file of at most 1 GB (a symlink, a
// FIFO, a directory, an 8 GB sparse file) is refused: false with `error` naming it.
bool read_own_file(const std::string& path, std::string& text, std::string& error) {
  text.clear();
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0 && errno == ENOENT) return true;
  if (io::read_input_file(path, {kMaxSweepTableBytes, "a sweep folder's files", false}, text,
                          error))
    return true;
  error = path + ": " + error + "; this folder was not written by snakesim sweep";
  return false;
}

// A job's output as an MPI message, and back.
std::string encode(const JobOutput& o) {
  char head[96];
  std::snprintf(head, sizeof head, "%ld\n%.17g\n%d\n%d\n", o.job, o.wall_seconds,
                o.interrupted ? 1 : 0, o.rank);
  return head + o.cells;
}
bool decode(const std::string& s, JobOutput& o) {
  size_t at = 0;
  std::string f[4];
  for (std::string& x : f) {
    const size_t nl = s.find('\n', at);
    if (nl == std::string::npos) return false;
    x = s.substr(at, nl - at);
    at = nl + 1;
  }
  o.job = std::strtol(f[0].c_str(), nullptr, 10);
  o.wall_seconds = std::strtod(f[1].c_str(), nullptr);
  o.interrupted = f[2] == "1";
  o.rank = static_cast<int>(std::strtol(f[3].c_str(), nullptr, 10));
  o.cells = s.substr(at);
  return true;
}

bool completed_status(const std::string& cells) {
  return cells.compare(0, 3, "ok,") == 0 || cells.compare(0, 12, "unconverged,") == 0;
}

// Rank 0 (or the only process): hands out `todo`, runs jobs on `threads` threads, collects,
// writes. Returns the exit code.
int coordinate(const io::SweepPlan& plan, const SweepArgs& a, int size, int threads,
               std::map<long, io::JobRecord> records, const std::vector<long>& todo,
               int setup_code) {
  // Local threads and remote requests draw from one counter over `todo`: dynamic scheduling.
  std::atomic<size_t> next{0};
  auto take = [&]() -> long {
    if (g_interrupt.load() || setup_code != 0) return -1;
    const size_t k = next.fetch_add(1);
    return k < todo.size() ? todo[k] : -1;
  };
  const Clock::time_point t0 = Clock::now();
  SweepPool pool(
      threads, [&](long job) { return run_job(plan, a, job, 0); }, take);
  if (pool.threads() < threads) {
    std::cerr << "snakesim sweep: -j " << threads << ": the system started only " << pool.threads()
              << " threads (an address-space or thread limit); "
              << (pool.threads() > 0 ? "running on those" : "cannot run") << "\n";
    if (pool.threads() == 0 && size == 1) setup_code = setup_code != 0 ? setup_code : 2;
  }
  SweepProgress progress(plan.jobs(), static_cast<long>(records.size()),
                         !a.quiet && setup_code == 0);
  long remote = 0, failed = 0;
  int byes = 0;
  bool interrupted = false, dirty = false, write_failed = false;
  for (const auto& [job, rec] : records) {
    const std::vector<std::string> f = io::split_csv(rec.row);
    const std::string& st = f[2 + plan.axes.size()];
    failed += st != "ok" && st != "unconverged";
  }
  std::string write_error;
  auto write_files = [&](bool with_summary) {
    std::string e;
    bool ok = io::write_file_atomic(a.out + "/results.csv", io::results_csv(plan, records), e);
    ok = ok && io::write_file_atomic(a.out + "/timing.csv", io::timing_csv(records, plan), e);
    if (with_summary)
      ok = ok && io::write_file_atomic(a.out + "/summary.csv", io::summary_csv(plan, records), e);
    if (!ok && !write_failed) {
      write_failed = true;
      write_error = e;
      g_interrupt.store(true);  // nothing more can be kept: stop
    }
    dirty = false;
  };
  auto record = [&](const JobOutput& o) {
    if (o.interrupted) {
      interrupted = true;
      return;
    }
    const long c = o.job / plan.repeats;
    const int r = static_cast<int>(o.job % plan.repeats);
    io::JobRecord rec;
    rec.row = io::result_row(plan, c, r, o.cells);
    rec.wall_seconds = o.wall_seconds;
    rec.rank = o.rank;
    rec.has_timing = true;
    records[o.job] = rec;
    failed += !completed_status(o.cells);
    dirty = true;
  };
  // The first row is written at once, then at most once a second (a rewrite of the whole
  // table, under a temporary name: the files on disk are always complete).
  Clock::time_point last_write = Clock::now() - std::chrono::hours(1), stop_time{};
  bool stopping_seen = false;
  std::vector<JobOutput> outs;
  while (true) {
    const bool stopping = g_interrupt.load() || setup_code != 0;
    if (stopping && !stopping_seen) {
      stopping_seen = true;
      stop_time = Clock::now();
    }
    if (size > 1) {
      int src = 0, tag = 0;
      std::string payload;
      while (mpi::poll(src, tag, payload)) {
        if (tag == mpi::kBye) {
          ++byes;
          continue;
        }
        JobOutput o;
        bool stop_this = false;
        if (!payload.empty() && decode(payload, o)) {
          --remote;
          record(o);
          stop_this = o.interrupted;  // an interrupted rank asks for no more
        }
        const long job = stop_this ? -1 : take();
        mpi::send_job(src, job);
        remote += job >= 0;
      }
    }
    outs.clear();
    const bool waiting_remote = size > 1 && byes < size - 1;
    pool.collect(
        outs, waiting_remote ? std::chrono::microseconds(300) : std::chrono::microseconds(100000));
    for (const JobOutput& o : outs) record(o);
    progress.update(static_cast<long>(records.size()), failed, seconds_since(t0));
    if (dirty && seconds_since(last_write) >= 1.0) {
      write_files(false);
      last_write = Clock::now();
    }
    const int local = pool.running();
    if (local == 0 && remote <= 0 && byes >= size - 1) {
      outs.clear();
      pool.collect(outs, std::chrono::microseconds(0));  // the last outputs of ending threads
      for (const JobOutput& o : outs) record(o);
      break;
    }
    // Ranks that died with the interrupt send no bye: give up on them after a while.
    if (stopping && local == 0 && seconds_since(stop_time) > 30.0) break;
  }
  progress.update(static_cast<long>(records.size()), failed, seconds_since(t0), true);
  progress.finish();
  if (setup_code != 0) return setup_code;
  write_files(true);
  if (write_failed) {
    std::cerr << "snakesim sweep: " << write_error << " (stop_reason write_failed)\n";
    return 3;
  }
  const bool incomplete = static_cast<long>(records.size()) < plan.jobs();
  if (!a.quiet)
    std::printf(
        "sweep: %ld of %ld runs in %s (%ld failed or invalid), %.3f s; %s/results.csv, "
        "summary.csv\n",
        static_cast<long>(records.size()), plan.jobs(), a.out.c_str(), failed, seconds_since(t0),
        a.out.c_str());
  if (interrupted || (incomplete && g_interrupt.load())) {
    std::cerr << "snakesim sweep: interrupted; " << records.size() << " of " << plan.jobs()
              << " runs are complete in " << a.out << "/results.csv (run the same command again to "
              << "run the rest)\n";
    return interrupted_exit_code();
  }
  if (failed > 0) {
    // Every row is written; a sweep some of whose runs did not complete says so (issue 25).
    std::cerr << "snakesim sweep: " << failed << " of " << plan.jobs()
              << " runs failed or were invalid (their rows in " << a.out
              << "/results.csv say why; summary.csv counts them as missing)\n";
    return 3;
  }
  return 0;
}

// Ranks > 0: ask rank 0 for jobs, one request per idle thread, send back what they produced.
void work(const io::SweepPlan& plan, const SweepArgs& a, int rank, int threads) {
  SweepPool pool(threads, [&](long job) { return run_job(plan, a, job, rank); });
  long in_flight = 0;
  auto request = [&](const std::string& payload, bool may_continue) {
    mpi::send(mpi::kRequest, payload);
    const long job = mpi::wait_job();
    if (job >= 0 && may_continue) {
      pool.submit(job);
      ++in_flight;
    } else if (job >= 0) {
      // Interrupted after rank 0 handed this out: report it back as not run.
      JobOutput o;
      o.job = job;
      o.rank = rank;
      o.interrupted = true;
      mpi::send(mpi::kRequest, encode(o));
      mpi::wait_job();
    }
  };
  for (int k = 0; k < pool.threads(); ++k) request("", !g_interrupt.load());
  std::vector<JobOutput> outs;
  while (in_flight > 0) {
    outs.clear();
    pool.collect(outs, std::chrono::microseconds(100000));
    for (const JobOutput& o : outs) {
      --in_flight;
      request(encode(o), !g_interrupt.load() && !o.interrupted);
    }
  }
  mpi::send(mpi::kBye, "");
}

bool check_axes(const io::SweepPlan& plan, std::vector<std::string>& errors) {
  // The base scene (file + set) must be valid; every axis must name a scene field.
  io::SceneLoad base = io::parse_scene(plan.scene_text, plan.scene_path,
                                       fs::path(plan.scene_path).parent_path().string(), plan.set);
  if (!base.ok) {
    errors.insert(errors.end(), base.errors.begin(), base.errors.end());
    return false;
  }
  for (size_t k = 0; k < plan.axes.size(); ++k) {
    std::vector<io::SceneOverride> set = plan.set;
    set.push_back({plan.axes[k], plan.cases[0][k]});
    io::SceneLoad one = io::parse_scene(plan.scene_text, plan.scene_path,
                                        fs::path(plan.scene_path).parent_path().string(), set);
    const std::string unknown = "--set " + plan.axes[k] + ": unknown field";
    for (const std::string& e : one.errors)
      if (e == unknown)
        errors.push_back(plan.sweep_path + ": axes." + plan.axes[k] +
                         ": not a field of the scene (" + plan.scene_path + ")");
  }
  return errors.empty();
}

int sweep_command(const SweepArgs& a) {
  install_stop_signals();
  std::vector<io::SceneOverride> sets;
  for (const std::string& s : a.sets) {
    io::SceneOverride o;
    std::string e;
    if (!io::parse_override(s, o, e)) {
      std::cerr << "snakesim sweep: " << e << "\n";
      return 2;
    }
    sets.push_back(o);
  }
  const int launched = mpi::launcher_size();
  if (launched > 1 && !mpi::built_with_mpi()) {
    if (mpi::launcher_rank() == 0)
      std::cerr << "snakesim sweep: started by mpirun/srun as " << launched
                << " processes, but this "
                << "snakesim was built without MPI (CMake found no MPI when it was built), so "
                << "each process would run the whole sweep. Install libopenmpi-dev and rebuild, or "
                << "run it without mpirun (-j N runs N threads).\n";
    return 2;
  }
  int rank = 0, size = 1;
  const bool use_mpi = launched > 0 && mpi::built_with_mpi();
  if (use_mpi) {
    std::string e;
    if (!mpi::init(rank, size, e)) {
      std::cerr << "snakesim sweep: " << e << "\n";
      return 2;
    }
  }
  auto finish = [&](int code) {
    if (use_mpi) mpi::finalize();
    return code;
  };
  const int threads = a.jobs > 0 ? a.jobs
                      : size > 1
                          ? 1
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  io::SweepPlan plan;
  std::vector<std::string> errors;
  if (!io::load_sweep(a.sweep, sets, plan, errors) || !check_axes(plan, errors)) {
    if (rank == 0)
      for (const std::string& e : errors) std::cerr << e << "\n";
    return finish(2);
  }
  if (rank != 0) {
    work(plan, a, rank, threads);
    return finish(0);
  }

  // Rank 0: the output folder, an earlier run of the same sweep, the plan of work.
  int setup_code = 0;
  std::map<long, io::JobRecord> records;
  std::vector<long> todo;
  std::string err;
  std::error_code ec;
  io::FolderLock lock;  // held to the end: a second sweep (or run) into DIR is refused
  std::string old_plan, results_text, timing_text;
  if (fs::exists(a.out, ec) && !fs::is_directory(a.out, ec)) {
    std::cerr << "snakesim sweep: --out " << a.out << ": exists and is not a directory\n";
    setup_code = 2;
  } else if (!lock.acquire(a.out, err)) {
    std::cerr << "snakesim sweep: --out: " << err << "\n";
    setup_code = 2;
  } else if (!read_own_file(a.out + "/sweep.json", old_plan, err) ||
             !read_own_file(a.out + "/results.csv", results_text, err) ||
             !read_own_file(a.out + "/timing.csv", timing_text, err)) {
    std::cerr << "snakesim sweep: " << err << "\n";
    setup_code = 2;
  } else if (fs::exists(fs::symlink_status(a.out + "/sweep.json", ec))) {
    if (old_plan != plan.resolved_json) {
      std::cerr << "snakesim sweep: " << a.out << "/sweep.json: this folder holds a different "
                << "sweep: " << io::sweep_difference(old_plan, plan.resolved_json)
                << "; use another --out or remove the folder\n";
      setup_code = 2;
    } else {
      records = io::read_complete_rows(plan, results_text, timing_text);
    }
  }
  if (setup_code == 0 && !io::write_file_atomic(a.out + "/sweep.json", plan.resolved_json, err)) {
    std::cerr << "snakesim sweep: " << err << "\n";
    setup_code = 2;
  }
  for (long j = 0; setup_code == 0 && j < plan.jobs(); ++j)
    if (records.count(j) == 0) todo.push_back(j);
  if (setup_code == 0 && !a.quiet) {
    std::printf("sweep: %zu cases x %d repeats = %ld runs on %d worker%s (%d rank%s x %d thread%s)",
                plan.cases.size(), plan.repeats, plan.jobs(), size * threads,
                size * threads > 1 ? "s" : "", size, size > 1 ? "s" : "", threads,
                threads > 1 ? "s" : "");
    if (!records.empty()) std::printf("; %zu complete from an earlier run", records.size());
    std::printf("\n");
    std::fflush(stdout);
  }
  const int code = coordinate(plan, a, size, threads, std::move(records), todo, setup_code);
  if (use_mpi && size > 1 && code >= 128) mpi::abort(code);  // ranks may be gone: do not wait
  return finish(code);
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep", "Run a parameter sweep (threads, or MPI under mpirun)");
  cmd->add_option("sweep", a->sweep, "Sweep file (JSON)")->required();
  cmd->add_option("--out", a->out, "Output folder")->required();
  cmd->add_option("-j,--jobs", a->jobs,
                  "Threads per process (default: every core; 1 per rank under mpirun)")
      ->check(CLI::Range(1, 4096));
  add_set_option(cmd, a->sets);
  cmd->add_flag("--keep-runs", a->keep_runs, "Also keep each run's folder in DIR/runs/");
  cmd->add_flag("--quiet", a->quiet, "No progress bar and no summary");
  cmd->add_option("--detector", a->detector,
                  "Obstacle detection: auto (brute for up to 16 cylinders and boxes, else fcl), "
                  "fcl or brute; the same contacts, only the time differs")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "fcl", "brute"}));
  cmd->callback([a] { set_exit_code(sweep_command(*a)); });
}

}  // namespace snake::app
