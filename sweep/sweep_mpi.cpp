#include "sweep/sweep_mpi.hpp"

#include <chrono>
#include <cstdlib>
#include <thread>
#include <vector>

#ifdef SNAKESIM_HAVE_MPI
#include <mpi.h>
#endif
#ifdef SNAKESIM_MPI_PLUGIN
#include "base/plugin.hpp"
#endif

// Built twice when CMake finds MPI (sweep/sweep_mpi.hpp): the plugin's calls with
// SNAKESIM_HAVE_MPI, the transport that loads the plugin with SNAKESIM_MPI_PLUGIN.

namespace snake::io::mpi {

namespace {
int env_int(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return -1;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return *end == '\0' && x >= 0 && x < 1 << 30 ? static_cast<int>(x) : -1;
}
}  // namespace

int launcher_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const int n = env_int(name);
    if (n > 0) return n;
  }
  // srun (any --mpi plugin) says how many tasks its step started; a batch script alone has
  // no step, so it is not mistaken for a parallel launch.
  const int n = env_int("SLURM_STEP_NUM_TASKS");
  if (n > 0 && env_int("SLURM_PROCID") >= 0) return n;
  return env_int("PMIX_RANK") >= 0 ? 1 : 0;  // PMIx launcher, size known after MPI_Init
}

int launcher_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "SLURM_PROCID", "PMIX_RANK"}) {
    const int r = env_int(name);
    if (r >= 0) return r;
  }
  return 0;
}

namespace {
constexpr int kJob = SweepTransport::kJob;
// The plugin's functions.
struct MpiPlugin {
  bool (*init)(int& rank, int& size, std::string& error);
  void (*finalize)();
  void (*abort)(int code);
  bool (*poll)(int& source, int& tag, std::string& payload);
  void (*send_job)(int dest, long job);
  void (*send)(int tag, const std::string& payload);
  long (*wait_job)();
};
}  // namespace

#ifdef SNAKESIM_HAVE_MPI

bool built_with_mpi() { return true; }

bool init(int& rank, int& size, std::string& error) {
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    error = "MPI_Init_thread failed";
    return false;
  }
  if (provided < MPI_THREAD_FUNNELED) {
    error = "the MPI library does not support threads (MPI_THREAD_FUNNELED)";
    MPI_Finalize();
    return false;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return true;
}

void finalize() { MPI_Finalize(); }

void abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

bool poll(int& source, int& tag, std::string& payload) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&st, MPI_CHAR, &count);
  std::vector<char> buf(static_cast<size_t>(count) + 1);
  MPI_Recv(buf.data(), count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  source = st.MPI_SOURCE;
  tag = st.MPI_TAG;
  payload.assign(buf.data(), static_cast<size_t>(count));
  return true;
}

void send_job(int dest, long job) {
  long long j = job;
  MPI_Send(&j, 1, MPI_LONG_LONG, dest, kJob, MPI_COMM_WORLD);
}

void send(int tag, const std::string& payload) {
  MPI_Send(payload.data(), static_cast<int>(payload.size()), MPI_CHAR, 0, tag, MPI_COMM_WORLD);
}

long wait_job() {
  long long j = -1;
  MPI_Request req;
  MPI_Irecv(&j, 1, MPI_LONG_LONG, 0, kJob, MPI_COMM_WORLD, &req);
  int done = 0;
  auto pause = std::chrono::microseconds(20);
  while (true) {
    MPI_Test(&req, &done, MPI_STATUS_IGNORE);
    if (done) break;
    std::this_thread::sleep_for(pause);
    if (pause < std::chrono::microseconds(500)) pause *= 2;
  }
  return static_cast<long>(j);
}

}  // namespace snake::io::mpi

extern "C" __attribute__((visibility("default"))) const snake::io::mpi::MpiPlugin*
snakesim_mpi_plugin_v1() {
  using namespace snake::io::mpi;
  static const MpiPlugin api{&init, &finalize, &abort, &poll, &send_job, &send, &wait_job};
  return &api;
}

namespace snake::io::mpi {

#elif defined(SNAKESIM_MPI_PLUGIN)  // the command line: MPI from the plugin

bool built_with_mpi() { return true; }

namespace {

class MpiTransport final : public SweepTransport {
 public:
  MpiTransport(const MpiPlugin* p, int rank, int size) : p_(p), rank_(rank), size_(size) {}
  ~MpiTransport() override { p_->finalize(); }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  bool poll(int& source, int& tag, std::string& payload) override {
    return p_->poll(source, tag, payload);
  }
  void send_job(int dest, long job) override { p_->send_job(dest, job); }
  void send(int tag, const std::string& payload) override { p_->send(tag, payload); }
  long wait_job() override { return p_->wait_job(); }
  void abort(int code) override { p_->abort(code); }

 private:
  const MpiPlugin* p_;
  int rank_, size_;
};

}  // namespace

std::unique_ptr<SweepTransport> start_mpi(std::string& error) {
  void* entry = plugin_symbol("mpi", "snakesim_mpi_plugin_v1", error);
  if (entry == nullptr) return nullptr;
  const auto* p = reinterpret_cast<const MpiPlugin* (*)()>(entry)();
  int rank = 0, size = 1;
  if (!p->init(rank, size, error)) return nullptr;
  return std::make_unique<MpiTransport>(p, rank, size);
}

#else  // built without MPI

bool built_with_mpi() { return false; }
std::unique_ptr<SweepTransport> start_mpi(std::string& error) {
  error = "this snakesim was built without MPI";
  return nullptr;
}

#endif

}  // namespace snake::io::mpi
