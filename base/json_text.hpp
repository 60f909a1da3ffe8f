// The one way snakesim turns JSON into text (issue 26). A string that is not valid UTF-8 (an
// --out path, a scene path or a `--set description=` with a Latin-1 byte) has each invalid
// byte replaced by U+FFFD, so every JSON file written (summary.json, scene.json, sweep.json,
// columns.json) stays valid UTF-8 where nlohmann's plain dump() threw type_error 316 after
// the whole run.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace snake::io {

/// j.dump(indent) with invalid UTF-8 replaced by U+FFFD (indent -1: compact).
template <class Json>
std::string json_text(const Json& j, int indent = -1) {
  return j.dump(indent, ' ', false, Json::error_handler_t::replace);
}

}  // namespace snake::io
