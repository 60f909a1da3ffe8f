// Progress of a sweep over its runs: a bar redrawn in place on a terminal, else a plain line
// at every 10 % of the runs (or after 10 s of wall time), with the ETA from this session's
// pace.
//   [##########--------------------]  16/48 runs  1 failed  elapsed 12.0 s  ETA 24.0 s
#pragma once

#include <unistd.h>

#include <cstdio>
#include <string>

#include "apps/progress.hpp"

namespace snake::app {

class SweepProgress {
 public:
  SweepProgress(long total, long already, bool enabled)
      : total_(total),
        already_(already),
        enabled_(enabled),
        bar_(enabled && isatty(fileno(stderr))) {}

  void update(long done, long failed, double wall, bool force = false) {
    if (!enabled_) return;
    const long pct = total_ > 0 ? 10 * done / total_ : 10;
    if (done == last_done_ && (!bar_ || !force)) return;  // nothing new to say
    if (bar_) {
      if (!force && wall - last_ < 0.1 && done != total_) return;
    } else if (!force && pct == last_decile_ && wall - last_ < 10.0) {
      return;
    }
    last_done_ = done;
    last_ = wall;
    last_decile_ = pct;
    char eta[32] = "--", el[32];
    const long ran = done - already_;
    if (ran > 0 && done < total_)
      io::format_duration(wall / static_cast<double>(ran) * static_cast<double>(total_ - done), eta,
                          sizeof eta);
    else if (done >= total_)
      std::snprintf(eta, sizeof eta, "0 s");
    io::format_duration(wall, el, sizeof el);
    char line[256];
    int n = 0;
    if (bar_) {
      constexpr int kWidth = 30;
      const int fill = total_ > 0 ? static_cast<int>(kWidth * done / total_) : kWidth;
      n = std::snprintf(line, sizeof line, "\r[%s%s]",
                        std::string(static_cast<size_t>(fill), '#').c_str(),
                        std::string(static_cast<size_t>(kWidth - fill), '-').c_str());
    } else {
      n = std::snprintf(line, sizeof line, "sweep");
    }
    n += std::snprintf(line + n, sizeof line - static_cast<size_t>(n),
                       "  %ld/%ld runs  %ld failed or invalid  elapsed %s  ETA %s", done, total_,
                       failed, el, eta);
    std::fprintf(stderr, "%s%s", line, bar_ ? "   " : "\n");
    std::fflush(stderr);
    drawn_ = bar_;
  }
  void finish() {
    if (drawn_) std::fputc('\n', stderr);
    drawn_ = false;
  }
  ~SweepProgress() { finish(); }

 private:
  long total_, already_;
  bool enabled_, bar_;
  double last_ = -1e9;
  long last_decile_ = -1;
  long last_done_ = -1;
  bool drawn_ = false;
};

}  // namespace snake::app
