#include "base/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace snake::io {

namespace {

const char* file_type_name(mode_t m) {
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISDIR(m)) return "a directory";
  if (S_ISLNK(m)) return "a symlink";
  return "not a file";
}

bool check_stat(const struct stat& st, const InputLimit& limit, std::string& error) {
  if (!S_ISREG(st.st_mode)) {
    error = std::string("not a regular file (") + file_type_name(st.st_mode) + ")";
    return false;
  }
  if (static_cast<std::uintmax_t>(st.st_size) > limit.max_bytes) {
    error = "file is larger than the limit of " + byte_limit_text(limit.max_bytes) + " for " +
            limit.kind + " (" + std::to_string(st.st_size) + " bytes)";
    return false;
  }
  return true;
}

}  // namespace

std::string byte_limit_text(std::uintmax_t bytes) {
  if (bytes >= (1u << 30) && bytes % (1u << 30) == 0) return std::to_string(bytes >> 30) + " GB";
  if (bytes >= (1u << 20) && bytes % (1u << 20) == 0) return std::to_string(bytes >> 20) + " MB";
  return std::to_string(bytes) + " bytes";
}

bool check_input_file(const std::string& path, const InputLimit& limit, std::string& error) {
  struct stat st {};
  if ((limit.follow_symlinks ? ::stat(path.c_str(), &st) : ::lstat(path.c_str(), &st)) != 0) {
    error = "cannot open file";
    return false;
  }
  return check_stat(st, limit, error);
}

bool read_input_file(const std::string& path, const InputLimit& limit, std::string& text,
                     std::string& error) {
  text.clear();
  if (!check_input_file(path, limit, error)) return false;
  const int flags = O_RDONLY | O_NONBLOCK | O_CLOEXEC | (limit.follow_symlinks ? 0 : O_NOFOLLOW);
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) {
    error = errno == ELOOP ? "not a regular file (a symlink)" : "cannot open file";
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !check_stat(st, limit, error)) {
    if (error.empty()) error = "cannot open file";
    ::close(fd);
    return false;
  }
  // Read up to the limit: a file that grows while it is read still stops there.
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t k = ::read(fd, buf, sizeof buf);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) {
      error = std::string("cannot read file: ") + std::strerror(errno);
      ::close(fd);
      text.clear();
      return false;
    }
    if (k == 0) break;
    text.append(buf, static_cast<std::size_t>(k));
    if (text.size() > limit.max_bytes) {
      ::close(fd);
      text.clear();
      text.shrink_to_fit();
      error = "file is larger than the limit of " + byte_limit_text(limit.max_bytes) + " for " +
              limit.kind;
      return false;
    }
  }
  ::close(fd);
  return true;
}

}  // namespace snake::io

namespace snake::io {

bool check_json_depth(const std::string& text, std::string& error) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (in_string) {
      if (c == '\\')
        ++k;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        error = "nested more than " + std::to_string(kMaxJsonDepth) +
                " levels deep (arrays and objects)";
        return false;
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return true;
}

}  // namespace snake::io
