// The browser replay of a run (`snakesim view DIR`): DIR/replay.html, one self-contained page
// that draws the run with three.js (Debian's libjs-three, r111, embedded when the page is
// written; nothing is fetched when it is opened).
//
// What goes in: DIR/scene.json (the resolved scene: snake, obstacles, terrain, ground),
// DIR/trajectory.csv (every sample) and, when present, DIR/contacts.csv (points and forces).
// The drawing is the frames' own: each sample goes through build_render_scene
// (render/render_scene.hpp), whose capsules, colours, obstacles, terrain meshes and follow
// camera the page shows; the page template is assets/replay/replay.html, embedded in the
// library at build time (render/replay_template.cpp.in).
//
// Data layout in the page (a JSON object in a <script type="application/json">): per-sample
// arrays as little-endian float32 in base64: `t` (N), `cg` (3N), `caps` (6nN: S_R then S_F of
// link i at sample k, [m] in I); contacts as `offsets` (uint32, N+1: the contacts of sample k
// are offsets[k] .. offsets[k+1]-1), `p` and `f` (float32, 3 per contact: point [m], force
// [N] = fn n + ft) and `kind` (uint8: 0 ground, 1 obstacle, 2 terrain). 20 s at 100 Hz of the
// paper's snake with contacts is about 3 MB.
#pragma once

#include <cstddef>
#include <string>

namespace snake::render {

/// Where Debian's libjs-three puts three.js (three.min.js, examples/js/controls/).
inline constexpr const char* kThreeJsDir = "/usr/share/javascript/three";

struct ReplayResult {
  std::string path;           // DIR/replay.html
  std::size_t bytes = 0;      // size of the page [bytes]
  int samples = 0;            // trajectory rows drawn
  long contacts = 0;          // contact rows drawn (0 without contacts.csv)
  bool write_failed = false;  // the error is a failed write (exit 3), not bad input (exit 2)
};

/// Writes RUN_DIR/replay.html (through io::write_file_atomic: a temporary renamed when
/// complete). False with `error` naming the file and what is wrong: a missing or unreadable
/// scene.json or trajectory.csv, a trajectory whose link count differs from the scene's, no
/// three.js under `three_dir` (install libjs-three), or a write that failed.
bool write_replay(const std::string& run_dir, ReplayResult& result, std::string& error,
                  const std::string& three_dir = kThreeJsDir);

/// True when three.js is readable under `three_dir`; else false and `error` says what to install
/// (checked by `snakesim run --view` before the run).
bool three_js_present(std::string& error, const std::string& three_dir = kThreeJsDir);

/// The page template (assets/replay/replay.html, embedded at build time).
const char* replay_template();

/// Base64 (RFC 4648, with padding) of `n` bytes.
std::string base64(const void* data, std::size_t n);

}  // namespace snake::render
