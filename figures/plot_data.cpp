#include "figures/plot_data.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <tuple>

#include "base/input_file.hpp"

namespace snake::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

void split_fields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t begin = 0;
  while (true) {
    std::size_t end = line.find(',', begin);
    if (end == std::string_view::npos) {
      fields.push_back(trim(line.substr(begin)));
      return;
    }
    fields.push_back(trim(line.substr(begin, end - begin)));
    begin = end + 1;
  }
}

bool parse_double(std::string_view s, double& v) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  // nan and inf are no sample of a run (a run stops before a non-finite state).
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(v);
}

bool parse_int(std::string_view s, int& v) {
  if (s.empty()) return false;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && ptr == s.data() + s.size();
}

// What `plot` reads whole: a run's CSVs up to 2 GB (10^6 trajectory rows of the paper's snake
// are 1.7 GB); an 8 GB file is refused by its size, not read until bad_alloc.
const InputLimit kPlotInputLimit{std::uintmax_t{2} << 30, "the CSVs that plot reads"};

// A CSV file read whole, split into lines; the header is the first non-empty line.
struct CsvFile {
  std::string path;
  std::string text;
  std::vector<std::string_view> lines;  // into text
  std::vector<std::string> header;
  std::size_t header_line = 0;  // index into lines

  int column(const std::string& name) const {
    auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
};

bool read_csv(const std::string& path, CsvFile& csv, std::string& error) {
  csv.path = path;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    error = path + ": no such file";
    return false;
  }
  if (!read_input_file(path, kPlotInputLimit, csv.text, error)) {
    error = path + ": " + error;
    return false;
  }
  std::string_view all(csv.text);
  std::size_t begin = 0;
  while (begin < all.size()) {
    std::size_t end = all.find('\n', begin);
    if (end == std::string_view::npos) end = all.size();
    csv.lines.push_back(all.substr(begin, end - begin));
    begin = end + 1;
  }
  std::size_t i = 0;
  while (i < csv.lines.size() && trim(csv.lines[i]).empty()) ++i;
  if (i == csv.lines.size()) {
    error = path + ": empty file (no header row)";
    return false;
  }
  csv.header_line = i;
  std::vector<std::string_view> fields;
  split_fields(csv.lines[i], fields);
  for (auto f : fields) csv.header.emplace_back(f);
  return true;
}

std::string where(const CsvFile& csv, std::size_t line_index) {
  return csv.path + ":" + std::to_string(line_index + 1);
}

// Line `i`'s fields; false with `error` naming the line when their count is not the header's.
bool split_row(const CsvFile& csv, std::size_t i, std::vector<std::string_view>& fields,
               std::string& error) {
  split_fields(csv.lines[i], fields);
  if (fields.size() == csv.header.size()) return true;
  error = where(csv, i) + ": expected " + std::to_string(csv.header.size()) +
          " fields as in the header, found " + std::to_string(fields.size());
  return false;
}

int target_order(const std::string& target) {
  if (target == "ground_rear") return -2;
  if (target == "ground_front") return -1;
  return obstacle_number(target);
}

bool known_kind(std::string_view k) {
  return k == "contact_close" || k == "contact_open" || k == "stick" || k == "slip" ||
         k == "impact";
}

}  // namespace

bool read_cg_series(const std::string& trajectory_csv, CgSeries& out, std::string& error) {
  out = CgSeries{};
  CsvFile csv;
  if (!read_csv(trajectory_csv, csv, error)) return false;
  const int ct = csv.column("t"), cx = csv.column("x_cg"), cy = csv.column("y_cg");
  const int cz = csv.column("z_cg");
  for (auto [c, name] : {std::pair{ct, "t"}, std::pair{cx, "x_cg"}, std::pair{cy, "y_cg"}}) {
    if (c < 0) {
      error = trajectory_csv + ": no column '" + name + "' in the header";
      return false;
    }
  }
  while (csv.column("x_" + std::to_string(out.n_links + 1)) >= 0) ++out.n_links;

  std::vector<std::string_view> fields;
  for (std::size_t i = csv.header_line + 1; i < csv.lines.size(); ++i) {
    if (trim(csv.lines[i]).empty()) continue;
    if (!split_row(csv, i, fields, error)) return false;
    double t = 0, x = 0, y = 0, z = 0;
    for (auto [c, v, name] : {std::tuple{ct, &t, "t"}, std::tuple{cx, &x, "x_cg"},
                              std::tuple{cy, &y, "y_cg"}, std::tuple{cz, &z, "z_cg"}}) {
      if (c < 0) continue;
      if (!parse_double(fields[static_cast<std::size_t>(c)], *v)) {
        error = where(csv, i) + ": column '" + name + "': not a number: '" +
                std::string(fields[static_cast<std::size_t>(c)]) + "'";
        return false;
      }
    }
    out.t.push_back(t);
    out.x_cg.push_back(x);
    out.y_cg.push_back(y);
    out.z_cg.push_back(z);
  }
  if (out.t.empty()) {
    error = trajectory_csv + ": no data rows after the header";
    return false;
  }
  return true;
}

int obstacle_number(const std::string& target) {
  if (target == "ground_front" || target == "ground_rear") return 0;
  constexpr std::string_view prefix = "obstacle_";
  std::string_view s(target);
  if (s.substr(0, prefix.size()) != prefix) return -1;
  int j = 0;
  if (!parse_int(s.substr(prefix.size()), j) || j < 1) return -1;
  return j;
}

bool read_events(const std::string& events_csv, std::vector<ContactEvent>& out,
                 std::string& error) {
  out.clear();
  CsvFile csv;
  if (!read_csv(events_csv, csv, error)) return false;
  const int ct = csv.column("t"), ck = csv.column("kind"), cl = csv.column("link");
  const int cg = csv.column("target");
  for (auto [c, name] : {std::pair{ct, "t"}, std::pair{ck, "kind"}, std::pair{cl, "link"},
                         std::pair{cg, "target"}}) {
    if (c < 0) {
      error = events_csv + ": no column '" + name + "' in the header";
      return false;
    }
  }
  std::vector<std::string_view> fields;
  for (std::size_t i = csv.header_line + 1; i < csv.lines.size(); ++i) {
    if (trim(csv.lines[i]).empty()) continue;
    if (!split_row(csv, i, fields, error)) return false;
    auto field = [&](int c) { return fields[static_cast<std::size_t>(c)]; };
    if (!known_kind(field(ck))) continue;
    ContactEvent e;
    e.kind = std::string(field(ck));
    e.target = std::string(field(cg));
    if (!parse_double(field(ct), e.t) || !std::isfinite(e.t)) {
      error = where(csv, i) + ": column 't': not a finite number: '" + std::string(field(ct)) + "'";
      return false;
    }
    if (!parse_int(field(cl), e.link) || e.link < 1) {
      error = where(csv, i) + ": column 'link': not a link number >= 1: '" +
              std::string(field(cl)) + "'";
      return false;
    }
    if (e.target.rfind("terrain_", 0) == 0) {  // terrain contacts: not in the timeline's lanes
      int k = 0;
      if (parse_int(std::string_view(e.target).substr(8), k) && k >= 1) continue;
    }
    if (obstacle_number(e.target) < 0) {
      error = where(csv, i) + ": column 'target': expected ground_front, ground_rear or " +
              "obstacle_J, found '" + e.target + "'";
      return false;
    }
    out.push_back(std::move(e));
  }
  return true;
}

std::vector<ContactInterval> contact_intervals(const std::vector<ContactEvent>& events,
                                               double t_end) {
  std::vector<const ContactEvent*> order;
  order.reserve(events.size());
  for (const auto& e : events) order.push_back(&e);
  std::stable_sort(order.begin(), order.end(),
                   [](const ContactEvent* a, const ContactEvent* b) { return a->t < b->t; });

  struct PairState {
    bool seen = false;  // any event of this pair so far
    bool closed = false;
    std::string state;   // while closed
    double since = 0.0;  // start of the current interval [s]
  };
  std::map<std::pair<int, std::string>, PairState> pairs;
  std::vector<ContactInterval> out;
  auto emit = [&](int link, const std::string& target, const std::string& state, double a,
                  double b) {
    if (b > a || state == "impact") out.push_back({link, target, state, a, b});
  };

  for (const ContactEvent* e : order) {
    PairState& p = pairs[{e->link, e->target}];
    const bool first = !p.seen;
    p.seen = true;
    if (e->kind == "contact_close") {
      if (!p.closed) {
        p.closed = true;
        p.state = "contact";
        p.since = e->t;
      }
    } else if (e->kind == "stick" || e->kind == "slip") {
      if (!p.closed) {
        p.closed = true;
        p.state = e->kind;
        p.since = e->t;
      } else if (p.state != e->kind) {
        emit(e->link, e->target, p.state, p.since, e->t);
        p.state = e->kind;
        p.since = e->t;
      }
    } else if (e->kind == "contact_open") {
      if (p.closed) {
        emit(e->link, e->target, p.state, p.since, e->t);
        p.closed = false;
      } else if (first) {
        emit(e->link, e->target, "contact", 0.0, e->t);
      }
    } else if (e->kind == "impact") {
      emit(e->link, e->target, "impact", e->t, e->t);
    }
  }
  const double last_t = order.empty() ? 0.0 : order.back()->t;
  const double end = std::max(t_end, last_t);
  for (const auto& [key, p] : pairs) {
    if (p.closed) emit(key.first, key.second, p.state, p.since, end);
  }
  std::stable_sort(out.begin(), out.end(), [](const ContactInterval& a, const ContactInterval& b) {
    const int ta = target_order(a.target), tb = target_order(b.target);
    return std::tie(a.link, ta, a.t_begin) < std::tie(b.link, tb, b.t_begin);
  });
  return out;
}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

int CsvTable::column(const std::string& name) const {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return static_cast<int>(k);
  return -1;
}

bool read_csv_table(const std::string& path, CsvTable& out, std::string& error) {
  std::string text;
  if (!read_input_file(path, kPlotInputLimit, text, error)) {
    error = path + ": " + error;
    return false;
  }
  std::istringstream in(text);
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::size_t a = 0;
    for (;;) {
      const std::size_t b = line.find(',', a);
      f.push_back(line.substr(a, b == std::string::npos ? std::string::npos : b - a));
      if (b == std::string::npos) break;
      a = b + 1;
    }
    return f;
  };
  out = CsvTable{};
  std::string line;
  if (!std::getline(in, line) || line.empty()) {
    error = path + ": no header";
    return false;
  }
  out.header = split(line);
  long n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    out.rows.push_back(split(line));
    if (out.rows.back().size() != out.header.size()) {
      error = path + ": line " + std::to_string(n) + ": " + std::to_string(out.rows.back().size()) +
              " fields, the header has " + std::to_string(out.header.size());
      return false;
    }
  }
  return true;
}

bool csv_number(const std::vector<std::string>& row, int col, double& out) {
  if (col < 0 || static_cast<std::size_t>(col) >= row.size()) return false;
  const std::string& f = row[static_cast<std::size_t>(col)];
  char* end = nullptr;
  out = std::strtod(f.c_str(), &end);
  return !f.empty() && end == f.c_str() + f.size();
}

}  // namespace snake::io
