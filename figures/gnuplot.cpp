#include "figures/gnuplot.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>

extern char** environ;

namespace snake::io {
namespace {

constexpr std::size_t kMaxCapture = 64 * 1024;  // keep at most this much of gnuplot's output
constexpr std::size_t kQuoteTail = 4 * 1024;    // quote at most this much in a message

bool is_executable_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

// Looks `program` up like execvp does: a name with a slash is taken as is.
bool find_program(const std::string& program) {
  if (program.empty()) return false;
  if (program.find('/') != std::string::npos) return is_executable_file(program);
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    std::size_t end = dirs.find(':', begin);
    if (end == std::string::npos) end = dirs.size();
    std::string dir = dirs.substr(begin, end - begin);
    if (dir.empty()) dir = ".";
    if (is_executable_file(dir + "/" + program)) return true;
    begin = end + 1;
  }
  return false;
}

std::string not_installed_message(const std::string& program) {
  return "gnuplot is not installed (no executable '" + program +
         "' on PATH); install it (Debian: apt-get install gnuplot-nox) to make plots";
}

std::string tail_of(const std::string& output) {
  std::string s = output;
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  if (s.size() > kQuoteTail) s = "..." + s.substr(s.size() - kQuoteTail);
  return s;
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// Blocks SIGPIPE in this thread while we write to the child, so a gnuplot that exits early
// gives EPIPE instead of killing us; a SIGPIPE raised meanwhile is consumed before the old
// mask comes back.
class SigpipeGuard {
 public:
  SigpipeGuard() {
    sigset_t pipe_set;
    sigemptyset(&pipe_set);
    sigaddset(&pipe_set, SIGPIPE);
    sigpending(&pending_before_);
    pthread_sigmask(SIG_BLOCK, &pipe_set, &old_);
  }
  ~SigpipeGuard() {
    if (!sigismember(&pending_before_, SIGPIPE)) {
      sigset_t pipe_set;
      sigemptyset(&pipe_set);
      sigaddset(&pipe_set, SIGPIPE);
      timespec zero{0, 0};
      while (sigtimedwait(&pipe_set, nullptr, &zero) == SIGPIPE) {
      }
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  SigpipeGuard(const SigpipeGuard&) = delete;
  SigpipeGuard& operator=(const SigpipeGuard&) = delete;

 private:
  sigset_t old_{};
  sigset_t pending_before_{};
};

}  // namespace

bool gnuplot_available() { return find_program("gnuplot"); }

bool run_gnuplot(const std::string& script, std::string& error) {
  return run_gnuplot_program("gnuplot", script, error);
}

bool run_gnuplot_program(const std::string& program, const std::string& script,
                         std::string& error) {
  if (!find_program(program)) {
    error = not_installed_message(program);
    return false;
  }
  int in_pipe[2] = {-1, -1};   // parent writes the script into [1]
  int out_pipe[2] = {-1, -1};  // child's stdout and stderr go into [1]
  if (::pipe2(in_pipe, O_CLOEXEC) != 0 || ::pipe2(out_pipe, O_CLOEXEC) != 0) {
    error = std::string("cannot create a pipe for gnuplot: ") + std::strerror(errno);
    close_fd(in_pipe[0]);
    close_fd(in_pipe[1]);
    return false;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in_pipe[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDERR_FILENO);
  std::string arg0 = program;
  char* argv[] = {arg0.data(), nullptr};
  pid_t pid = -1;
  int rc = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  close_fd(in_pipe[0]);
  close_fd(out_pipe[1]);
  if (rc != 0) {
    close_fd(in_pipe[1]);
    close_fd(out_pipe[0]);
    error = rc == ENOENT ? not_installed_message(program)
                         : "cannot start " + program + ": " + std::strerror(rc);
    return false;
  }

  std::string output;
  {
    SigpipeGuard guard;
    ::fcntl(in_pipe[1], F_SETFL, ::fcntl(in_pipe[1], F_GETFL) | O_NONBLOCK);
    std::size_t written = 0;
    if (script.empty()) close_fd(in_pipe[1]);
    char buf[4096];
    // Write the script and read the output at the same time: either pipe may fill up.
    while (in_pipe[1] >= 0 || out_pipe[0] >= 0) {
      pollfd fds[2];
      nfds_t n = 0;
      int in_index = -1, out_index = -1;
      if (in_pipe[1] >= 0) {
        fds[n] = {in_pipe[1], POLLOUT, 0};
        in_index = static_cast<int>(n++);
      }
      if (out_pipe[0] >= 0) {
        fds[n] = {out_pipe[0], POLLIN, 0};
        out_index = static_cast<int>(n++);
      }
      if (::poll(fds, n, -1) < 0) {
        if (errno == EINTR) continue;
        break;
      }
      if (in_index >= 0 && fds[in_index].revents != 0) {
        ssize_t k = ::write(in_pipe[1], script.data() + written, script.size() - written);
        if (k > 0) {
          written += static_cast<std::size_t>(k);
          if (written == script.size()) close_fd(in_pipe[1]);
        } else if (k < 0 && errno != EAGAIN && errno != EINTR) {
          close_fd(in_pipe[1]);  // EPIPE: gnuplot is gone; its status tells why
        }
      }
      if (out_index >= 0 && fds[out_index].revents != 0) {
        ssize_t k = ::read(out_pipe[0], buf, sizeof buf);
        if (k > 0) {
          if (output.size() < kMaxCapture) output.append(buf, static_cast<std::size_t>(k));
        } else if (k == 0 || (errno != EAGAIN && errno != EINTR)) {
          close_fd(out_pipe[0]);
        }
      }
    }
    close_fd(in_pipe[1]);
    close_fd(out_pipe[0]);
  }

  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      error = std::string("waiting for gnuplot failed: ") + std::strerror(errno);
      return false;
    }
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
  if (WIFSIGNALED(status)) {
    error = "gnuplot was killed by signal " + std::to_string(WTERMSIG(status));
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    error = not_installed_message(program);
    return false;
  } else {
    error = "gnuplot failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
  }
  std::string said = tail_of(output);
  if (!said.empty()) error += ":\n" + said;
  return false;
}

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "''";
    } else if (c == '\n' || c == '\r' || c == '\0') {
      out += ' ';
    } else {
      out += c;
    }
  }
  out += '\'';
  return out;
}

bool gnuplot_path_ok(const std::string& path, std::string& error) {
  if (path.empty()) {
    error = "empty file name";
    return false;
  }
  if (path.find_first_of(std::string("\n\r\0", 3)) != std::string::npos) {
    error = "file name holds a newline or NUL, which gnuplot cannot take: " + gnuplot_quote(path);
    return false;
  }
  return true;
}

}  // namespace snake::io
