#include "sweep/sweep_scheduler.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <filesystem>

#include "base/input_file.hpp"
#include "sweep/sweep_pool.hpp"

namespace snake::io {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// results.csv and timing.csv of a million runs are ~300 MB; larger is not our file.
constexpr std::uintmax_t kMaxSweepTableBytes = 1u << 30;

// A file of the sweep folder that an earlier sweep wrote (sweep.json, results.csv,
// timing.csv): absent is empty; anything but a regular file of at most 1 GB (a symlink, a
// FIFO, a directory, an 8 GB sparse file) is refused: false with `error` naming it.
bool read_own_file(const std::string& path, std::string& text, std::string& error) {
  text.clear();
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0 && errno == ENOENT) return true;
  if (read_input_file(path, {kMaxSweepTableBytes, "a sweep folder's files", false}, text, error))
    return true;
  error = path + ": " + error + "; this folder was not written by snakesim sweep";
  return false;
}

bool completed_status(const std::string& cells) {
  return cells.compare(0, 3, "ok,") == 0 || cells.compare(0, 12, "unconverged,") == 0;
}

}  // namespace

bool open_sweep_folder(const SweepPlan& plan, const std::string& out, SweepFolder& folder,
                       std::string& error) {
  std::error_code ec;
  std::string old_plan, results_text, timing_text;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    error = "--out " + out + ": exists and is not a directory";
    return false;
  }
  if (!folder.lock.acquire(out, error)) {
    error = "--out: " + error;
    return false;
  }
  if (!read_own_file(out + "/sweep.json", old_plan, error) ||
      !read_own_file(out + "/results.csv", results_text, error) ||
      !read_own_file(out + "/timing.csv", timing_text, error))
    return false;
  if (fs::exists(fs::symlink_status(out + "/sweep.json", ec))) {
    if (old_plan != plan.resolved_json) {
      error = out + "/sweep.json: this folder holds a different sweep: " +
              sweep_difference(old_plan, plan.resolved_json) +
              "; use another --out or remove the folder";
      return false;
    }
    folder.records = read_complete_rows(plan, results_text, timing_text);
  }
  if (!write_file_atomic(out + "/sweep.json", plan.resolved_json, error)) return false;
  for (long j = 0; j < plan.jobs(); ++j)
    if (folder.records.count(j) == 0) folder.todo.push_back(j);
  return true;
}

SweepEnd coordinate_sweep(const SweepPlan& plan, const SweepWork& work, SweepTransport& transport,
                          SweepFolder& folder, std::atomic<bool>& stop, bool setup_failed) {
  const int size = transport.size();
  std::map<long, JobRecord>& records = folder.records;
  const std::vector<long>& todo = folder.todo;
  SweepEnd end;
  // Local threads and remote requests draw from one counter over `todo`: dynamic scheduling.
  std::atomic<size_t> next{0};
  auto take = [&]() -> long {
    if (stop.load() || setup_failed) return -1;
    const size_t k = next.fetch_add(1);
    return k < todo.size() ? todo[k] : -1;
  };
  const Clock::time_point t0 = Clock::now();
  SweepPool pool(
      work.threads, [&](long job) { return work.run_job(job, 0); }, take);
  end.threads_started = pool.threads();
  if (pool.threads() == 0 && size == 1) setup_failed = true;  // nothing can run
  auto progress = [&](bool final) {
    if (work.progress && !setup_failed)
      work.progress(static_cast<long>(records.size()), end.failed, seconds_since(t0), final);
  };
  long remote = 0;
  int byes = 0;
  bool dirty = false;
  for (const auto& [job, rec] : records) {
    const std::vector<std::string> f = split_csv(rec.row);
    const std::string& st = f[2 + plan.axes.size()];
    end.failed += st != "ok" && st != "unconverged";
  }
  auto write_files = [&](bool with_summary) {
    std::string e;
    bool ok = write_file_atomic(work.out + "/results.csv", results_csv(plan, records), e);
    ok = ok && write_file_atomic(work.out + "/timing.csv", timing_csv(records, plan), e);
    if (with_summary)
      ok = ok && write_file_atomic(work.out + "/summary.csv", summary_csv(plan, records), e);
    if (!ok && !end.write_failed) {
      end.write_failed = true;
      end.write_error = e;
      stop.store(true);  // nothing more can be kept: stop
    }
    dirty = false;
  };
  auto record = [&](const JobOutput& o) {
    if (o.interrupted) {
      end.interrupted = true;
      return;
    }
    const long c = o.job / plan.repeats;
    const int r = static_cast<int>(o.job % plan.repeats);
    JobRecord rec;
    rec.row = result_row(plan, c, r, o.cells);
    rec.wall_seconds = o.wall_seconds;
    rec.rank = o.rank;
    rec.has_timing = true;
    records[o.job] = rec;
    end.failed += !completed_status(o.cells);
    dirty = true;
  };
  // The first row is written at once, then at most once a second (a rewrite of the whole
  // table, under a temporary name: the files on disk are always complete).
  Clock::time_point last_write = Clock::now() - std::chrono::hours(1), stop_time{};
  bool stopping_seen = false;
  std::vector<JobOutput> outs;
  while (true) {
    const bool stopping = stop.load() || setup_failed;
    if (stopping && !stopping_seen) {
      stopping_seen = true;
      stop_time = Clock::now();
    }
    if (size > 1) {
      int src = 0, tag = 0;
      std::string payload;
      while (transport.poll(src, tag, payload)) {
        if (tag == SweepTransport::kBye) {
          ++byes;
          continue;
        }
        JobOutput o;
        bool stop_this = false;
        if (!payload.empty() && decode_job_output(payload, o)) {
          --remote;
          record(o);
          stop_this = o.interrupted;  // an interrupted rank asks for no more
        }
        const long job = stop_this ? -1 : take();
        transport.send_job(src, job);
        remote += job >= 0;
      }
    }
    outs.clear();
    const bool waiting_remote = size > 1 && byes < size - 1;
    pool.collect(
        outs, waiting_remote ? std::chrono::microseconds(300) : std::chrono::microseconds(100000));
    for (const JobOutput& o : outs) record(o);
    progress(false);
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
  progress(true);
  end.complete = static_cast<long>(records.size());
  end.seconds = seconds_since(t0);
  if (setup_failed) return end;
  write_files(true);
  if (end.complete < plan.jobs() && stop.load()) end.interrupted = true;
  return end;
}

void serve_sweep(const SweepWork& work, SweepTransport& transport, const std::atomic<bool>& stop) {
  const int rank = transport.rank();
  SweepPool pool(work.threads, [&](long job) { return work.run_job(job, rank); });
  long in_flight = 0;
  auto request = [&](const std::string& payload, bool may_continue) {
    transport.send(SweepTransport::kRequest, payload);
    const long job = transport.wait_job();
    if (job >= 0 && may_continue) {
      pool.submit(job);
      ++in_flight;
    } else if (job >= 0) {
      // Interrupted after rank 0 handed this out: report it back as not run.
      JobOutput o;
      o.job = job;
      o.rank = rank;
      o.interrupted = true;
      transport.send(SweepTransport::kRequest, encode_job_output(o));
      transport.wait_job();
    }
  };
  for (int k = 0; k < pool.threads(); ++k) request("", !stop.load());
  std::vector<JobOutput> outs;
  while (in_flight > 0) {
    outs.clear();
    pool.collect(outs, std::chrono::microseconds(100000));
    for (const JobOutput& o : outs) {
      --in_flight;
      request(encode_job_output(o), !stop.load() && !o.interrupted);
    }
  }
  transport.send(SweepTransport::kBye, "");
}

}  // namespace snake::io
