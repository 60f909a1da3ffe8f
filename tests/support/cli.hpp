// Helpers of the end-to-end tests that spawn the built snakesim (SNAKESIM_EXE): processes and
// their output, temp folders, CSV and JSON reading, the checks every run folder must pass.
// Shared by tests/cli_test.cpp, cli_frames_test.cpp and cli_help_test.cpp.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/files.hpp"
#include "tests/support/process.hpp"
#include "tests/test_temp_dir.hpp"

namespace snake::test::cli {

namespace fs = std::filesystem;
using nlohmann::json;

inline const std::string kExe = SNAKESIM_EXE;
inline const std::string kScenes = std::string(SNAKESIM_ASSETS) + "/scenes";

// ---- helpers: temp folders, files, processes -------------------------------------------

using snake::test::TempDir;

using snake::test::environment;
using snake::test::read_file;
using snake::test::spawn_process;
using snake::test::SpawnOptions;
using snake::test::wait_code;
using snake::test::wait_for;

using snake::test::Csv;
using snake::test::csv_fields;
using snake::test::read_csv;
using snake::test::split;

// Lines of a text file; a final newline does not make an empty last line.
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> l = split(text, '\n');
  if (!l.empty() && l.back().empty()) l.pop_back();
  return l;
}

struct Proc {
  int code = -1;  // exit status, or 128 + signal when killed
  std::string out, err;
};

// Starts snakesim with `args`, stdout and stderr to files, stdin from /dev/null; `extra_env`
// entries NAME=VALUE are appended to an existing NAME (tests/support/process.hpp).
inline pid_t spawn(const std::vector<std::string>& args, const std::string& out_file,
                   const std::string& err_file, const std::vector<std::string>& extra_env = {}) {
  SpawnOptions o;
  o.env = environment(extra_env);
  o.err_file = err_file;
  return spawn_process(kExe, args, out_file, o);
}

// Runs snakesim to completion. Its stdout/stderr go to files in a folder of their own, so
// they never land in an output folder under test.
inline Proc run(const std::vector<std::string>& args,
                const std::vector<std::string>& extra_env = {}) {
  static TempDir io_dir;
  static int counter = 0;
  const std::string base = io_dir.file("p" + std::to_string(counter++));
  Proc p;
  p.code = wait_code(spawn(args, base + ".out", base + ".err", extra_env));
  p.out = read_file(base + ".out");
  p.err = read_file(base + ".err");
  return p;
}

inline std::string describe(const Proc& p) {
  return "exit " + std::to_string(p.code) + "\n--- stdout:\n" + p.out + "--- stderr:\n" + p.err;
}

inline std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

inline std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += "  " + x + "\n";
  return s;
}

// ---- helpers: the output files ---------------------------------------------------------

inline std::string trajectory_header(int n) {
  std::string h = "t,x_cg,y_cg,z_cg";
  for (int i = 1; i <= n; ++i) {
    const std::string k = std::to_string(i);
    h += ",x_" + k + ",y_" + k + ",z_" + k + ",e0_" + k + ",e1_" + k + ",e2_" + k + ",e3_" + k;
  }
  return h;
}

inline double num(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  EXPECT_TRUE(!s.empty() && end == s.c_str() + s.size()) << "not a number: \"" << s << "\"";
  return v;
}

// A number written as "%.17g" prints as itself again, and reads back to the same double.
inline bool is_full_precision(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) return false;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return s == buf;
}

inline int significant_digits(const std::string& s) {
  int d = 0;
  bool leading = true;
  for (char c : s) {
    if (c == 'e' || c == 'E') break;
    if (c < '0' || c > '9') continue;
    if (leading && c == '0') continue;
    leading = false;
    ++d;
  }
  return d;
}

// Every trajectory row has the header's column count and numbers only; t rises strictly.
inline void expect_complete_rows(const Csv& c, int n) {
  const size_t cols = 4 + 7 * static_cast<size_t>(n);
  double t_prev = -1.0;
  for (size_t r = 0; r < c.rows.size(); ++r) {
    ASSERT_EQ(c.rows[r].size(), cols) << "row " << r + 1;
    for (const std::string& v : c.rows[r]) {
      ASSERT_TRUE(is_full_precision(v)) << "row " << r + 1 << ": \"" << v << "\"";
      ASSERT_TRUE(std::isfinite(num(v))) << "row " << r + 1;
    }
    const double t = num(c.rows[r][0]);
    ASSERT_GT(t, t_prev) << "row " << r + 1;
    t_prev = t;
  }
}

inline json read_json(const std::string& path) {
  const std::string text = read_file(path);
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  EXPECT_FALSE(j.is_discarded()) << path << " is not JSON:\n" << text;
  return j;
}

// The files a run writes, and nothing half written beside them.
inline void expect_no_temporaries(const fs::path& dir) {
  for (const std::string& f : files_in(dir)) {
    EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;
    EXPECT_EQ(f.find(".part-"), std::string::npos) << f;
  }
}

}  // namespace snake::test::cli
