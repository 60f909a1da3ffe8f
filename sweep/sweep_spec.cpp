// Sweep files: parsing, case expansion, per-case scenes (sweep/sweep_spec.hpp).
#include "sweep/sweep_spec.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "base/input_file.hpp"
#include "base/json_text.hpp"
#include "scene/scene_limits.hpp"

namespace snake::io {
namespace {

using ojson = nlohmann::ordered_json;
using json = nlohmann::json;
namespace fs = std::filesystem;

// Uniform in [0, 1) from the top 53 bits (the same numbers on every platform).
double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// SplitMix64: decorrelates the streams of (seed, stream).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// FNV-1a, 64 bits: the fingerprint of the scene file's content in sweep.json (not a
// security hash: it tells a resumed sweep that the scene was edited since).
std::string fnv1a64_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

struct Axis {
  std::string key;
  std::vector<ojson> values;  // listed values (grid; random picks one)
  bool range = false;
  double from = 0.0, to = 0.0;
  long steps = 0;
  bool log = false;
};

bool finite_number(const ojson& v) { return v.is_number() && std::isfinite(v.get<double>()); }

bool read_axis(const std::string& key, const ojson& v, bool random, Axis& a,
               const std::string& file, std::vector<std::string>& errors) {
  const std::string field = file + ": axes." + key + ": ";
  a.key = key;
  if (key.empty()) {
    errors.push_back(file + ": axes: an axis key must not be empty");
    return false;
  }
  if (v.is_array()) {
    if (v.empty()) {
      errors.push_back(field + "must list at least one value");
      return false;
    }
    a.values.assign(v.begin(), v.end());
    return true;
  }
  if (!v.is_object()) {
    errors.push_back(field +
                     "must be an array of values or {\"from\", \"to\", \"steps\", \"log\"}");
    return false;
  }
  a.range = true;
  bool ok = true;
  for (auto it = v.begin(); it != v.end(); ++it)
    if (it.key() != "from" && it.key() != "to" && it.key() != "steps" && it.key() != "log") {
      errors.push_back(field + it.key() + ": unknown field");
      ok = false;
    }
  for (const char* k : {"from", "to"}) {
    if (!v.contains(k)) {
      errors.push_back(field + k + ": required field missing");
      ok = false;
    } else if (!finite_number(v[k])) {
      errors.push_back(field + k + ": must be a finite number");
      ok = false;
    }
  }
  if (v.contains("log")) {
    if (!v["log"].is_boolean()) {
      errors.push_back(field + "log: must be true or false");
      ok = false;
    } else {
      a.log = v["log"].get<bool>();
    }
  }
  if (v.contains("steps")) {
    const ojson& s = v["steps"];
    if (!s.is_number_integer() || s.get<long long>() < 1 || s.get<long long>() > kMaxSweepCases) {
      errors.push_back(field + "steps: must be an integer from 1 to " +
                       std::to_string(kMaxSweepCases));
      ok = false;
    } else {
      a.steps = static_cast<long>(s.get<long long>());
    }
  } else if (!random) {
    errors.push_back(field + "steps: required field missing (grid mode)");
    ok = false;
  }
  if (!ok) return false;
  a.from = v["from"].get<double>();
  a.to = v["to"].get<double>();
  if (a.log && !(a.from > 0.0 && a.to > 0.0)) {
    errors.push_back(field + "from, to: must be > 0 with \"log\": true");
    return false;
  }
  if (!random) {
    for (long k = 0; k < a.steps; ++k) {
      const double s =
          a.steps == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(a.steps - 1);
      double x = a.log ? a.from * std::pow(a.to / a.from, s) : a.from + s * (a.to - a.from);
      if (k == a.steps - 1 && a.steps > 1) x = a.to;  // the end point exactly
      if (k == 0) x = a.from;
      a.values.push_back(x);
    }
  }
  return true;
}

// A sweep file or its scene: a regular file within the scene files' size limit
// (base/input_file.hpp), so a FIFO, /dev/zero or an 8 GB file is refused before it is read.
std::string read_text(const std::string& path, const char* kind, std::string& error) {
  std::string text;
  if (!read_input_file(path, {kMaxSceneFileBytes, kind}, text, error)) error = path + ": " + error;
  return text;
}

}  // namespace

bool load_sweep(const std::string& path, const std::vector<SceneOverride>& cli_set, SweepPlan& plan,
                std::vector<std::string>& errors) {
  const size_t before = errors.size();
  plan = SweepPlan();
  plan.sweep_path = path;
  std::string error;
  const std::string text = read_text(path, "sweep files", error);
  if (!error.empty()) {
    errors.push_back(error);
    return false;
  }
  if (!check_json_depth(text, error)) {
    errors.push_back(path + ": " + error);
    return false;
  }
  ojson root;
  try {
    root = ojson::parse(text);
  } catch (const ojson::exception& e) {
    std::string what = e.what();
    const size_t p = what.find("] ");
    errors.push_back(path +
                     ": invalid JSON: " + (p == std::string::npos ? what : what.substr(p + 2)));
    return false;
  }
  if (!root.is_object()) {
    errors.push_back(path + ": the sweep must be a JSON object");
    return false;
  }
  static const std::set<std::string> known = {"description", "scene", "set",     "axes",   "mode",
                                              "samples",     "seed",  "repeats", "perturb"};
  for (auto it = root.begin(); it != root.end(); ++it)
    if (known.count(it.key()) == 0) errors.push_back(path + ": " + it.key() + ": unknown field");

  // scene
  if (!root.contains("scene")) {
    errors.push_back(path + ": scene: required field missing");
  } else if (!root["scene"].is_string() || root["scene"].get<std::string>().empty()) {
    errors.push_back(path + ": scene: must be a file name");
  } else {
    fs::path p = root["scene"].get<std::string>();
    if (p.is_relative()) p = fs::path(path).parent_path() / p;
    std::error_code ec;
    const fs::path abs = fs::absolute(p, ec);
    plan.scene_path = (ec ? p : abs).lexically_normal().string();
    std::string e;
    plan.scene_text = read_text(plan.scene_path, "scene files", e);
    if (!e.empty()) errors.push_back(path + ": scene: " + e);
  }

  // mode, samples, seed, repeats
  if (root.contains("mode")) {
    if (!root["mode"].is_string() ||
        (root["mode"].get<std::string>() != "grid" && root["mode"].get<std::string>() != "random"))
      errors.push_back(path + ": mode: must be \"grid\" or \"random\"");
    else
      plan.mode = root["mode"].get<std::string>();
  }
  const bool random = plan.mode == "random";
  auto integer = [&](const char* key, long long lo, long long hi, long long def) {
    if (!root.contains(key)) return def;
    const ojson& v = root[key];
    if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi) {
      errors.push_back(path + ": " + key + ": must be an integer from " + std::to_string(lo) +
                       " to " + std::to_string(hi));
      return def;
    }
    return v.get<long long>();
  };
  const long long samples = integer("samples", 0, kMaxSweepCases, 0);
  if (random && samples < 1) errors.push_back(path + ": samples: must be >= 1 in random mode");
  plan.seed =
      static_cast<std::uint64_t>(integer("seed", 0, std::numeric_limits<long long>::max(), 1));
  plan.repeats = static_cast<int>(integer("repeats", 1, 10000, 1));

  // perturb
  ojson perturb = ojson::object();
  if (root.contains("perturb")) {
    const ojson& p = root["perturb"];
    if (!p.is_object()) {
      errors.push_back(path + ": perturb: must be an object");
    } else {
      for (auto it = p.begin(); it != p.end(); ++it) {
        if (it.key() == "obstacle_seed") {
          if (!it.value().is_boolean())
            errors.push_back(path + ": perturb.obstacle_seed: must be true or false");
          else
            plan.perturb_obstacle_seed = it.value().get<bool>();
        } else if (it.key() != "position_m" && it.key() != "heading_deg") {
          errors.push_back(path + ": perturb." + it.key() + ": unknown field");
        } else if (!finite_number(it.value()) || it.value().get<double>() < 0.0) {
          errors.push_back(path + ": perturb." + it.key() + ": must be a finite number >= 0");
        } else {
          (it.key() == "position_m" ? plan.perturb_position : plan.perturb_heading_deg) =
              it.value().get<double>();
        }
      }
    }
  }

  // set: the file's, then the command line's
  ojson set = ojson::object();
  if (root.contains("set")) {
    if (!root["set"].is_object()) {
      errors.push_back(path + ": set: must be an object of \"KEY.PATH\": value");
    } else {
      for (auto it = root["set"].begin(); it != root["set"].end(); ++it) set[it.key()] = it.value();
    }
  }
  for (const SceneOverride& o : cli_set)
    set[o.path] = ojson::parse(json_text(override_value(o.value)));
  for (auto it = set.begin(); it != set.end(); ++it)
    plan.set.push_back({it.key(), json_text(it.value())});

  // axes
  std::vector<Axis> axes;
  if (root.contains("axes")) {
    if (!root["axes"].is_object()) {
      errors.push_back(path + ": axes: must be an object of \"KEY.PATH\": values");
    } else {
      for (auto it = root["axes"].begin(); it != root["axes"].end(); ++it) {
        Axis a;
        if (read_axis(it.key(), it.value(), random, a, path, errors)) axes.push_back(a);
        plan.axes.push_back(it.key());
      }
    }
  }
  if (errors.size() != before) return false;

  // cases
  if (!random) {
    long count = 1;
    for (const Axis& a : axes) {
      if (static_cast<double>(count) * static_cast<double>(a.values.size()) > kMaxSweepCases) {
        errors.push_back(path + ": axes: more than " + std::to_string(kMaxSweepCases) + " cases");
        return false;
      }
      count *= static_cast<long>(a.values.size());
    }
    plan.cases.resize(static_cast<size_t>(count));
    for (long c = 0; c < count; ++c) {
      long rest = c;
      std::vector<std::string> values(axes.size());
      for (size_t k = axes.size(); k-- > 0;) {  // the last axis varies fastest
        const long m = static_cast<long>(axes[k].values.size());
        values[k] = json_text(axes[k].values[static_cast<size_t>(rest % m)]);
        rest /= m;
      }
      plan.cases[static_cast<size_t>(c)] = std::move(values);
    }
  } else {
    std::mt19937_64 g(mix(plan.seed));
    plan.cases.resize(static_cast<size_t>(samples));
    for (auto& values : plan.cases) {
      for (const Axis& a : axes) {
        const double u = uniform01(g);
        if (!a.range) {
          size_t k = static_cast<size_t>(u * static_cast<double>(a.values.size()));
          if (k >= a.values.size()) k = a.values.size() - 1;
          values.push_back(json_text(a.values[k]));
        } else {
          const double x =
              a.log ? a.from * std::pow(a.to / a.from, u) : a.from + u * (a.to - a.from);
          values.push_back(json_text(ojson(x)));
        }
      }
    }
  }

  // The resolved sweep: everything that decides the rows (not -j, not --keep-runs).
  ojson r;
  r["scene"] = plan.scene_path;
  // The scene's content, not only its name: a rerun after the scene file changed is
  // another sweep (cmd_sweep refuses to resume it, naming the difference).
  r["scene_fnv1a64"] = fnv1a64_hex(plan.scene_text);
  r["set"] = set;
  ojson ax = ojson::object();
  for (const Axis& a : axes) {
    if (a.range) {
      ojson o = {{"from", a.from}, {"to", a.to}, {"log", a.log}};
      if (!random) o["steps"] = a.steps;
      ax[a.key] = o;
    } else {
      ax[a.key] = a.values;
    }
  }
  r["axes"] = ax;
  r["mode"] = plan.mode;
  r["samples"] = samples;
  r["seed"] = plan.seed;
  r["repeats"] = plan.repeats;
  r["perturb"] = {{"position_m", plan.perturb_position},
                  {"heading_deg", plan.perturb_heading_deg},
                  {"obstacle_seed", plan.perturb_obstacle_seed}};
  ojson cases = ojson::array();
  for (const auto& values : plan.cases) {
    ojson c = ojson::object();
    for (size_t k = 0; k < values.size(); ++k) c[plan.axes[k]] = ojson::parse(values[k]);
    cases.push_back(c);
  }
  r["cases"] = cases;
  plan.resolved_json = json_text(r, 2) + "\n";
  if (plan.cases.empty()) {
    errors.push_back(path + ": the sweep has no cases");
    return false;
  }
  if (plan.jobs() > kMaxSweepRuns) {
    errors.push_back(path + ": repeats: " + std::to_string(plan.cases.size()) + " cases x " +
                     std::to_string(plan.repeats) + " repeats = " + std::to_string(plan.jobs()) +
                     " runs, more than the limit of " + std::to_string(kMaxSweepRuns) +
                     " runs of one sweep");
    return false;
  }
  return true;
}

std::string sweep_difference(const std::string& before, const std::string& now) {
  const ojson a = ojson::parse(before, nullptr, false), b = ojson::parse(now, nullptr, false);
  if (a.is_discarded() || !a.is_object() || !b.is_object())
    return "its sweep.json is not one that snakesim sweep wrote";
  std::string why;
  auto add = [&](const std::string& s) { why += (why.empty() ? "" : "; ") + s; };
  auto text = [](const ojson& o, const char* k) {
    return o.contains(k) ? (o[k].is_string() ? o[k].get<std::string>() : json_text(o[k])) : "none";
  };
  for (auto it = b.begin(); it != b.end(); ++it) {
    const std::string& k = it.key();
    if (a.contains(k) && a[k] == it.value()) continue;
    if (k == "scene_fnv1a64")
      add("the scene file's content changed since (scene_fnv1a64 " + text(a, "scene_fnv1a64") +
          ", now " + text(b, "scene_fnv1a64") + ")");
    else if (k == "scene" || k == "mode" || k == "seed" || k == "repeats" || k == "samples")
      add(k + ": " + text(a, k.c_str()) + ", now " + text(b, k.c_str()));
    else
      add(k + " differs");
  }
  for (auto it = a.begin(); it != a.end(); ++it)
    if (!b.contains(it.key())) add(it.key() + " differs");
  return why.empty() ? "its sweep.json is formatted differently" : why;
}

void perturbation(const SweepPlan& plan, int repeat, double& dx, double& dy, double& dheading_deg) {
  dx = dy = dheading_deg = 0.0;
  if (repeat <= 0) return;
  std::mt19937_64 g(mix(mix(plan.seed) ^ static_cast<std::uint64_t>(repeat)));
  dx = plan.perturb_position * (2.0 * uniform01(g) - 1.0);
  dy = plan.perturb_position * (2.0 * uniform01(g) - 1.0);
  dheading_deg = plan.perturb_heading_deg * (2.0 * uniform01(g) - 1.0);
}

SceneLoad case_scene(const SweepPlan& plan, long case_index, int repeat) {
  std::vector<SceneOverride> axis_set;
  const auto& values = plan.cases[static_cast<size_t>(case_index)];
  for (size_t k = 0; k < values.size(); ++k) axis_set.push_back({plan.axes[k], values[k]});
  double dx = 0.0, dy = 0.0, dh = 0.0;
  perturbation(plan, repeat, dx, dy, dh);
  auto edit = [&](json& root, std::vector<std::string>& errors) {
    apply_overrides(root, plan.set, errors);
    std::vector<std::string> axis_errors;
    apply_overrides(root, axis_set, axis_errors);
    for (std::string& e : axis_errors) e = "axes." + e.substr(6);  // "--set K: m" -> "axes.K: m"
    errors.insert(errors.end(), axis_errors.begin(), axis_errors.end());
    if (repeat <= 0) return;
    if (plan.perturb_obstacle_seed && root.contains("obstacle_field") &&
        root["obstacle_field"].is_object()) {
      json& seed = root["obstacle_field"]["seed"];
      if (seed.is_null()) seed = 1;
      if (seed.is_number_integer()) seed = seed.get<long long>() + repeat;
    }
    // The perturbed start, added to what the scene (after the overrides) says.
    // A scene without snake.start starts at the defaults: perturb those (issue 25).
    if (root.is_object() && !root.contains("snake")) root["snake"] = json::object();
    if (!root.is_object() || !root["snake"].is_object()) return;  // validation reports it
    json& start = root["snake"]["start"];
    if (start.is_null()) start = json::object();
    if (!start.is_object()) return;  // validation reports it
    json& pos = start["position"];
    if (pos.is_null()) pos = json::array({0.0, 0.0});
    if (pos.is_array() && pos.size() == 2 && pos[0].is_number() && pos[1].is_number())
      pos = json::array({pos[0].get<double>() + dx, pos[1].get<double>() + dy});
    json& heading = start["heading_deg"];
    if (heading.is_null()) heading = 0.0;
    if (heading.is_number()) heading = heading.get<double>() + dh;
  };
  SceneLoad r = parse_scene(plan.scene_text, plan.scene_path,
                            fs::path(plan.scene_path).parent_path().string(), edit);
  attribute_errors(plan.scene_path, axis_set, r.errors, "axes.");
  attribute_errors(plan.scene_path, plan.set, r.errors, "--set ");
  return r;
}

std::string axis_cell(const std::string& value_json) {
  const json v = json::parse(value_json, nullptr, false);
  std::string s;
  if (v.is_number_integer()) {
    s = json_text(v);
  } else if (v.is_number_float()) {
    s = json_text(v);  // the shortest text that reads back as the same double (0.6, not 0.59999...)
  } else if (v.is_string()) {
    s = v.get<std::string>();
    // A line break or other control character stays escaped (the JSON text): a results.csv
    // row is one line, so a resume can read it back (issue 26).
    for (unsigned char c : s)
      if (c < 0x20) {
        s = json_text(v);
        break;
      }
  } else {
    s = json_text(v);
  }
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

bool check_sweep_axes(const SweepPlan& plan, std::vector<std::string>& errors) {
  SceneLoad base =
      parse_scene(plan.scene_text, plan.scene_path,
                  std::filesystem::path(plan.scene_path).parent_path().string(), plan.set);
  if (!base.ok) {
    errors.insert(errors.end(), base.errors.begin(), base.errors.end());
    return false;
  }
  for (size_t k = 0; k < plan.axes.size(); ++k) {
    std::vector<SceneOverride> set = plan.set;
    set.push_back({plan.axes[k], plan.cases[0][k]});
    SceneLoad one = parse_scene(plan.scene_text, plan.scene_path,
                                std::filesystem::path(plan.scene_path).parent_path().string(), set);
    const std::string unknown = "--set " + plan.axes[k] + ": unknown field";
    for (const std::string& e : one.errors)
      if (e == unknown)
        errors.push_back(plan.sweep_path + ": axes." + plan.axes[k] +
                         ": not a field of the scene (" + plan.scene_path + ")");
  }
  return errors.empty();
}

}  // namespace snake::io
