// Scene overrides from the command line: `--set KEY.PATH=VALUE` (README.md, "Scene files").
// KEY.PATH is a dotted path into the scene's JSON; a component that is a number indexes an
// array (`obstacles.2.radius`; the index one past the end appends). VALUE is parsed as JSON,
// else taken as a string (`gait.type=none`). Overrides are applied to the parsed file before it
// is read, so they are validated exactly like the file; a problem with an overridden field is
// reported as "--set KEY.PATH: <message>".
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace snake::io {

struct SceneOverride {
  std::string path;   // dotted, as given: "obstacles.2.radius"
  std::string value;  // the text after '='
};

/// Splits "KEY.PATH=VALUE"; false with `error` ("--set ARG: ...") when it has no '=' or an
/// empty path or component.
bool parse_override(const std::string& arg, SceneOverride& out, std::string& error);

/// The value of an override: JSON if it parses as JSON, else the text as a string.
nlohmann::json override_value(const std::string& text);

/// Sets `value` at the dotted `path` in `root`, creating objects on the way; false with
/// `error` ("<what is wrong>") when a component meets a value that is not an object or array,
/// or an array index is not a number or beyond the end.
bool set_path(nlohmann::json& root, const std::string& path, const nlohmann::json& value,
              std::string& error);

/// Applies the overrides in order; one "--set KEY.PATH: ..." line per failure (`label`
/// replaces "--set ").
void apply_overrides(nlohmann::json& root, const std::vector<SceneOverride>& overrides,
                     std::vector<std::string>& errors, const std::string& label = "--set ");

/// The scene's field name of a dotted path, as validation errors write it:
/// "obstacles.2.radius" -> "obstacles[2].radius".
std::string field_of_path(const std::string& path);

/// Rewrites validation errors "<name>: <field>: msg" whose field is an override's path (or lies
/// under it) to "--set KEY.PATH: msg" ("--set KEY.PATH: <field>: msg" under it); `label`
/// replaces "--set " (a sweep's axes use "axes.").
void attribute_errors(const std::string& name, const std::vector<SceneOverride>& overrides,
                      std::vector<std::string>& errors, const std::string& label = "--set ");

/// load_scene / parse_scene with the overrides applied before validation; their problems are
/// named "<label>KEY.PATH: ..." (the Python module's load_scene uses "overrides.").
SceneLoad load_scene(const std::string& path, const std::vector<SceneOverride>& overrides,
                     const std::string& label = "--set ");
SceneLoad parse_scene(const std::string& text, const std::string& name, const std::string& base_dir,
                      const std::vector<SceneOverride>& overrides,
                      const std::string& label = "--set ");

}  // namespace snake::io
