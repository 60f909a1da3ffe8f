// --set KEY.PATH=VALUE: edits of the scene's JSON before it is read (scene/scene_override.hpp).
#include "scene/scene_override.hpp"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

#include "base/json_text.hpp"

namespace snake::io {
namespace {

using json = nlohmann::json;

std::vector<std::string> components(const std::string& path) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    out.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return out;
}

bool is_index(const std::string& c) {
  return !c.empty() && c.size() < 10 &&
         std::all_of(c.begin(), c.end(), [](unsigned char ch) { return std::isdigit(ch) != 0; });
}

}  // namespace

bool parse_override(const std::string& arg, SceneOverride& out, std::string& error) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos) {
    error = "--set " + arg + ": expected KEY.PATH=VALUE (e.g. --set gait.amplitude_deg=20)";
    return false;
  }
  out.path = arg.substr(0, eq);
  out.value = arg.substr(eq + 1);
  for (const std::string& c : components(out.path)) {
    if (c.empty()) {
      error = "--set " + out.path + ": empty key in the path (expected KEY.PATH=VALUE)";
      return false;
    }
  }
  return true;
}

json override_value(const std::string& text) {
  json v = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (v.is_discarded()) return json(text);
  return v;
}

bool set_path(json& root, const std::string& path, const json& value, std::string& error) {
  const std::vector<std::string> keys = components(path);
  json* node = &root;
  std::string where;  // the path walked so far, as the scene's field name
  for (size_t k = 0; k < keys.size(); ++k) {
    const std::string& key = keys[k];
    const bool last = k + 1 == keys.size();
    if (node->is_null()) *node = is_index(key) ? json::array() : json::object();  // created
    json* next = nullptr;
    if (node->is_object()) {
      next = &(*node)[key];
      where += (where.empty() ? "" : ".") + key;
    } else if (node->is_array()) {
      if (!is_index(key)) {
        error = (where.empty() ? std::string("the scene") : where) +
                " is an array: expected an index, got \"" + key + "\"";
        return false;
      }
      const size_t i = std::stoul(key);
      if (i > node->size()) {
        error = where + " has " + std::to_string(node->size()) + " elements: index " + key +
                " is beyond the end (" + std::to_string(node->size()) + " appends)";
        return false;
      }
      if (i == node->size()) node->push_back(json());
      next = &(*node)[i];
      where += "[" + key + "]";
    } else {
      error = where + " is not an object or an array (it is " + json_text(*node) + ")";
      return false;
    }
    if (last) *next = value;
    node = next;
  }
  return true;
}

void apply_overrides(json& root, const std::vector<SceneOverride>& overrides,
                     std::vector<std::string>& errors, const std::string& label) {
  for (const SceneOverride& o : overrides) {
    std::string e;
    if (!set_path(root, o.path, override_value(o.value), e))
      errors.push_back(label + o.path + ": " + e);
  }
}

std::string field_of_path(const std::string& path) {
  std::string out;
  for (const std::string& c : components(path)) {
    if (is_index(c) && !out.empty())
      out += "[" + c + "]";
    else
      out += (out.empty() ? "" : ".") + c;
  }
  return out;
}

void attribute_errors(const std::string& name, const std::vector<SceneOverride>& overrides,
                      std::vector<std::string>& errors, const std::string& label) {
  const std::string prefix = name + ": ";
  for (std::string& line : errors) {
    if (line.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = line.substr(prefix.size());  // "<field>: message"
    const size_t colon = rest.find(": ");
    if (colon == std::string::npos) continue;
    const std::string field = rest.substr(0, colon);
    // The last override that set this field or a section holding it.
    for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
      const std::string f = field_of_path(it->path);
      if (field == f) {
        line = label + it->path + rest.substr(colon);
        break;
      }
      if (field.size() > f.size() && field.compare(0, f.size(), f) == 0 &&
          (field[f.size()] == '.' || field[f.size()] == '[')) {
        line = label + it->path + ": " + rest;
        break;
      }
      // An unknown section the override made on its way (snake.foo of --set snake.foo.bar):
      // the override's key is unknown, not the scene file's.
      if (rest.substr(colon) == ": unknown field" && f.size() > field.size() &&
          f.compare(0, field.size(), field) == 0 &&
          (f[field.size()] == '.' || f[field.size()] == '[')) {
        line = label + it->path + ": unknown field";
        break;
      }
    }
  }
}

namespace {
SceneEdit override_edit(const std::vector<SceneOverride>& overrides, const std::string& label) {
  return [&overrides, &label](json& root, std::vector<std::string>& errors) {
    apply_overrides(root, overrides, errors, label);
  };
}
}  // namespace

SceneLoad load_scene(const std::string& path, const std::vector<SceneOverride>& overrides,
                     const std::string& label) {
  if (overrides.empty()) return load_scene(path);
  SceneLoad r = load_scene(path, override_edit(overrides, label));
  attribute_errors(path, overrides, r.errors, label);
  return r;
}

SceneLoad parse_scene(const std::string& text, const std::string& name, const std::string& base_dir,
                      const std::vector<SceneOverride>& overrides, const std::string& label) {
  SceneLoad r = parse_scene(text, name, base_dir, override_edit(overrides, label));
  attribute_errors(name, overrides, r.errors, label);
  return r;
}

}  // namespace snake::io
