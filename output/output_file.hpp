// The one way snakesim writes an output file (issue 18). Every output (CSV, JSON, PNG, ...)
// goes through OutputFile or write_file_atomic():
//
//  - The data goes to a temporary name of its own, "<path>.tmp-<pid>-<n>", created with
//    O_CREAT | O_EXCL | O_NOFOLLOW: never an existing file, never through a planted symlink,
//    never shared with another run writing into the same folder.
//  - commit() renames it to `path` (rename_into_place: rename replaces a symlink standing
//    there, it never follows it), so no half-written file ever stands under a final name.
//  - Files another program writes (gnuplot's figures, ffmpeg's video) use the same names
//    (reserve_temp_name) and the same rename_into_place; there is no other scheme.
//  - A write error (full disk, EFBIG, EIO) is remembered at once: failed(), error() names the
//    file and the errno, every later write() returns false, and the optional failure flag
//    (set_failure_flag) is raised so a run loop polling it stops at the next step.
//    commit() after a failure still puts the complete records written before it (each
//    write() call is one record, e.g. one CSV row) under the final name, and returns false.
//  - An OutputFile destroyed without commit() removes its temporary.
//
// Data is buffered (64 KiB) and written with write(2); no FILE*, so nothing is lost in a
// stdio buffer and the errno of the failing write is kept.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace snake::io {

class OutputFile {
 public:
  OutputFile() = default;
  ~OutputFile();  // an uncommitted file is removed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Creates the temporary for `path`; false and `error` ("<path>: cannot create ...: <why>")
  /// on failure.
  bool open(const std::string& path, std::string& error);
  bool is_open() const { return fd_ >= 0; }

  /// Reserves `bytes` of disk for the file without changing its size (fallocate with
  /// FALLOC_FL_KEEP_SIZE), so a file written at the end (summary.json) still fits on a disk
  /// the other outputs have filled. Best effort: false where the file system cannot.
  bool reserve(std::size_t bytes);

  /// Raised (set to true) at the first write failure of this file; may be null.
  void set_failure_flag(std::atomic<bool>* flag) { failure_flag_ = flag; }

  /// Appends one record (e.g. one CSV row with its newline). False once a write has failed.
  bool write(std::string_view record);
  /// printf-style record.
  bool printf(const char* fmt, ...) __attribute__((format(printf, 2, 3)));

  bool failed() const { return errno_ != 0; }
  int error_number() const { return errno_; }  // errno of the first failure, 0 if none
  /// "<path>: write failed: No space left on device (errno 28)"; empty if none.
  const std::string& error() const { return error_; }

  /// Flushes, closes and renames to the final name. After a write failure the file is cut
  /// back to its last complete record and still renamed, and commit() returns false with
  /// error() in `error`. False also when the flush, close or rename fails.
  bool commit(std::string& error);
  /// Commits a file that is only meaningful whole (a rewritten table, a JSON document): the
  /// rename happens only when every write, the flush and the close succeeded. After any
  /// failure the temporary is removed, an older file under `path` is kept unchanged, and
  /// false is returned with the reason in `error`.
  bool commit_whole(std::string& error);
  /// Closes and removes the temporary (what the destructor does).
  void discard();

  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return tmp_; }
  std::uint64_t bytes() const { return on_disk_ + buf_.size(); }

 private:
  bool flush();
  void fail(int err, const char* what);

  int fd_ = -1;
  std::string path_, tmp_;
  std::string buf_;
  std::vector<std::size_t> ends_;  // end offsets of the records in buf_
  std::uint64_t on_disk_ = 0;      // bytes written to the file, all complete records
  std::uint64_t complete_ = 0;     // bytes of complete records on disk after a failure
  int errno_ = 0;
  std::string error_;
  std::atomic<bool>* failure_flag_ = nullptr;
};

/// Writes `text` to `path` through OutputFile (unique temporary, renamed when complete).
bool write_file_atomic(const std::string& path, const std::string& text, std::string& error);

/// A unique temporary name beside `path` for a file another program writes (gnuplot,
/// ffmpeg): "<path>.tmp-<pid>-<n><suffix>". The name is reserved by creating it empty with
/// O_EXCL | O_NOFOLLOW (the program then truncates it); false and `error` if that fails.
bool reserve_temp_name(const std::string& path, const std::string& suffix, std::string& tmp,
                       std::string& error);

/// Puts a finished temporary (from reserve_temp_name or OutputFile) under its final name:
/// rename(2) (replaces a symlink standing at `path`, never follows it). On failure the
/// temporary is removed and `error` is "<path>: cannot rename the temporary file into place:
/// <why>". Every output that is written under a temporary name ends here.
bool rename_into_place(const std::string& tmp, const std::string& path, std::string& error);

/// An exclusive lock on an output folder for the lifetime of the object (flock on the folder
/// itself: no lock file is left behind, the kernel drops it when the process ends).
class FolderLock {
 public:
  FolderLock() = default;
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  /// Creates `dir` (and parents) if needed, checks that it is a folder we can create files
  /// in, and locks it. False with `error` naming the folder and the reason, e.g. another
  /// snakesim writing into it.
  bool acquire(const std::string& dir, std::string& error);

 private:
  int fd_ = -1;
};

}  // namespace snake::io
