#include "output/csv_writer.hpp"

namespace snake::io {

CsvWriter::CsvWriter(std::string path, double rate) : path_(std::move(path)), rate_(rate) {}

bool CsvWriter::open(const Columns& columns) {
  if (!file_.open(path_, error_)) {
    if (flag_) flag_->store(true);
    return false;
  }
  std::string header;
  for (const Column& c : columns) {
    if (!header.empty()) header += ',';
    header += c.name;
  }
  header += '\n';
  return file_.write(header);
}

void CsvWriter::on_finish(const Model&, const State&, const RunResult&) {
  if (file_.is_open()) file_.commit(error_);
}

}  // namespace snake::io
