#include "scene/scene_reader.hpp"

#include <cstdint>
#include <filesystem>
#include <limits>
#include <system_error>

namespace snake::io {

namespace fs = std::filesystem;

void Errors::consulted(const std::string& field) {
  if (keys_ == nullptr) return;
  std::string k;
  for (size_t i = 0; i < field.size(); ++i) {
    k += field[i];
    if (field[i] == '[') {
      while (i + 1 < field.size() && field[i + 1] != ']') ++i;
    }
  }
  keys_->insert(k);
}

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

const json* ObjectReader::get(const std::string& key) {
  known_.insert(key);
  err_.consulted(field(key));
  if (obj_ == nullptr) return nullptr;
  auto it = obj_->find(key);
  return it == obj_->end() ? nullptr : &*it;
}

bool ObjectReader::number(const std::string& key, double& out, Bound bound, double factor) {
  const json* v = get(key);
  if (v == nullptr) return true;
  if (!v->is_number()) return fail(key, "must be a number");
  const double x = v->get<double>();
  if (!std::isfinite(x)) return fail(key, "must be a finite number");
  if (bound == Bound::Positive && !(x > 0.0)) return fail(key, "must be > 0");
  if (bound == Bound::NonNegative && !(x >= 0.0)) return fail(key, "must be >= 0");
  out = x * factor;
  return true;
}

bool ObjectReader::number_or_links(const std::string& key, double& out,
                                   std::vector<double>& per_link, int n, Bound bound) {
  const json* v = get(key);
  if (v == nullptr || v->is_number()) return number(key, out, bound);
  if (n <= 0 && v->is_array()) return true;  // snake.links is invalid (reported already)
  if (!v->is_array())
    return fail(key,
                "must be a number or an array of " + std::to_string(n) + " numbers (one per link)");
  if (v->size() != static_cast<size_t>(n))
    return fail(key, "must have " + std::to_string(n) +
                         " elements (one per link, snake.links), not " + std::to_string(v->size()));
  std::vector<double> x(static_cast<size_t>(n));
  bool ok = true;
  for (size_t k = 0; k < v->size(); ++k) {
    const json& e = (*v)[k];
    const std::string f = field(key) + "[" + std::to_string(k) + "]";
    if (!e.is_number() || !std::isfinite(e.get<double>())) {
      err_.add(f, "must be a finite number");
      ok = false;
      continue;
    }
    x[k] = e.get<double>();
    if (bound == Bound::Positive && !(x[k] > 0.0)) {
      err_.add(f, "must be > 0");
      ok = false;
    } else if (bound == Bound::NonNegative && !(x[k] >= 0.0)) {
      err_.add(f, "must be >= 0");
      ok = false;
    }
  }
  if (ok) per_link = std::move(x);
  return ok;
}

bool ObjectReader::integer(const std::string& key, int& out, int min, int max) {
  const json* v = get(key);
  if (v == nullptr) return true;
  if (!v->is_number()) return fail(key, "must be an integer");
  double x = 0.0;
  if (v->is_number_unsigned()) {
    const std::uint64_t u = v->get<std::uint64_t>();
    x = u > static_cast<std::uint64_t>(std::numeric_limits<int>::max())
            ? static_cast<double>(std::numeric_limits<int>::max()) + 1.0
            : static_cast<double>(u);
  } else if (v->is_number_integer()) {
    x = static_cast<double>(v->get<std::int64_t>());
  } else {
    x = v->get<double>();
    if (!std::isfinite(x) || x != std::floor(x)) return fail(key, "must be an integer");
  }
  if (x < min) return fail(key, "must be >= " + std::to_string(min));
  if (x > max) return fail(key, "must be <= " + std::to_string(max));
  out = static_cast<int>(x);
  return true;
}

bool ObjectReader::integer64(const std::string& key, std::int64_t& out, std::int64_t min,
                             std::int64_t max) {
  const json* v = get(key);
  if (v == nullptr) return true;
  const bool integral =
      v->is_number_integer() ||
      (v->is_number_float() && std::isfinite(v->get<double>()) &&
       v->get<double>() == std::floor(v->get<double>()) && std::abs(v->get<double>()) < 9e15);
  if (!integral) return fail(key, "must be an integer");
  const double x =
      v->is_number_unsigned() ? static_cast<double>(v->get<std::uint64_t>()) : v->get<double>();
  if (x < static_cast<double>(min)) return fail(key, "must be >= " + std::to_string(min));
  if (x > static_cast<double>(max)) return fail(key, "must be <= " + std::to_string(max));
  out = v->is_number_unsigned() ? static_cast<std::int64_t>(v->get<std::uint64_t>())
                                : static_cast<std::int64_t>(x);
  return true;
}

bool ObjectReader::boolean(const std::string& key, bool& out) {
  const json* v = get(key);
  if (v == nullptr) return true;
  if (!v->is_boolean()) return fail(key, "must be true or false");
  out = v->get<bool>();
  return true;
}

bool ObjectReader::string(const std::string& key, std::string& out, bool* present) {
  const json* v = get(key);
  if (present != nullptr) *present = v != nullptr;
  if (v == nullptr) return true;
  if (!v->is_string()) return fail(key, "must be a string");
  out = v->get<std::string>();
  return true;
}

bool ObjectReader::require(const std::string& key) {
  if (obj_ != nullptr && obj_->contains(key)) return true;
  return fail(key, "required field missing");
}

bool ObjectReader::existing_file(const std::string& key, const std::string& name,
                                 const std::string& base_dir, std::string& path) {
  fs::path p(name);
  if (p.is_relative()) p = fs::path(base_dir.empty() ? "." : base_dir) / p;
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec);
  path = (ec ? p : abs).lexically_normal().string();
  if (fs::is_regular_file(path, ec)) return true;
  return fail(key, "Unable to open file " + in_quotes(name));
}

ObjectReader ObjectReader::object(const std::string& key, bool* ok) {
  const json* v = get(key);
  if (ok != nullptr) *ok = true;
  if (v != nullptr && !v->is_object()) {
    err_.add(field(key), "must be an object");
    if (ok != nullptr) *ok = false;
    v = nullptr;
  }
  return ObjectReader(v, field(key), err_);
}

void ObjectReader::finish() const {
  if (obj_ == nullptr) return;
  for (auto it = obj_->begin(); it != obj_->end(); ++it)
    if (known_.count(it.key()) == 0) err_.add(field(it.key()), "unknown field");
}

}  // namespace snake::io
