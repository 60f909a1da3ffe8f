// An output file written under "<path>.tmp" and renamed to its final name by commit(), so no
// half-written file ever stands under the final name.
#pragma once

#include <cstdio>
#include <string>

namespace snake::io {

class OutputFile {
 public:
  OutputFile() = default;
  ~OutputFile();  // an uncommitted file is removed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Opens "<path>.tmp" for writing; false and `error` set on failure.
  bool open(const std::string& path, std::string& error);
  std::FILE* get() const { return f_; }
  /// Flushes, closes and renames to the final name; false and `error` set on failure.
  bool commit(std::string& error);
  const std::string& path() const { return path_; }

 private:
  std::FILE* f_ = nullptr;
  std::string path_, tmp_;
};

/// Writes `text` to `path` through a temporary name unique to this process and call
/// ("<path>.part-<pid>-<n>"), renamed into place when complete.
bool write_file_atomic(const std::string& path, const std::string& text, std::string& error);

}  // namespace snake::io
