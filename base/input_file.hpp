// The one way snakesim reads a whole input file (issue 26): scene and sweep files, the sweep
// folder's own sweep.json / results.csv / timing.csv, heightfield and gait tables, the CSVs
// that `plot` reads. Before anything is opened the path is stat'ed: what is not a regular file
// is refused (a FIFO blocks open() forever and ignores signals meanwhile; /dev/zero or a
// device never ends; a directory is no file), and so is a file larger than the caller's limit
// (an 8 GB sparse file is refused by its size, not read). The file is then opened with
// O_NONBLOCK, checked again with fstat (a file swapped after the stat), and read up to the
// limit.
#pragma once

#include <cstdint>
#include <string>

namespace snake::io {

struct InputLimit {
  std::uintmax_t max_bytes = 0;  // larger files are refused
  const char* kind = "files";    // named in the message: "the limit of 64 MB for <kind>"
  bool follow_symlinks = true;   // false: a symlink is refused (files snakesim wrote itself)
};

/// Checks `path` without reading it: false with `error` ("cannot open file", "not a regular
/// file (a FIFO)", "file is larger than the limit of 64 MB for scene files (N bytes)", "is a
/// symlink") when it cannot be read as an input within `limit`.
bool check_input_file(const std::string& path, const InputLimit& limit, std::string& error);

/// Reads the whole of `path` into `text` after check_input_file; false with `error` (the
/// same messages, or "cannot read file: <why>").
bool read_input_file(const std::string& path, const InputLimit& limit, std::string& text,
                     std::string& error);

/// "64 MB" for 64 << 20, "1 GB" for 1 << 30 (the limits' own units).
std::string byte_limit_text(std::uintmax_t bytes);

}  // namespace snake::io

namespace snake::io {

/// The deepest nesting of arrays and objects a JSON input may have. nlohmann parses without
/// recursion but copies and compares recursively: a file nested 100,000 deep overflowed the
/// stack. No scene or sweep needs more than a handful of levels.
constexpr int kMaxJsonDepth = 512;

/// False with `error` ("nested more than 512 levels deep (arrays and objects)") when `text`
/// has deeper nesting; a linear scan that skips strings, so it is safe before parsing.
bool check_json_depth(const std::string& text, std::string& error);

}  // namespace snake::io
