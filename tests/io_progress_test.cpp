// Terminal progress (apps/progress.hpp): formatting helpers and the output of each mode for
// known update sequences, written to a temporary file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/progress.hpp"

using snake::io::format_duration;
using snake::io::Progress;
using snake::io::ProgressMode;

namespace {

// Everything written to a tmpfile() stream so far.
std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, n);
  return s;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (std::size_t end; (end = s.find('\n', begin)) != std::string::npos; begin = end + 1) {
    out.push_back(s.substr(begin, end - begin));
  }
  if (begin < s.size()) out.push_back(s.substr(begin));
  return out;
}

}  // namespace

TEST(ProgressFormat, Durations) {
  struct Case {
    double seconds;
    const char* text;
  };
  const Case cases[] = {
      {-1.0, "--"},
      {NAN, "--"},
      {INFINITY, "--"},
      {0.0, "0.0 s"},
      {4.24, "4.2 s"},
      {59.94, "59.9 s"},
      {59.96, "1 min 00 s"},
      {125.4, "2 min 05 s"},
      {3599.4, "59 min 59 s"},
      {3600.0, "1 h 00 min"},
      {11220.0, "3 h 07 min"},
      {90000.0, "25 h 00 min"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(format_duration(c.seconds), c.text) << "seconds = " << c.seconds;
  }
  char small[6];
  EXPECT_EQ(format_duration(125.4, small, sizeof small), 5u);  // truncated, NUL-terminated
  EXPECT_EQ(std::string(small), "2 min");
}

TEST(ProgressPlain, LinesAtEveryTenPercent) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p(20.0, f, ProgressMode::Auto);  // a file is not a terminal
    EXPECT_EQ(p.mode(), ProgressMode::Plain);
    // Twice real time: t = 0, 0.5, ..., 20 s at wall = t / 2.
    for (int k = 0; k <= 40; ++k) p.update(0.5 * k, 0.25 * k);
    p.finish();
    p.finish();            // idempotent
    p.update(30.0, 20.0);  // ignored after finish
  }
  const auto lines = split_lines(contents(f));
  std::fclose(f);
  ASSERT_EQ(lines.size(), 11u);
  EXPECT_EQ(lines[0], "progress  10%  t = 2.00/20.00 s  wall 1.0 s  2.00x real time  ETA 9.0 s");
  EXPECT_EQ(lines[4], "progress  50%  t = 10.00/20.00 s  wall 5.0 s  2.00x real time  ETA 5.0 s");
  EXPECT_EQ(lines[9], "progress 100%  t = 20.00/20.00 s  wall 10.0 s  2.00x real time  ETA 0.0 s");
  EXPECT_EQ(lines[10], "done: 20.00 s simulated in 10.0 s (2.00x real time)");
}

TEST(ProgressPlain, LineAfterFiveWallSeconds) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p(100.0, f, ProgressMode::Plain);
    p.update(0.0, 0.0);
    p.update(0.5, 4.9);    // under 10 % and under 5 s: nothing
    p.update(1.0, 6.0);    // 5 s of wall time since the start: a line
    p.update(1.5, 10.0);   // 4 s since that line: nothing
    p.update(2.0, 11.0);   // 5 s: a line
    p.update(10.0, 12.0);  // 10 %: a line
  }                        // no finish(): a plain run ends without a "done" line
  const auto lines = split_lines(contents(f));
  std::fclose(f);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "progress   1%  t = 1.00/100.00 s  wall 6.0 s  0.17x real time  ETA 9 min 54 s");
  EXPECT_EQ(lines[1].substr(0, 30), "progress   2%  t = 2.00/100.00");
  EXPECT_EQ(lines[2].substr(0, 14), "progress  10% ");
}

TEST(ProgressQuiet, WritesNothing) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p(10.0, f, ProgressMode::Quiet);
    for (int k = 0; k <= 100; ++k) p.update(0.1 * k, 0.1 * k);
    p.finish();
  }
  EXPECT_EQ(contents(f), "");
  std::fclose(f);
  Progress none(10.0, nullptr, ProgressMode::Bar);  // no stream: quiet
  EXPECT_EQ(none.mode(), ProgressMode::Quiet);
  none.update(1.0, 1.0);
  none.finish();
}

TEST(ProgressBar, RedrawsAtMostTenTimesASecond) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p(10.0, f, ProgressMode::Bar);
    const double walls[] = {0.0, 0.05, 0.1, 0.12, 0.15, 0.3};
    for (double w : walls) p.update(w * 10.0, w);  // draws at wall 0, 0.1, 0.3
    p.finish(10.0, 1.0);
  }
  const std::string s = contents(f);
  std::fclose(f);
  int redraws = 0;
  for (char c : s) redraws += c == '\r';
  EXPECT_EQ(redraws, 4);  // three updates and the final state
  const auto lines = split_lines(s);
  ASSERT_EQ(lines.size(), 2u);
  const std::string last = lines[0].substr(lines[0].rfind('\r'));
  EXPECT_EQ(last,
            "\r[##############################] 100.0%  t = 10.00/10.00 s  10.00x real time  "
            "ETA 0.0 s");
  EXPECT_EQ(lines[1], "done: 10.00 s simulated in 1.0 s (10.00x real time)");
  // The first bar: nothing simulated yet.
  EXPECT_EQ(s.substr(0, s.find('\r', 1)),
            "\r[------------------------------]   0.0%  t = 0.00/10.00 s  --x real time  ETA --");
  // Bar at 30 %: 9 of 30 characters filled.
  EXPECT_NE(s.find("\r[#########---------------------]  30.0%"), std::string::npos) << s;
}

TEST(ProgressBar, DestructorEndsTheLine) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p(10.0, f, ProgressMode::Bar);
    p.update(1.0, 1.0);
  }
  const std::string s = contents(f);
  std::fclose(f);
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.back(), '\n');
  EXPECT_EQ(s.find("done"), std::string::npos);
}
