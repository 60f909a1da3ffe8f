// results.csv, timing.csv, summary.csv of a sweep (sweep/sweep_results.hpp).
#include "sweep/sweep_results.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace snake::io {
namespace {

std::string num(double x) {
  if (std::isnan(x)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A cell: line breaks become spaces (a row is one line), then quoted when it holds a comma or
// a quote. Reading the cell back and quoting it again gives the same text (the resume checks).
std::string quote(const std::string& text) {
  std::string s = text;
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

const char* const kOutcomeColumns =
    "status,stop_reason,x_cg_end,y_cg_end,distance,mean_speed,cost_of_transport,"
    "max_penetration,unconverged_steps,steps,message";
constexpr size_t kOutcomeCount = 11;

// A number cell as outcome_cells writes it: the whole text, finite or nan (never inf).
bool number_cell(const std::string& s, double& x) {
  if (s == "nan") {
    x = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  char* end = nullptr;
  x = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' && std::isfinite(x);
}

bool count_cell(const std::string& s, long& n) {
  char* end = nullptr;
  n = std::strtol(s.c_str(), &end, 10);
  return !s.empty() && *end == '\0' && n >= 0;
}

// The outcome in cells[first ..] of a results.csv row, if it is one that outcome_cells could
// have written: a known status with a stop reason that goes with it, numbers that read back
// (no 1e400, no text), counts that agree with the status.
bool parse_outcome(const std::vector<std::string>& cells, size_t first, CaseOutcome& o) {
  if (cells.size() != first + kOutcomeCount) return false;
  o.status = cells[first];
  o.stop_reason = cells[first + 1];
  double* numbers[] = {&o.x_cg_end,   &o.y_cg_end,          &o.distance,
                       &o.mean_speed, &o.cost_of_transport, &o.max_penetration};
  for (size_t k = 0; k < 6; ++k)
    if (!number_cell(cells[first + 2 + k], *numbers[k])) return false;
  if (!count_cell(cells[first + 8], o.unconverged_steps) || !count_cell(cells[first + 9], o.steps))
    return false;
  o.message = cells[first + 10];
  const bool completed = o.stop_reason == "completed";
  if (o.status == "ok") return completed && o.unconverged_steps == 0;
  if (o.status == "unconverged") return completed && o.unconverged_steps > 0;
  if (o.status == "failed") {
    for (StopReason r : {StopReason::NonFinite, StopReason::Unconverged, StopReason::JointGap,
                         StopReason::Penetration, StopReason::WriteFailed, StopReason::ContactLimit,
                         StopReason::OutOfMemory})
      if (o.stop_reason == stop_reason_name(r)) return true;
    return false;
  }
  if (o.status == "invalid") return o.stop_reason == "invalid_scene";
  if (o.status == "error") return o.stop_reason == "write_failed" || o.stop_reason == "exception";
  return false;
}

}  // namespace

CaseOutcome outcome_of(const RunResult& r) {
  CaseOutcome o;
  o.stop_reason = stop_reason_name(r.reason);
  o.x_cg_end = r.cg_end.x();
  o.y_cg_end = r.cg_end.y();
  o.distance = (r.cg_end - r.cg_start).head<2>().norm();
  o.mean_speed = r.t_end > 0.0 ? o.distance / r.t_end : 0.0;
  o.max_penetration = r.max_penetration;
  o.unconverged_steps = r.unconverged_steps;
  o.steps = r.steps;
  const bool finite = std::isfinite(o.x_cg_end) && std::isfinite(o.y_cg_end);
  if (r.reason != StopReason::Completed || !finite) {
    o.status = "failed";
    o.message = r.reason != StopReason::Completed ? r.message : "non-finite final state";
  } else {
    o.status = r.unconverged_steps > 0 ? "unconverged" : "ok";
  }
  return o;
}

CaseOutcome invalid_outcome(const std::vector<std::string>& errors) {
  CaseOutcome o;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  o.status = "invalid";
  o.stop_reason = "invalid_scene";
  o.x_cg_end = o.y_cg_end = o.distance = o.mean_speed = o.max_penetration = nan;
  for (size_t k = 0; k < errors.size(); ++k) o.message += (k ? "; " : "") + errors[k];
  return o;
}

std::string results_header(const SweepPlan& plan) {
  std::string h = "case,repeat,";
  for (const std::string& a : plan.axes) h += quote(a) + ",";
  return h + kOutcomeColumns;
}

std::string outcome_cells(const CaseOutcome& o) {
  return quote(o.status) + "," + quote(o.stop_reason) + "," + num(o.x_cg_end) + "," +
         num(o.y_cg_end) + "," + num(o.distance) + "," + num(o.mean_speed) + "," +
         num(o.cost_of_transport) + "," + num(o.max_penetration) + "," +
         std::to_string(o.unconverged_steps) + "," + std::to_string(o.steps) + "," +
         quote(o.message);
}

std::string result_row(const SweepPlan& plan, long case_index, int repeat,
                       const std::string& cells) {
  std::string row = std::to_string(case_index) + "," + std::to_string(repeat) + ",";
  for (const std::string& v : plan.cases[static_cast<size_t>(case_index)])
    row += axis_cell(v) + ",";
  return row + cells;
}

std::string results_csv(const SweepPlan& plan, const std::map<long, JobRecord>& records) {
  std::string out = results_header(plan) + "\n";
  for (const auto& [job, rec] : records) out += rec.row + "\n";
  return out;
}

std::string timing_csv(const std::map<long, JobRecord>& records, const SweepPlan& plan) {
  std::string out = "case,repeat,wall_seconds,rank\n";
  char buf[96];
  for (const auto& [job, rec] : records) {
    if (!rec.has_timing) continue;
    std::snprintf(buf, sizeof buf, "%ld,%ld,%.6f,%d\n", job / plan.repeats, job % plan.repeats,
                  rec.wall_seconds, rec.rank);
    out += buf;
  }
  return out;
}

std::string summary_csv(const SweepPlan& plan, const std::map<long, JobRecord>& records) {
  std::string out;
  for (const std::string& a : plan.axes) out += quote(a) + ",";
  out +=
      "repeats,distance_mean,distance_std,distance_min,distance_max,"
      "x_cg_end_mean,x_cg_end_std,x_cg_end_min,x_cg_end_max,missing\n";
  const size_t first = 2 + plan.axes.size();  // index of status
  for (long c = 0; c < static_cast<long>(plan.cases.size()); ++c) {
    std::vector<double> dist, xend;
    bool complete = true;
    for (int r = 0; r < plan.repeats && complete; ++r) {
      auto it = records.find(c * plan.repeats + r);
      if (it == records.end()) {
        complete = false;
        break;
      }
      const std::vector<std::string> cells = split_csv(it->second.row);
      if (cells.size() < first + kOutcomeCount) continue;
      const std::string& status = cells[first];
      if (status != "ok" && status != "unconverged") continue;
      xend.push_back(std::strtod(cells[first + 2].c_str(), nullptr));
      dist.push_back(std::strtod(cells[first + 4].c_str(), nullptr));
    }
    if (!complete) continue;
    for (const std::string& v : plan.cases[static_cast<size_t>(c)]) out += axis_cell(v) + ",";
    out += std::to_string(dist.size());  // repeats: the runs that completed
    for (const std::vector<double>* xs : {&dist, &xend}) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      double mean = nan, sd = nan, lo = nan, hi = nan;
      if (!xs->empty()) {
        double s = 0.0;
        lo = hi = (*xs)[0];
        for (double x : *xs) {
          s += x;
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
        mean = s / static_cast<double>(xs->size());
        double ss = 0.0;
        for (double x : *xs) ss += (x - mean) * (x - mean);
        sd = xs->size() > 1 ? std::sqrt(ss / static_cast<double>(xs->size() - 1)) : 0.0;
      }
      out += "," + num(mean) + "," + num(sd) + "," + num(lo) + "," + num(hi);
    }
    // missing: the case's runs that did not complete (failed, invalid, error)
    out += "," + std::to_string(plan.repeats - static_cast<int>(dist.size())) + "\n";
  }
  return out;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        cur += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::map<long, JobRecord> read_complete_rows(const SweepPlan& plan, const std::string& results_text,
                                             const std::string& timing_text) {
  std::map<long, JobRecord> out;
  const std::string header = results_header(plan) + "\n";
  if (results_text.compare(0, header.size(), header) != 0) return out;
  size_t at = header.size();
  const size_t cells = 2 + plan.axes.size() + kOutcomeCount;
  while (at < results_text.size()) {
    const size_t nl = results_text.find('\n', at);
    if (nl == std::string::npos) break;  // an incomplete last line
    const std::string line = results_text.substr(at, nl - at);
    at = nl + 1;
    const std::vector<std::string> f = split_csv(line);
    if (f.size() != cells) continue;
    char* end = nullptr;
    const long c = std::strtol(f[0].c_str(), &end, 10);
    if (*end != '\0' || c < 0 || c >= static_cast<long>(plan.cases.size())) continue;
    const long r = std::strtol(f[1].c_str(), &end, 10);
    if (*end != '\0' || r < 0 || r >= plan.repeats) continue;
    // The row must be exactly what this plan writes for (c, r) before the outcome.
    const std::string prefix = result_row(plan, c, static_cast<int>(r), "");
    if (line.compare(0, prefix.size(), prefix) != 0) continue;
    // ... and its outcome what outcome_cells writes, byte for byte: a hand-edited or
    // damaged row (garbage, 1e400, failed with stop_reason completed) is run again.
    CaseOutcome o;
    if (!parse_outcome(f, 2 + plan.axes.size(), o) ||
        line.compare(prefix.size(), std::string::npos, outcome_cells(o)) != 0)
      continue;
    JobRecord rec;
    rec.row = line;
    out[c * plan.repeats + r] = rec;
  }
  // timing rows of the kept jobs
  at = timing_text.find('\n');
  while (at != std::string::npos && at + 1 < timing_text.size()) {
    const size_t nl = timing_text.find('\n', at + 1);
    if (nl == std::string::npos) break;
    const std::vector<std::string> f = split_csv(timing_text.substr(at + 1, nl - at - 1));
    at = nl;
    if (f.size() != 4) continue;
    const long c = std::strtol(f[0].c_str(), nullptr, 10),
               r = std::strtol(f[1].c_str(), nullptr, 10);
    auto it = out.find(c * plan.repeats + r);
    if (it == out.end() || r < 0 || r >= plan.repeats) continue;
    it->second.wall_seconds = std::strtod(f[2].c_str(), nullptr);
    it->second.rank = static_cast<int>(std::strtol(f[3].c_str(), nullptr, 10));
    it->second.has_timing = true;
  }
  return out;
}

}  // namespace snake::io
