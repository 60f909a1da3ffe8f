// The reader of a scene file's JSON objects (scene/scene.cpp and its sections): each getter checks
// one field's type and bounds, reports a problem as "<file>: <field>: <message>", and reading goes
// on, so one load reports every problem of a file.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace snake::io {

using json = nlohmann::json;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

/// The problems of one scene file: "<file>: <field>: <message>" lines, and the table of keys
/// the loader looked up (SceneLoad::keys).
class Errors {
 public:
  Errors(std::string file, std::vector<std::string>& out, std::set<std::string>* keys = nullptr)
      : file_(std::move(file)), out_(out), keys_(keys) {}
  void add(const std::string& field, const std::string& message) {
    out_.push_back(file_ + ": " + field + ": " + message);
  }
  /// Records a key path the loader looked up, indices as [] ("obstacles[3].radius" ->
  /// "obstacles[].radius").
  void consulted(const std::string& field);
  void add_file(const std::string& message) { out_.push_back(file_ + ": " + message); }
  size_t count() const { return out_.size(); }

 private:
  std::string file_;
  std::vector<std::string>& out_;
  std::set<std::string>* keys_;
};

enum class Bound { Any, Positive, NonNegative };

/// "\"s\"", for quoting a value in a message.
std::string in_quotes(const std::string& s);

/// Reads one JSON object of the scene. Each getter marks its key as known and returns true
/// when the key was absent (the default stays) or held a valid value; finish() reports the
/// keys nobody asked for. A reader of an absent section (obj == nullptr) reads defaults only.
class ObjectReader {
 public:
  ObjectReader(const json* obj, std::string path, Errors& err)
      : obj_(obj), path_(std::move(path)), err_(err) {}

  std::string field(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const std::string& path() const { return path_; }

  /// The value of `key`, or nullptr when absent; marks the key as known.
  const json* get(const std::string& key);

  /// A finite number within `bound`, stored as x * factor.
  bool number(const std::string& key, double& out, Bound bound, double factor = 1.0);
  /// A number (every link) or an array of `n` numbers (link 1 = tail first): an array is
  /// stored in `per_link`, each value checked like number().
  bool number_or_links(const std::string& key, double& out, std::vector<double>& per_link, int n,
                       Bound bound);
  bool integer(const std::string& key, int& out, int min,
               int max = std::numeric_limits<int>::max());
  /// An integer in [min, max] of 64 bits (seeds, counts).
  bool integer64(const std::string& key, std::int64_t& out, std::int64_t min, std::int64_t max);
  bool boolean(const std::string& key, bool& out);
  /// A string member; `present` tells whether it was there.
  bool string(const std::string& key, std::string& out, bool* present = nullptr);

  template <int N>
  bool vector(const std::string& key, Eigen::Matrix<double, N, 1>& out) {
    const json* v = get(key);
    if (v == nullptr) return true;
    const std::string what = "must be an array of " + std::to_string(N) + " numbers";
    if (!v->is_array() || v->size() != N) return fail(key, what);
    Eigen::Matrix<double, N, 1> x;
    for (int k = 0; k < N; ++k) {
      const json& e = (*v)[static_cast<size_t>(k)];
      if (!e.is_number()) return fail(key, what);
      x[k] = e.get<double>();
      if (!std::isfinite(x[k])) return fail(key, "must contain finite numbers only");
    }
    out = x;
    return true;
  }

  /// False, reported as "required field missing", when `key` is absent.
  bool require(const std::string& key);
  /// The file `name` (the value of `key`) named in the scene: relative names against the scene
  /// file's folder (base_dir, "" for the working folder), made absolute and normal into `path`.
  /// False, reported as "Unable to open file \"name\"", when it is not a regular file.
  bool existing_file(const std::string& key, const std::string& name, const std::string& base_dir,
                     std::string& path);

  /// A nested object: absent gives a reader of defaults; anything but an object is an error.
  ObjectReader object(const std::string& key, bool* ok = nullptr);

  bool fail(const std::string& key, const std::string& message) {
    err_.add(field(key), message);
    return false;
  }

  void finish() const;
  /// The number of problems reported so far (of the whole file): a section is valid when the
  /// count has not grown while it was read.
  size_t error_count() const { return err_.count(); }

 private:
  const json* obj_;
  std::string path_;
  Errors& err_;
  std::set<std::string> known_;
};

}  // namespace snake::io
