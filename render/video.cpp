#include "render/video.hpp"

#include <unistd.h>

#include <cstdlib>
#include <sstream>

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

}  // namespace snake::render
