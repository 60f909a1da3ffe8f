#include "sweep/sweep_transport.hpp"

#include <cstdio>
#include <cstdlib>

namespace snake::io {

// "job\nwall_seconds\ninterrupted\nrank\n" then the cells.
std::string encode_job_output(const JobOutput& o) {
  char head[96];
  std::snprintf(head, sizeof head, "%ld\n%.17g\n%d\n%d\n", o.job, o.wall_seconds,
                o.interrupted ? 1 : 0, o.rank);
  return head + o.cells;
}

bool decode_job_output(const std::string& s, JobOutput& o) {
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

}  // namespace snake::io
