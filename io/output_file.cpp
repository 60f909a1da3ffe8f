#include "io/output_file.hpp"

#include <cerrno>
#include <cstring>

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
  OutputFile f;
  if (!f.open(path, error)) return false;
  std::fwrite(text.data(), 1, text.size(), f.get());
  return f.commit(error);
}

}  // namespace snake::io
