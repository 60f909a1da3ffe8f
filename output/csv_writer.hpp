// The base of every CSV a run writes (trajectory.csv, events.csv, joints.csv, contacts.csv,
// energy.csv): it owns the file's path, its OutputFile (output/output_file.hpp: a temporary name,
// renamed when the run ends whatever the reason, so the file holds complete rows up to the
// moment the run stopped), the error, the failure flag the run loop polls, and the file's
// columns: the header row and the file's entry in columns.json are both made from columns(),
// so they cannot disagree.
#pragma once

#include <atomic>
#include <string>
#include <string_view>
#include <vector>

#include "base/csv_number.hpp"
#include "engine/run.hpp"
#include "output/output_file.hpp"

namespace snake::io {

/// One column of a CSV: its name (the header), unit ("" when none) and meaning (columns.json).
struct Column {
  std::string name, unit, meaning;
};
using Columns = std::vector<Column>;

class CsvWriter : public RunObserver {
 public:
  double sample_rate() const override { return rate_; }
  /// Commits the file (renamed under its final name), whatever ended the run.
  void on_finish(const Model&, const State&, const RunResult&) override;
  /// Raised when the file cannot be created or a write fails (the run then stops).
  void set_failure_flag(std::atomic<bool>* f) {
    file_.set_failure_flag(f);
    flag_ = f;
  }
  /// "" when all went well, else what failed, naming the file.
  const std::string& error() const { return error_; }
  int error_number() const { return file_.error_number(); }  // errno of a failed write, or 0
  const std::string& path() const { return path_; }

 protected:
  /// `rate`: samples per second of on_sample (0: the writer takes no samples).
  explicit CsvWriter(std::string path, double rate = 0.0);
  /// Creates the file and writes the header row of `columns`; on failure error() says why
  /// and the failure flag is raised.
  bool open(const Columns& columns);
  /// The file is open and no write has failed: rows may be written.
  bool writable() const { return file_.is_open() && !file_.failed(); }
  /// Appends one complete row (with its newline); false once a write has failed.
  bool write_row(std::string_view row) { return file_.write(row); }
  OutputFile file_;
  CsvRow line_;  // the row being built (reused: no allocation per row)

 private:
  std::string path_;
  double rate_;
  std::string error_;
  std::atomic<bool>* flag_ = nullptr;
};

}  // namespace snake::io
