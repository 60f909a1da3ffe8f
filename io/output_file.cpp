#include "io/output_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <unistd.h>

namespace snake::io {

OutputFile::~OutputFile() {
  if (f_) {
    std::fclose(f_);
    std::remove(tmp_.c_str());
  }
}

bool OutputFile::open(const std::string& path, std::string& error) {
  path_ = path;
  tmp_ = path + ".tmp";
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) {
    error = tmp_ + ": cannot open for writing: " + std::strerror(errno);
    return false;
  }
  return true;
}

bool OutputFile::commit(std::string& error) {
  if (!f_) {
    error = path_ + ": not open";
    return false;
  }
  const bool bad = std::ferror(f_) != 0;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (bad || !closed) {
    error = tmp_ + ": write failed";
    std::remove(tmp_.c_str());
    return false;
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    error = path_ + ": cannot rename from " + tmp_ + ": " + std::strerror(errno);
    std::remove(tmp_.c_str());
    return false;
  }
  return true;
}

bool write_file_atomic(const std::string& path, const std::string& text, std::string& error) {
  static std::atomic<unsigned> counter{0};
  const std::string tmp =
      path + ".part-" + std::to_string(::getpid()) + "-" + std::to_string(++counter);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) {
    error = path + ": cannot create file";
    return false;
  }
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed) {
    std::remove(tmp.c_str());
    error = path + ": write error";
    return false;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    error = path + ": cannot rename the temporary file into place";
    return false;
  }
  return true;
}

}  // namespace snake::io
