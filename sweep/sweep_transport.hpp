// How the processes of a sweep talk (sweep/sweep_scheduler.hpp): rank 0 hands out jobs and
// gathers their outputs, the other ranks ask for jobs and send back what they produced. Two
// implementations: LocalTransport (one process, its threads only: no other rank) and MPI
// (sweep/sweep_mpi.hpp, from the plugin snakesim_mpi.so). Only the main thread of a rank calls
// a transport.
//
// Protocol: a worker rank sends kRequest messages (payload: one finished job, encoded by
// encode_job_output, or empty) and gets one kJob reply each (a job index, or -1: no more work);
// when all its threads are done it sends kBye. Rank 0 hands out jobs in request order (dynamic
// scheduling).
#pragma once

#include <string>

namespace snake::io {

/// What one job (a case's repeat) produced, as rank 0 records it.
struct JobOutput {
  long job = -1;
  std::string cells;  // the outcome cells of results.csv (io::outcome_cells)
  double wall_seconds = 0.0;
  bool interrupted = false;  // not a result: the job runs again next time
  int rank = 0;
};

/// A job's output as a message, and back (false for a malformed message).
std::string encode_job_output(const JobOutput& o);
bool decode_job_output(const std::string& s, JobOutput& o);

class SweepTransport {
 public:
  enum Tag : int { kRequest = 1, kBye = 2, kJob = 3 };
  virtual ~SweepTransport() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// Rank 0: a pending message from any rank, without waiting. `tag` is kRequest or kBye.
  virtual bool poll(int& source, int& tag, std::string& payload) = 0;
  /// Rank 0: the reply to a request.
  virtual void send_job(int dest, long job) = 0;
  /// Worker ranks: a message to rank 0.
  virtual void send(int tag, const std::string& payload) = 0;
  /// Worker ranks: waits for the reply to the last request.
  virtual long wait_job() = 0;
  /// Ends every rank at once with `code` (ranks may be gone: nothing waits for them).
  virtual void abort(int code) = 0;
};

/// One process and its threads: rank 0 of 1, never a message.
class LocalTransport final : public SweepTransport {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  bool poll(int&, int&, std::string&) override { return false; }
  void send_job(int, long) override {}
  void send(int, const std::string&) override {}
  long wait_job() override { return -1; }
  void abort(int) override {}
};

}  // namespace snake::io
