// The data behind the figures: reading trajectory.csv and events.csv (README.md, "Outputs")
// by column name, and turning the contact events into intervals for the contact timeline.
// No gnuplot here: everything in this header is plain data and testable alone.
#pragma once

#include <string>
#include <vector>

#include "output/output_file.hpp"

namespace snake::io {

/// The centre of gravity of the whole snake over time (columns t, x_cg, y_cg, z_cg).
struct CgSeries {
  std::vector<double> t;     // sample times [s], as in the file
  std::vector<double> x_cg;  // [m] in I
  std::vector<double> y_cg;  // [m] in I
  std::vector<double> z_cg;  // [m] in I
  int n_links = 0;           // links in the header: the largest i with x_1 .. x_i present
};

/// Reads trajectory.csv. Columns are found by name in the header (extra columns are fine);
/// every row must have as many fields as the header and numbers in t, x_cg, y_cg, z_cg
/// (z_cg may be absent: then it reads as 0). A missing file, a missing column, a malformed
/// row or no rows at all is an error whose message begins with the file name (and line).
bool read_cg_series(const std::string& trajectory_csv, CgSeries& out, std::string& error);

/// One row of events.csv: t,kind,link,target.
struct ContactEvent {
  double t = 0.0;      // [s]
  std::string kind;    // contact_close, contact_open, stick, slip, impact
  int link = 1;        // 1-based, as written
  std::string target;  // ground_front, ground_rear or obstacle_J
};

/// Reads events.csv (columns by name). Rows of a kind this code does not know are skipped
/// (so new kinds do not break old readers); a bad number, a link < 1 or a target that is not
/// ground_front / ground_rear / obstacle_J (J >= 1) is an error naming file and line.
bool read_events(const std::string& events_csv, std::vector<ContactEvent>& out, std::string& error);

/// 0 for ground targets, J for "obstacle_J", -1 for anything else.
int obstacle_number(const std::string& target);

/// A time span in which one link touches one target in one state.
struct ContactInterval {
  int link = 1;          // 1-based
  std::string target;    // as in events.csv
  std::string state;     // "stick", "slip", "contact" (closed, no stick/slip known) or
                         // "impact" (a zero-length marker: t_begin == t_end)
  double t_begin = 0.0;  // [s]
  double t_end = 0.0;    // [s]
};

/// Rebuilds the contact intervals from events, per (link, target):
///  - contact_close opens an interval in state "contact"; stick / slip switch the state of a
///    closed contact (ending one interval and starting the next at the event time) and close
///    an open one; contact_open ends the interval. Repeated events change nothing.
///  - contact_open of a pair with no earlier event means the contact was closed from t = 0.
///  - a contact still closed at the end runs to max(t_end, its last event).
///  - impact adds a zero-length "impact" interval and leaves the state alone.
/// Intervals of zero length other than impacts are dropped. The events are taken in time
/// order (stable, so events of one time keep their file order). The result is sorted by
/// link, then target (ground_rear, ground_front, obstacle_1, obstacle_2, ...), then t_begin.
std::vector<ContactInterval> contact_intervals(const std::vector<ContactEvent>& events,
                                               double t_end);

/// A CSV file read whole: the header's names and every row's fields (no quoting: our CSVs
/// have none).
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// Index of column `name`, or -1.
  int column(const std::string& name) const;
};
/// Reads a CSV; a missing file, no header or a row with another number of fields than the
/// header is an error naming the file (and line).
bool read_csv_table(const std::string& path, CsvTable& out, std::string& error);
/// Field `col` of `row` as a number; false when it is not one.
bool csv_number(const std::vector<std::string>& row, int col, double& out);

/// Shortest decimal text that reads back to the same double ("0.01", "1e-10", "nan").
std::string format_number(double v);

}  // namespace snake::io
