#include "output/output_file.hpp"

#include <fcntl.h>
#include <linux/falloc.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace snake::io {

namespace {

// 64 KiB: each page of a buffer is a page fault the first time it is filled (about 10 us on the
// virtual machines we measure on), while a write(2) costs a few us; a 3 MB trajectory.csv
// then takes 50 writes instead of 13, and the four CSV buffers of a run touch 64 pages instead
// of 220 (docs/measurements.md, "overhead").
constexpr std::size_t kBufferBytes = 64 * 1024;

std::string errno_text(int err) {
  return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")";
}

// "<path>.tmp-<pid>-<n><suffix>" created with O_EXCL | O_NOFOLLOW; a few tries in case a
// stale file of a dead process with our pid stands there.
int create_temp(const std::string& path, const std::string& suffix, std::string& tmp, int& err) {
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    tmp = path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(++counter) + suffix;
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    err = errno;
    if (err != EEXIST) return -1;
  }
  return -1;
}

}  // namespace

OutputFile::~OutputFile() { discard(); }

void OutputFile::discard() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
    ::unlink(tmp_.c_str());
  }
}

bool OutputFile::open(const std::string& path, std::string& error) {
  discard();
  path_ = path;
  buf_.clear();
  ends_.clear();
  on_disk_ = complete_ = 0;
  errno_ = 0;
  error_.clear();
  int err = 0;
  fd_ = create_temp(path, "", tmp_, err);
  if (fd_ < 0) {
    error = path + ": cannot create the file: " + errno_text(err);
    return false;
  }
  buf_.reserve(kBufferBytes);
  ends_.reserve(1024);
  return true;
}

bool OutputFile::reserve(std::size_t bytes) {
  return fd_ >= 0 && ::fallocate(fd_, FALLOC_FL_KEEP_SIZE, 0, static_cast<off_t>(bytes)) == 0;
}

void OutputFile::fail(int err, const char* what) {
  if (errno_ != 0) return;
  errno_ = err != 0 ? err : EIO;
  error_ = path_ + ": " + what + ": " + errno_text(errno_);
  if (failure_flag_) failure_flag_->store(true);
}

bool OutputFile::flush() {
  if (fd_ < 0 || failed()) return false;
  std::size_t done = 0;
  while (done < buf_.size()) {
    const ssize_t k = ::write(fd_, buf_.data() + done, buf_.size() - done);
    if (k > 0) {
      done += static_cast<std::size_t>(k);
      continue;
    }
    if (k < 0 && errno == EINTR) continue;
    const int err = k < 0 ? errno : ENOSPC;  // write() returning 0 for a regular file: full
    // Keep the records that reached the file whole.
    std::size_t whole = 0;
    for (std::size_t e : ends_)
      if (e <= done) whole = e;
    complete_ = on_disk_ + whole;
    on_disk_ += done;
    buf_.clear();
    ends_.clear();
    fail(err, "write failed");
    return false;
  }
  on_disk_ += done;
  complete_ = on_disk_;
  buf_.clear();
  ends_.clear();
  return true;
}

bool OutputFile::write(std::string_view record) {
  if (fd_ < 0 || failed()) return false;
  if (!buf_.empty() &&
      (buf_.size() + record.size() > kBufferBytes || ends_.size() == ends_.capacity()) && !flush())
    return false;
  buf_.append(record.data(), record.size());
  ends_.push_back(buf_.size());  // within the reserved capacity: flushed above when full
  if (buf_.size() >= kBufferBytes) return flush();
  return true;
}

bool OutputFile::printf(const char* fmt, ...) {
  char small[512];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(small, sizeof small, fmt, ap);
  va_end(ap);
  if (n < 0) return false;
  if (static_cast<std::size_t>(n) < sizeof small) return write(std::string_view(small, n));
  std::string big(static_cast<std::size_t>(n) + 1, '\0');
  va_start(ap, fmt);
  std::vsnprintf(big.data(), big.size(), fmt, ap);
  va_end(ap);
  big.pop_back();
  return write(big);
}

bool OutputFile::commit(std::string& error) {
  if (fd_ < 0) {
    error = path_ + ": not open";
    return false;
  }
  if (!failed()) flush();
  if (failed()) {
    // Cut back to the last complete record (shrinking needs no space) and keep that.
    if (::ftruncate(fd_, static_cast<off_t>(complete_)) != 0) {
      // The tail may be a partial record: do not put it under the final name.
      error = error_ + "; and it could not be cut back to complete rows: " + errno_text(errno);
      discard();
      return false;
    }
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0 && !failed()) fail(errno, "write failed (close)");
  // Renamed even when no record is complete: an empty file then replaces any older one of
  // that name (a run owns its files: none is left from an earlier run).
  if (std::string why; !rename_into_place(tmp_, path_, why)) {
    error = (failed() ? error_ + "; and " : std::string()) + why;
    return false;
  }
  if (failed()) {
    error = error_;
    return false;
  }
  return true;
}

bool OutputFile::commit_whole(std::string& error) {
  if (fd_ < 0) {
    error = path_ + ": not open";
    return false;
  }
  if (!failed()) flush();
  if (!failed()) {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail(errno, "write failed (close)");
    if (failed()) {
      ::unlink(tmp_.c_str());
    } else {
      return rename_into_place(tmp_, path_, error);
    }
  }
  discard();  // the older file under path_ (if any) stays as it was
  error = error_ + " (the file was not replaced)";
  return false;
}

bool write_file_atomic(const std::string& path, const std::string& text, std::string& error) {
  OutputFile f;
  if (!f.open(path, error)) return false;
  f.write(text);
  return f.commit_whole(error);
}

bool rename_into_place(const std::string& tmp, const std::string& path, std::string& error) {
  if (::rename(tmp.c_str(), path.c_str()) == 0) return true;
  const int err = errno;
  ::unlink(tmp.c_str());
  error = path + ": cannot rename the temporary file into place: " + errno_text(err);
  return false;
}

bool reserve_temp_name(const std::string& path, const std::string& suffix, std::string& tmp,
                       std::string& error) {
  int err = 0;
  const int fd = create_temp(path, suffix, tmp, err);
  if (fd < 0) {
    error = path + ": cannot create a temporary file: " + errno_text(err);
    return false;
  }
  ::close(fd);
  return true;
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing drops the flock
}

bool FolderLock::acquire(const std::string& dir, std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = dir + ": cannot create the output folder: " + ec.message();
    return false;
  }
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    error = dir + ": cannot open the output folder: " + errno_text(errno);
    return false;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    error = err == EWOULDBLOCK
                ? dir +
                      ": another snakesim is writing into this output folder (it is locked); "
                      "wait for it to end or choose another --out"
                : dir + ": cannot lock the output folder: " + errno_text(err);
    return false;
  }
  // Can files be created in it? (Permissions, a read-only mount, a full inode table.)
  std::string probe;
  int err = 0;
  const int pfd = create_temp(dir + "/.snakesim-probe", "", probe, err);
  if (pfd < 0) {
    ::close(fd);
    error = dir + ": cannot create files in the output folder: " + errno_text(err);
    return false;
  }
  ::close(pfd);
  ::unlink(probe.c_str());
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
  return true;
}

}  // namespace snake::io
