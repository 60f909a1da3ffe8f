#include "base/plugin.hpp"

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#ifndef SNAKESIM_INSTALL_LIBDIR
#define SNAKESIM_INSTALL_LIBDIR "lib"
#endif

namespace snake::io {

namespace {

// The folder of the executable or shared object this function is linked into: a plugin's own
// path from the loader, the executable's from /proc/self/exe (the loader knows it only as argv[0]).
std::string folder_of_this_binary() {
  Dl_info info{};
  link_map* lm = nullptr;
  if (dladdr1(reinterpret_cast<void*>(&plugin_symbol), &info, reinterpret_cast<void**>(&lm),
              RTLD_DL_LINKMAP) == 0)
    return ".";
  std::string path;
  if (lm != nullptr && lm->l_name != nullptr && lm->l_name[0] != '\0') {
    path = lm->l_name;
  } else {
    std::error_code ec;
    path = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  }
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::vector<std::string> search_folders() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("SNAKESIM_PLUGIN_DIR"); env != nullptr && *env != '\0')
    dirs.emplace_back(env);
  const std::string here = folder_of_this_binary();
  dirs.push_back(here);
  dirs.push_back(here + "/../" SNAKESIM_INSTALL_LIBDIR "/snakesim");
  return dirs;
}

}  // namespace

void* plugin_symbol(const std::string& name, const char* symbol, std::string& error) {
  static std::mutex m;
  static std::map<std::string, void*> handles;  // never closed: objects of a plugin outlive calls
  const std::lock_guard<std::mutex> lock(m);
  void*& h = handles[name];
  const std::string file = "snakesim_" + name + ".so";
  if (h == nullptr) {
    std::string tried, last;
    for (const std::string& dir : search_folders()) {
      const std::string path = dir + "/" + file;
      tried += (tried.empty() ? "" : ", ") + dir;
      h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (h != nullptr) break;
      if (const char* e = dlerror()) last = e;
    }
    if (h == nullptr) {
      error = "the " + name + " plugin " + file + " could not be loaded (looked in " + tried +
              "; SNAKESIM_PLUGIN_DIR overrides): " + last;
      return nullptr;
    }
  }
  void* s = dlsym(h, symbol);
  if (s == nullptr) error = "the " + name + " plugin " + file + " has no " + symbol;
  return s;
}

}  // namespace snake::io
