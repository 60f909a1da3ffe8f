// Progress of a run on the terminal: a bar redrawn in place when the stream is a terminal,
// plain lines (every 10 % of the simulated time or 5 s of wall time) when it is not (logs,
// CI), or nothing. The caller passes the simulated time and the wall time it measured, so
// the output is a pure function of the update sequence (and testable).
//
//   bar:   [#########---------------------]  30.0%  t = 6.00/20.00 s  1.50x real time  ETA 9.3 s
//   plain: progress  30%  t = 6.00/20.00 s  wall 4.0 s  1.50x real time  ETA 9.3 s
//   end:   done: 20.00 s simulated in 13.3 s (1.50x real time)
//
// update() does not allocate: lines are formatted into a fixed buffer and written with fwrite.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace snake::io {

enum class ProgressMode {
  Auto,   // Bar when the stream is a terminal (isatty), else Plain
  Bar,    // one line redrawn with '\r', at most 10 times a wall-clock second
  Plain,  // a line at every 10 % of the simulated time, or after 5 s of wall time
  Quiet,  // nothing
};

class Progress {
 public:
  static constexpr double kRedrawSeconds = 0.1;  // bar: least wall time between redraws [s]
  static constexpr double kPlainSeconds = 5.0;   // plain: most wall time between lines [s]
  static constexpr int kBarWidth = 30;           // bar: characters between the brackets

  /// `total_sim_seconds` [s] is the simulated time at the end of the run (> 0 for
  /// meaningful percentages); `out` is not owned (stderr usually).
  Progress(double total_sim_seconds, std::FILE* out, ProgressMode mode = ProgressMode::Auto);
  ~Progress();  // a bar still on screen gets its line ended
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Reports that the run reached simulated time `t_sim` [s] after `wall_seconds` [s] of
  /// wall-clock time since it began. Cheap when nothing is drawn; call it every step.
  void update(double t_sim, double wall_seconds);
  /// Ends the output: bar mode draws the last state and a newline; plain and bar modes then
  /// write the "done" line. Uses the last update's values; idempotent.
  void finish();
  /// The same after a last update(t_sim, wall_seconds).
  void finish(double t_sim, double wall_seconds);

  /// The mode in use: Bar, Plain or Quiet (Auto resolved at construction).
  ProgressMode mode() const { return mode_; }

 private:
  void draw_bar();
  void print_plain();
  // Formats into line_ (appending at `at`), never past its end; returns the new length.
  std::size_t append(std::size_t at, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
  // "t = a/b s  [wall w  ]f real time  ETA d"
  std::size_t append_status(std::size_t at, bool with_wall);
  void write(std::size_t n);

  double total_;
  std::FILE* out_;
  ProgressMode mode_;
  double t_ = 0.0, wall_ = 0.0;  // last update
  double last_draw_wall_ = 0.0;  // bar: wall time of the last redraw; plain: of the last line
  bool drawn_ = false;           // bar: a bar is on the current line
  bool any_update_ = false;
  int last_decile_ = 0;  // plain: the last 10 % mark printed
  bool finished_ = false;
  std::size_t last_len_ = 0;  // bar: length of the last bar line (to blank leftovers)
  char line_[320];
};

/// Wall or simulated time for humans: "--" (negative, NaN or infinite), "4.2 s" (under a
/// minute, one decimal), "2 min 05 s" (under an hour), "3 h 07 min". Deterministic.
std::string format_duration(double seconds);
/// The same into `buf` (always NUL-terminated); returns the length written. No allocation.
std::size_t format_duration(double seconds, char* buf, std::size_t size);

}  // namespace snake::io
