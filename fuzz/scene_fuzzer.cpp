// libFuzzer target: snake::io::parse_scene on arbitrary bytes must never crash, hang, leak or
// trip a sanitizer, and must either accept the scene or report at least one problem, each as
// "<name>: ...". Built by tools/fuzz.sh (clang++ -fsanitize=fuzzer,address,undefined).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Relative mesh paths resolve against a folder that holds nothing (tools/fuzz.sh passes an
  // empty one in SNAKESIM_FUZZ_BASE), so inputs can only name files that do not exist.
  static const std::string base = [] {
    const char* b = std::getenv("SNAKESIM_FUZZ_BASE");
    return std::string(b ? b : "/nonexistent-snakesim-fuzz");
  }();
  const snake::io::SceneLoad r = snake::io::parse_scene(text, "fuzz.json", base);
  if (r.ok != r.errors.empty()) {
    std::fprintf(stderr, "parse_scene: ok = %d but %zu errors\n", r.ok ? 1 : 0, r.errors.size());
    std::abort();
  }
  for (const std::string& e : r.errors) {
    if (e.rfind("fuzz.json: ", 0) != 0) {
      std::fprintf(stderr, "parse_scene: error line without the file name: %s\n", e.c_str());
      std::abort();
    }
  }
  if (r.ok && (r.scene.model.n < 1 || !(r.scene.options.step.dt > 0.0))) {
    std::fprintf(stderr, "parse_scene: accepted a scene with n = %d, dt = %g\n", r.scene.model.n,
                 r.scene.options.step.dt);
    std::abort();
  }
  return 0;
}
