// File helpers shared by the tests.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sweep/sweep_results.hpp"

namespace snake::test {

/// The whole file as bytes ("" when it cannot be opened).
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The file's first line, without its newline ("" when it cannot be opened).
inline std::string first_line(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string l;
  std::getline(in, l);
  return l;
}

/// `s` cut at every `sep` (an empty string gives one empty field).
inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

/// The fields of one CSV line, read by the product's reader (quoted fields included).
inline std::vector<std::string> csv_fields(const std::string& line) {
  return snake::io::split_csv(line);
}

/// A CSV file read whole: its header line, the header's fields and every row's fields.
struct Csv {
  std::string header_line;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// The index of column `name` (a test failure and 0 when there is none).
  int col(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<int>(k);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

inline Csv read_csv(const std::filesystem::path& path) {
  Csv c;
  std::ifstream in(path);
  std::string line;
  if (std::getline(in, line)) {
    c.header_line = line;
    c.header = csv_fields(line);
  }
  while (std::getline(in, line)) c.rows.push_back(csv_fields(line));
  return c;
}

/// The numbers of the last row of CSV text (empty when it has no row).
inline std::vector<double> last_row_numbers(const std::string& csv) {
  std::vector<double> v;
  const std::size_t end = csv.find_last_not_of('\n');
  if (end == std::string::npos) return v;
  const std::size_t nl = csv.rfind('\n', end);
  const std::size_t begin = nl == std::string::npos ? 0 : nl + 1;
  for (const std::string& x : csv_fields(csv.substr(begin, end + 1 - begin)))
    v.push_back(std::strtod(x.c_str(), nullptr));
  return v;
}

}  // namespace snake::test
