#include "render/video.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "output/output_file.hpp"

extern char** environ;

namespace snake::render {

bool ffmpeg_available() {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) dir = ".";
    const std::string exe = dir + "/ffmpeg";
    if (::access(exe.c_str(), X_OK) == 0) return true;
  }
  return false;
}

bool encode_video(const std::string& frames_dir, double fps, const std::string& out_path,
                  std::string& message, const std::atomic<bool>* stop) {
  namespace fs = std::filesystem;
  if (!ffmpeg_available()) {
    message = "ffmpeg is not installed (not found on PATH): " + out_path +
              " was not written; the PNG frames are in " + frames_dir;
    return false;
  }
  if (!(fps > 0.0)) {
    message = "video: fps must be > 0";
    return false;
  }
  const fs::path first = fs::path(frames_dir) / "frame_00000.png";
  std::error_code ec;
  if (!fs::exists(first, ec)) {
    message = first.string() + ": no frames to encode";
    return false;
  }
  // A name of our own, created empty with O_EXCL | O_NOFOLLOW (ffmpeg -y then overwrites it).
  std::string tmp;
  if (!io::reserve_temp_name(out_path, ".mp4", tmp, message)) return false;
  const std::string pattern = (fs::path(frames_dir) / "frame_%05d.png").string();
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.9g", fps);
  // Odd sizes cannot be yuv420p: pad to even with one black row / column.
  std::vector<std::string> args = {"ffmpeg",
                                   "-nostdin",
                                   "-y",
                                   "-loglevel",
                                   "error",
                                   "-framerate",
                                   rate,
                                   "-i",
                                   pattern,
                                   "-vf",
                                   "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-c:v",
                                   "libx264",
                                   "-preset",
                                   "veryfast",
                                   "-crf",
                                   "20",
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-movflags",
                                   "+faststart",
                                   tmp};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int pipefd[2];
  if (::pipe(pipefd) != 0) {
    fs::remove(tmp, ec);
    message = std::string("video: pipe failed: ") + std::strerror(errno);
    return false;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], 2);
  posix_spawn_file_actions_adddup2(&fa, pipefd[1], 1);
  posix_spawn_file_actions_addclose(&fa, pipefd[0]);
  posix_spawn_file_actions_addclose(&fa, pipefd[1]);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, "ffmpeg", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(pipefd[1]);
  if (rc != 0) {
    ::close(pipefd[0]);
    fs::remove(tmp, ec);
    message = std::string("could not start ffmpeg: ") + std::strerror(rc);
    return false;
  }
  std::string output;
  char buf[4096];
  bool interrupted = false;
  for (;;) {
    if (stop != nullptr && stop->load()) {
      interrupted = true;
      ::kill(pid, SIGTERM);
      break;
    }
    // Wake up every 50 ms to look at the stop flag.
    pollfd pfd{pipefd[0], POLLIN, 0};
    const int pr = ::poll(&pfd, 1, 50);
    if (pr < 0 && errno == EINTR) continue;
    if (pr == 0) continue;
    const ssize_t k = ::read(pipefd[0], buf, sizeof buf);
    if (k > 0) {
      if (output.size() < 8192) output.append(buf, std::size_t(k));
    } else if (k == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(pipefd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  // A Ctrl-C reaches ffmpeg too (one process group): it then exits 255 just before our flag
  // is seen; either way it is an interruption, not an ffmpeg failure.
  if (interrupted || (stop != nullptr && stop->load())) {
    fs::remove(tmp, ec);
    message = "interrupted while ffmpeg was encoding " + out_path + "; the PNG frames are in " +
              frames_dir;
    return false;
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  while (!output.empty() && (output.back() == '\n' || output.back() == '\r')) output.pop_back();
  if (!ok) {
    fs::remove(tmp, ec);  // (also when ffmpeg failed before writing: our reserved empty file)
    message = "ffmpeg failed encoding " + out_path +
              (WIFEXITED(status) ? " (exit " + std::to_string(WEXITSTATUS(status)) + ")"
                                 : std::string(" (killed by a signal)")) +
              (output.empty() ? "" : ": " + output);
    return false;
  }
  if (!fs::exists(tmp, ec) || fs::file_size(tmp, ec) == 0) {
    fs::remove(tmp, ec);
    message = "ffmpeg wrote no output for " + out_path;
    return false;
  }
  if (!io::rename_into_place(tmp, out_path, message)) return false;
  message = "wrote " + out_path;
  return true;
}

}  // namespace snake::render
