// The sweep's scheduler on its own (sweep/sweep_scheduler.hpp) with a job that needs no
// simulation: every job run once over the threads, results.csv in job order whatever the
// thread count, a resumed folder runs only the rest, a stop leaves complete rows; and the
// transport's message codec (sweep/sweep_transport.hpp) round trip.
#include "sweep/sweep_scheduler.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "support/files.hpp"
#include "test_temp_dir.hpp"

namespace snake::io {
namespace {

const std::string kSweep = std::string(SNAKESIM_ASSETS) + "/../tests/data/sweep_small.json";

// A job's outcome made from its index alone: x_cg_end = job / 8 (exact in binary).
struct FakeJobs {
  std::mutex m;
  std::multiset<long> ran;
  std::atomic<bool>* stop_after_first = nullptr;
  JobOutput operator()(long job, int rank) {
    {
      std::lock_guard<std::mutex> lock(m);
      ran.insert(job);
    }
    if (stop_after_first) stop_after_first->store(true);
    CaseOutcome o;
    o.x_cg_end = static_cast<double>(job) / 8.0;
    o.steps = job;
    JobOutput out;
    out.job = job;
    out.rank = rank;
    out.cells = outcome_cells(o);
    out.wall_seconds = 1e-3;
    return out;
  }
};

SweepPlan small_plan() {
  SweepPlan plan;
  std::vector<std::string> errors;
  EXPECT_TRUE(load_sweep(kSweep, {}, plan, errors)) << (errors.empty() ? "" : errors[0]);
  return plan;
}

SweepEnd sweep(const SweepPlan& plan, const std::string& out, int threads, FakeJobs& jobs,
               std::atomic<bool>& stop) {
  SweepFolder folder;
  std::string err;
  EXPECT_TRUE(open_sweep_folder(plan, out, folder, err)) << err;
  SweepWork work;
  work.out = out;
  work.threads = threads;
  work.run_job = [&jobs](long job, int rank) { return jobs(job, rank); };
  LocalTransport local;
  return coordinate_sweep(plan, work, local, folder, stop);
}

TEST(SweepScheduler, EveryJobOnceInJobOrderWhateverTheThreads) {
  const SweepPlan plan = small_plan();
  ASSERT_EQ(plan.jobs(), 12);  // 3 x 2 cases, 2 repeats
  snake::test::TempDir d;
  std::string results[2];
  for (int threads : {1, 3}) {
    FakeJobs jobs;
    std::atomic<bool> stop{false};
    const std::string out = d.file("t" + std::to_string(threads));
    const SweepEnd end = sweep(plan, out, threads, jobs, stop);
    EXPECT_EQ(end.complete, 12);
    EXPECT_EQ(end.failed, 0);
    EXPECT_EQ(end.threads_started, threads);
    EXPECT_FALSE(end.interrupted);
    EXPECT_FALSE(end.write_failed);
    ASSERT_EQ(jobs.ran.size(), 12u);
    for (long j = 0; j < 12; ++j) EXPECT_EQ(jobs.ran.count(j), 1u) << "job " << j;
    results[threads == 1 ? 0 : 1] = snake::test::read_file(out + "/results.csv");
    EXPECT_FALSE(snake::test::read_file(out + "/summary.csv").empty());
    EXPECT_EQ(snake::test::read_file(out + "/sweep.json"), plan.resolved_json);
  }
  EXPECT_EQ(results[0], results[1]);
  // A header and 12 rows; job 11 (case 5, repeat 1) has x_cg_end = 11 / 8.
  size_t lines = 0;
  for (char c : results[0]) lines += c == '\n';
  EXPECT_EQ(lines, 13u);
  EXPECT_NE(results[0].find("\n5,1,"), std::string::npos);
  EXPECT_NE(results[0].find(",1.375,"), std::string::npos);
}

TEST(SweepScheduler, StopKeepsCompleteRowsAndAResumeRunsOnlyTheRest) {
  const SweepPlan plan = small_plan();
  snake::test::TempDir d;
  const std::string out = d.file("s");
  std::atomic<bool> stop{false};
  FakeJobs first;
  first.stop_after_first = &stop;
  const SweepEnd a = sweep(plan, out, 1, first, stop);
  EXPECT_TRUE(a.interrupted);
  EXPECT_EQ(a.complete, 1);  // one thread: the job under way when the stop came
  EXPECT_EQ(first.ran.size(), 1u);
  std::atomic<bool> go{false};
  FakeJobs rest;
  const SweepEnd b = sweep(plan, out, 2, rest, go);
  EXPECT_FALSE(b.interrupted);
  EXPECT_EQ(b.complete, 12);
  EXPECT_EQ(rest.ran.size(), 11u);
  for (long j : first.ran) EXPECT_EQ(rest.ran.count(j), 0u) << "job " << j << " ran again";
}

TEST(SweepScheduler, AFolderOfAnotherSweepIsRefused) {
  const SweepPlan plan = small_plan();
  snake::test::TempDir d;
  const std::string out = d.file("o");
  std::filesystem::create_directories(out);
  d.write("o/sweep.json", "{\"scene\": \"other\"}\n");
  SweepFolder folder;
  std::string err;
  EXPECT_FALSE(open_sweep_folder(plan, out, folder, err));
  EXPECT_NE(err.find("holds a different sweep"), std::string::npos) << err;
}

TEST(SweepTransport, JobOutputRoundTrip) {
  JobOutput o;
  o.job = 123456789012L;
  o.wall_seconds = 0.1 + 0.2;  // 17 significant digits: the same double back
  o.interrupted = true;
  o.rank = 7;
  o.cells = "ok,completed,1,2\nwith a newline";
  JobOutput back;
  ASSERT_TRUE(decode_job_output(encode_job_output(o), back));
  EXPECT_EQ(back.job, o.job);
  EXPECT_EQ(back.wall_seconds, o.wall_seconds);
  EXPECT_EQ(back.interrupted, o.interrupted);
  EXPECT_EQ(back.rank, o.rank);
  EXPECT_EQ(back.cells, o.cells);
  EXPECT_FALSE(decode_job_output("12\n0.5\n", back));  // cut short
}

}  // namespace
}  // namespace snake::io
