#include "scene/gait_table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "base/input_file.hpp"
#include "scene/scene_limits.hpp"

namespace snake::io {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

struct Field {
  std::string text;
  int column = 1;  // 1-based column of its first character
};

std::vector<Field> split(const std::string& line) {
  std::vector<Field> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    out.push_back({line.substr(start, end - start), static_cast<int>(start) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const std::size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

bool parse_number(const std::string& text, double& x) {
  const std::string s = trim(text);
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  x = std::strtod(s.c_str(), &end);
  // ERANGE with a finite result is an underflow (1e-320, a subnormal): a number; an overflow
  // is inf.
  return end == s.c_str() + s.size() && std::isfinite(x);
}

}  // namespace

bool load_gait_table(const std::string& path, const std::string& name, int n_joints,
                     GaitParams& gait, std::string& error) {
  auto fail = [&](int line, int column, const std::string& message) {
    error = name + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
    return false;
  };
  // A regular file within the scene files' limit (a FIFO blocked, an 8 GB file was read).
  std::string text;
  if (!read_input_file(path, {kMaxSceneFileBytes, "gait tables"}, text, error)) {
    error = name + ": " + error;
    return false;
  }
  std::istringstream in(text);
  const std::size_t width = 1 + 2 * static_cast<std::size_t>(n_joints);
  std::vector<std::string> expected{"t"};
  for (int j = 1; j <= n_joints; ++j) expected.push_back("alpha_h_" + std::to_string(j));
  for (int j = 1; j <= n_joints; ++j) expected.push_back("alpha_v_" + std::to_string(j));
  gait.table_t.clear();
  gait.table_values.clear();
  std::string line;
  int line_no = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const std::vector<Field> f = split(line);
    const int end_column = static_cast<int>(line.size()) + 1;
    if (!header) {
      for (std::size_t k = 0; k < expected.size(); ++k) {
        if (k >= f.size())
          return fail(line_no, end_column,
                      "header has " + std::to_string(f.size()) + " columns, expected " +
                          std::to_string(width) + " (t, alpha_h_1..alpha_h_" +
                          std::to_string(n_joints) + ", alpha_v_1..alpha_v_" +
                          std::to_string(n_joints) + ")");
        if (trim(f[k].text) != expected[k])
          return fail(line_no, f[k].column,
                      "header column " + std::to_string(k + 1) + " is \"" + trim(f[k].text) +
                          "\", expected \"" + expected[k] + "\"");
      }
      if (f.size() > width)
        return fail(line_no, f[width].column,
                    "header has " + std::to_string(f.size()) + " columns, expected " +
                        std::to_string(width));
      header = true;
      continue;
    }
    if (f.size() < width)
      return fail(
          line_no, end_column,
          "too few columns: " + std::to_string(f.size()) + ", expected " + std::to_string(width));
    if (f.size() > width)
      return fail(
          line_no, f[width].column,
          "too many columns: " + std::to_string(f.size()) + ", expected " + std::to_string(width));
    for (std::size_t k = 0; k < width; ++k) {
      double x = 0.0;
      if (!parse_number(f[k].text, x))
        return fail(line_no, f[k].column, "not a finite number: \"" + trim(f[k].text) + "\"");
      if (k == 0) {
        if (!gait.table_t.empty() && !(x > gait.table_t.back()))
          return fail(line_no, f[0].column, "t must increase from row to row");
        gait.table_t.push_back(x);
      } else {
        gait.table_values.push_back(x * kDegToRad);
      }
    }
  }
  if (!header) return fail(1, 1, "empty file (expected a header row)");
  if (gait.table_t.empty()) return fail(line_no + 1, 1, "no data rows");
  return true;
}

}  // namespace snake::io
