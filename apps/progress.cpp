#include "apps/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>

namespace snake::io {

std::size_t format_duration(double seconds, char* buf, std::size_t size) {
  if (size == 0) return 0;
  int n = 0;
  if (!std::isfinite(seconds) || seconds < 0) {
    n = std::snprintf(buf, size, "--");
  } else if (seconds < 59.95) {  // would not round to "60.0 s"
    n = std::snprintf(buf, size, "%.1f s", seconds);
  } else if (seconds < 3599.5) {
    const long long s = std::llround(seconds);
    n = std::snprintf(buf, size, "%lld min %02lld s", s / 60, s % 60);
  } else {
    const long long m = std::llround(std::min(seconds, 1e15) / 60.0);
    n = std::snprintf(buf, size, "%lld h %02lld min", m / 60, m % 60);
  }
  if (n < 0) n = 0;
  return std::min(static_cast<std::size_t>(n), size - 1);
}

std::string format_duration(double seconds) {
  char buf[64];
  const std::size_t n = format_duration(seconds, buf, sizeof buf);
  return std::string(buf, n);
}

Progress::Progress(double total_sim_seconds, std::FILE* out, ProgressMode mode)
    : total_(total_sim_seconds), out_(out), mode_(mode) {
  if (out_ == nullptr) mode_ = ProgressMode::Quiet;
  if (mode_ == ProgressMode::Auto) {
    mode_ = ::isatty(::fileno(out_)) ? ProgressMode::Bar : ProgressMode::Plain;
  }
  line_[0] = '\0';
}

Progress::~Progress() {
  if (mode_ == ProgressMode::Bar && drawn_ && !finished_) {
    std::fputc('\n', out_);
    std::fflush(out_);
  }
}

std::size_t Progress::append(std::size_t at, const char* fmt, ...) {
  if (at >= sizeof line_ - 1) return at;
  std::va_list args;
  va_start(args, fmt);
  const int n = std::vsnprintf(line_ + at, sizeof line_ - at, fmt, args);
  va_end(args);
  if (n < 0) return at;
  return std::min(at + static_cast<std::size_t>(n), sizeof line_ - 1);
}

std::size_t Progress::append_status(std::size_t at, bool with_wall) {
  at = append(at, "t = %.2f/%.2f s  ", t_, total_);
  if (with_wall) {
    char w[32];
    format_duration(wall_, w, sizeof w);
    at = append(at, "wall %s  ", w);
  }
  if (wall_ > 0 && t_ > 0) {
    at = append(at, "%.2fx real time  ETA ", t_ / wall_);
    const double left = std::max(0.0, total_ - t_) * wall_ / t_;
    char d[32];
    format_duration(left, d, sizeof d);
    at = append(at, "%s", d);
  } else {
    at = append(at, "--x real time  ETA --");
  }
  return at;
}

void Progress::write(std::size_t n) {
  std::fwrite(line_, 1, n, out_);
  std::fflush(out_);
}

void Progress::draw_bar() {
  const double frac = total_ > 0 ? std::clamp(t_ / total_, 0.0, 1.0) : 1.0;
  const int filled = static_cast<int>(std::floor(frac * kBarWidth + 1e-9));
  std::size_t n = append(0, "\r[");
  for (int i = 0; i < kBarWidth && n < sizeof line_ - 1; ++i) line_[n++] = i < filled ? '#' : '-';
  line_[n] = '\0';
  n = append(n, "] %5.1f%%  ", 100.0 * frac);
  n = append_status(n, false);
  const std::size_t len = n;
  while (n < last_len_ && n < sizeof line_ - 1) line_[n++] = ' ';  // blank a longer old line
  last_len_ = len;
  write(n);
  drawn_ = true;
  last_draw_wall_ = wall_;
}

void Progress::print_plain() {
  const double frac = total_ > 0 ? std::clamp(t_ / total_, 0.0, 1.0) : 1.0;
  std::size_t n = append(0, "progress %3d%%  ", static_cast<int>(std::floor(100.0 * frac + 1e-9)));
  n = append_status(n, true);
  n = append(n, "\n");
  write(n);
  last_draw_wall_ = wall_;
}

void Progress::update(double t_sim, double wall_seconds) {
  if (mode_ == ProgressMode::Quiet || finished_) return;
  t_ = t_sim;
  wall_ = wall_seconds;
  const bool first = !any_update_;
  any_update_ = true;
  if (mode_ == ProgressMode::Bar) {
    if (first || wall_ - last_draw_wall_ >= kRedrawSeconds) draw_bar();
    return;
  }
  const double frac = total_ > 0 ? std::clamp(t_ / total_, 0.0, 1.0) : 1.0;
  const int decile = static_cast<int>(std::floor(10.0 * frac + 1e-9));
  if (decile > last_decile_) {
    last_decile_ = decile;
    print_plain();
  } else if (wall_ - last_draw_wall_ >= kPlainSeconds) {
    print_plain();
  }
}

void Progress::finish(double t_sim, double wall_seconds) {
  if (mode_ == ProgressMode::Quiet || finished_) return;
  t_ = t_sim;
  wall_ = wall_seconds;
  any_update_ = true;
  finish();
}

void Progress::finish() {
  if (mode_ == ProgressMode::Quiet || finished_) return;
  finished_ = true;
  std::size_t n = 0;
  if (mode_ == ProgressMode::Bar) {
    if (any_update_) draw_bar();
    n = append(0, "\n");
  }
  if (any_update_) {
    char d[32];
    format_duration(wall_, d, sizeof d);
    n = append(n, "done: %.2f s simulated in %s", t_, d);
    n = wall_ > 0 ? append(n, " (%.2fx real time)\n", t_ / wall_) : append(n, "\n");
  }
  if (n > 0) write(n);
}

}  // namespace snake::io
