// replay.html: the template, three.js and the run's data joined into one page.
#include "render/replay.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "output/output_file.hpp"
#include "render/replay_internal.hpp"

namespace snake::render {
namespace {

bool read_text(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return bool(in) || in.eof();
}

// Text placed inside <script>: a "</" would end the element early (a scene path could hold
// "</script>"), so it is written "<\/", which JSON and JavaScript read as the same text.
std::string script_safe(std::string s) {
  for (std::size_t k = s.find("</"); k != std::string::npos; k = s.find("</", k + 3))
    s.replace(k, 2, "<\\/");
  return s;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// Replaces the one occurrence of `key` in `page`.
bool put(std::string& page, const std::string& key, const std::string& value) {
  const std::size_t k = page.find(key);
  if (k == std::string::npos) return false;
  page.replace(k, key.size(), value);
  return true;
}

}  // namespace

std::string base64(const void* data, std::size_t n) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  std::size_t k = 0;
  for (; k + 2 < n; k += 3) {
    const unsigned v = (unsigned(p[k]) << 16) | (unsigned(p[k + 1]) << 8) | p[k + 2];
    out += abc[v >> 18];
    out += abc[(v >> 12) & 63];
    out += abc[(v >> 6) & 63];
    out += abc[v & 63];
  }
  if (k < n) {
    const unsigned v = (unsigned(p[k]) << 16) | (k + 1 < n ? unsigned(p[k + 1]) << 8 : 0u);
    out += abc[v >> 18];
    out += abc[(v >> 12) & 63];
    out += k + 1 < n ? abc[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

bool three_js_present(std::string& error, const std::string& three_dir) {
  for (const char* f : {"/three.min.js", "/examples/js/controls/OrbitControls.js"}) {
    std::ifstream in(three_dir + f);
    if (!in) {
      error = three_dir + f +
              ": cannot read three.js (install Debian's libjs-three: " + "tools/install_deps.sh)";
      return false;
    }
  }
  return true;
}

bool write_replay(const std::string& run_dir, ReplayResult& result, std::string& error,
                  const std::string& three_dir) {
  namespace fs = std::filesystem;
  result = ReplayResult{};
  std::string three, orbit;
  const std::string three_path = three_dir + "/three.min.js";
  const std::string orbit_path = three_dir + "/examples/js/controls/OrbitControls.js";
  if (!read_text(three_path, three) || !read_text(orbit_path, orbit)) {
    error = (three.empty() ? three_path : orbit_path) +
            ": cannot read three.js (install Debian's libjs-three: tools/install_deps.sh)";
    return false;
  }
  nlohmann::json data;
  if (!replay_data(run_dir, data, result, error)) return false;
  std::string page = replay_template();
  const std::string scene = data["scene"].get<std::string>();
  if (!put(page, "@@TITLE@@", html_escape("snakesim replay: " + scene)) ||
      !put(page, "/*@@THREE@@*/", script_safe(three)) ||
      !put(page, "/*@@ORBIT@@*/", script_safe(orbit)) ||
      !put(page, "@@DATA@@",
           script_safe(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)))) {
    error = "replay template: a placeholder is missing (assets/replay/replay.html)";
    return false;
  }
  result.path = (fs::path(run_dir) / "replay.html").string();
  result.bytes = page.size();
  if (!io::write_file_atomic(result.path, page, error)) {
    result.write_failed = true;
    return false;
  }
  return true;
}

}  // namespace snake::render
