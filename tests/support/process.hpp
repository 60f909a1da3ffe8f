// Processes for the end-to-end tests: the one posix_spawn of the tests (stdin from /dev/null,
// stdout and stderr to files, optionally a process group of its own), the environment it gets,
// and waiting with or without a time limit. tests/support/cli.hpp builds its snakesim runs on it.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace snake::test {

/// This process's environment with `edits` applied: "NAME=VALUE" appends ":VALUE" to an
/// existing NAME (LSAN_OPTIONS and the like) or adds it; "NAME:=VALUE" replaces NAME; a
/// variable whose name starts with one of `drop_prefixes` is left out.
inline std::vector<std::string> environment(const std::vector<std::string>& edits = {},
                                            const std::vector<std::string>& drop_prefixes = {}) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string x = *e;
    bool drop = false;
    for (const std::string& p : drop_prefixes) drop = drop || x.rfind(p, 0) == 0;
    if (!drop) env.push_back(x);
  }
  for (const std::string& edit : edits) {
    const std::size_t eq = edit.find('=');
    const bool replace = eq != std::string::npos && eq > 0 && edit[eq - 1] == ':';
    const std::string name = edit.substr(0, replace ? eq - 1 : eq);
    const std::string value = edit.substr(eq + 1);
    bool found = false;
    for (std::string& e : env) {
      if (e.rfind(name + "=", 0) != 0) continue;
      e = replace ? name + "=" + value : e + ":" + value;
      found = true;
    }
    if (!found) env.push_back(name + "=" + value);
  }
  return env;
}

/// How spawn_process starts a program.
struct SpawnOptions {
  std::vector<std::string> env = environment();
  std::string err_file;    // "": stderr goes where stdout goes
  bool own_group = false;  // a process group of its own: kill(-pid, SIGINT) is a terminal's Ctrl-C
};

/// Starts `program args...` with stdin from /dev/null and stdout to `out_file`; -1 (and a test
/// failure) when it cannot be started.
inline pid_t spawn_process(const std::string& program, const std::vector<std::string>& args,
                           const std::string& out_file, const SpawnOptions& o = {}) {
  std::vector<std::string> env_s = o.env;
  std::vector<char*> envp;
  for (std::string& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_s{program};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (o.err_file.empty()) {
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
  } else {
    posix_spawn_file_actions_addopen(&fa, 2, o.err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
  }
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  if (o.own_group) {
    posix_spawnattr_setpgroup(&attr, 0);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  }
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, program.c_str(), &fa, &attr, argv.data(), envp.data());
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    ADD_FAILURE() << "posix_spawn(" << program << "): " << std::strerror(rc);
    return -1;
  }
  return pid;
}

/// A wait status as a shell reports it: the exit code, or 128 + the signal.
inline int exit_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

/// Waits for `pid` to end: its exit_code, -1 when it cannot be waited for.
inline int wait_code(pid_t pid) {
  int status = 0;
  if (pid <= 0 || ::waitpid(pid, &status, 0) != pid) return -1;
  return exit_code(status);
}

/// Waits up to `limit` seconds; beyond it kills the process and returns -1. `seconds` gets
/// the time waited.
inline int wait_for(pid_t pid, double limit, double* seconds = nullptr) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (r == pid) {
      if (seconds) *seconds = s;
      return exit_code(status);
    }
    if (r < 0) return -1;
    if (s > limit) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      if (seconds) *seconds = s;
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace snake::test
