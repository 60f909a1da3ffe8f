// obstacle_field: random and rows generators (scene/obstacle_field.hpp).
#include "scene/obstacle_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <unordered_map>

#include "engine/kinematics.hpp"
#include "geometry/planar.hpp"
#include "scene/scene_reader.hpp"

namespace snake::io {
namespace {

using V2 = Eigen::Vector2d;

// The paper's radii in the order of its ten obstacles (assets/scenes/paper.json).
const std::vector<double> kPaperRadii = {0.05, 0.2, 0.02, 0.05, 0.3, 0.05, 0.2, 0.1, 0.05, 0.25};

// A count for a message: "12", "1e+06" (no trailing zeros).
std::string num(double x) {
  std::string t = std::to_string(x);
  t.erase(t.find_last_not_of('0') + 1);
  if (!t.empty() && t.back() == '.') t.pop_back();
  return t;
}

// A number (lo = hi = it) or [lo, hi] with 0 < lo <= hi.
void read_range(ObjectReader& r, const std::string& key, double& lo, double& hi) {
  const json* v = r.get(key);
  if (v == nullptr) return;
  auto positive = [](const json& e) {
    return e.is_number() && std::isfinite(e.get<double>()) && e.get<double>() > 0.0;
  };
  if (positive(*v)) {
    lo = hi = v->get<double>();
  } else if (v->is_array() && v->size() == 2 && positive((*v)[0]) && positive((*v)[1]) &&
             (*v)[0].get<double>() <= (*v)[1].get<double>()) {
    lo = (*v)[0].get<double>();
    hi = (*v)[1].get<double>();
  } else {
    r.fail(key, "must be a number > 0 or [min, max] with 0 < min <= max");
  }
}

// Uniform in [0, 1) from the top 53 bits: the same numbers on every platform (the standard
// distributions are implementation-defined).
double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// The placed obstacles by square cells of side `cell` >= 2 r_hi + min_spacing, so that any
// obstacle closer to a candidate than its radii plus min_spacing is in the candidate's cell or
// one of its eight neighbours: the spacing test of a candidate costs O(1), not O(placed) (a
// dense field of 1e5 obstacles would otherwise take hours). The answer is the same as the test
// against every placed obstacle; only which ones are looked at changes.
class SpacingGrid {
 public:
  SpacingGrid(double cell, double extent)
      : cell_(std::max({cell, extent * 0x1.0p-40, std::numeric_limits<double>::min()})) {}
  bool free(const std::vector<Obstacle>& placed, const V2& c, double rad,
            double min_spacing) const {
    const std::int64_t ix = index(c.x()), iy = index(c.y());
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find(key(ix + dx, iy + dy));
        if (it == cells_.end()) continue;
        for (const int j : it->second) {
          const Obstacle& o = placed[static_cast<std::size_t>(j)];
          if ((o.center - c).norm() - o.radius - rad < min_spacing) return false;
        }
      }
    return true;
  }
  void add(const V2& c, int j) { cells_[key(index(c.x()), index(c.y()))].push_back(j); }

 private:
  std::int64_t index(double x) const { return static_cast<std::int64_t>(std::floor(x / cell_)); }
  // Cells that share a key share a list: more obstacles are tested, never fewer.
  static std::uint64_t key(std::int64_t ix, std::int64_t iy) {
    return static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(iy);
  }
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
};

bool expand_random(ObjectReader& r, size_t errors_before, const Model& model,
                   const StartParams& start, std::vector<Obstacle>& out, double friction) {
  std::int64_t seed = 1;
  r.integer64("seed", seed, 0, std::numeric_limits<std::int64_t>::max());
  double density = 0.0, r_lo = 0.05, r_hi = 0.2, min_spacing = 0.0, keep_clear = 0.1;
  if (r.get("density") == nullptr) r.fail("density", "required field missing");
  r.number("density", density, Bound::NonNegative);
  read_range(r, "radius", r_lo, r_hi);
  r.number("min_spacing", min_spacing, Bound::NonNegative);
  r.number("keep_clear", keep_clear, Bound::NonNegative);
  V2 lo = V2::Zero(), hi = V2::Zero();
  const json* region = r.get("region");
  auto is_pair = [](const json& e) {
    return e.is_array() && e.size() == 2 && e[0].is_number() && e[1].is_number() &&
           std::isfinite(e[0].get<double>()) && std::isfinite(e[1].get<double>());
  };
  if (region == nullptr) {
    r.fail("region", "required field missing");
  } else if (!region->is_array() || region->size() != 2 || !is_pair((*region)[0]) ||
             !is_pair((*region)[1])) {
    r.fail("region", "must be [[x0, y0], [x1, y1]] (finite numbers)");
  } else {
    lo = V2((*region)[0][0].get<double>(), (*region)[0][1].get<double>());
    hi = V2((*region)[1][0].get<double>(), (*region)[1][1].get<double>());
    if (!(hi.x() > lo.x() && hi.y() > lo.y())) r.fail("region", "must have x1 > x0 and y1 > y0");
  }
  r.finish();
  if (r.error_count() != errors_before) return false;
  const double area = (hi - lo).prod();
  const double wanted = std::floor(density * area + 0.5);
  if (wanted > static_cast<double>(kMaxFieldObstacles)) {
    r.fail("density", "density * region area = " + num(wanted) + " obstacles, more than " +
                          std::to_string(kMaxFieldObstacles));
    return false;
  }
  const long count = static_cast<long>(wanted);
  // The starting snake as one segment from its tail's rear sphere to its head's front sphere.
  const V2 h(std::cos(start.heading), std::sin(start.heading));
  const double half = 0.5 * (model.n - 1) * model.link.L + model.link.L_GS;
  V2 tail = start.position - half * h, head = start.position + half * h;
  const double r_link = model.max_radius();
  if (!model.uniform() && model.n > 0) {  // per-link bodies: the start's ends (start_offsets)
    const std::vector<double> s_link = start_offsets(model);
    tail = start.position + (s_link.front() - model.body(0).L_GS) * h;
    head = start.position + (s_link.back() + model.body(model.n - 1).L_GS) * h;
  }
  std::mt19937_64 g(static_cast<std::uint64_t>(seed));
  std::vector<Obstacle> placed;
  placed.reserve(static_cast<size_t>(count));
  const long max_tries = 200 * count + 1000;
  SpacingGrid grid(2.0 * r_hi + min_spacing, (hi - lo).maxCoeff());
  for (long k = 0; k < max_tries && static_cast<long>(placed.size()) < count; ++k) {
    // Three draws a candidate, whatever happens to it.
    const V2 c(lo.x() + (hi.x() - lo.x()) * uniform01(g),
               lo.y() + (hi.y() - lo.y()) * uniform01(g));
    const double rad = r_lo + (r_hi - r_lo) * uniform01(g);
    if (geometry::point_segment_distance(c, tail, head) - r_link - rad < keep_clear) continue;
    if (!grid.free(placed, c, rad, min_spacing)) continue;
    Obstacle o;
    o.shape = Obstacle::Shape::Cylinder;
    o.center = c;
    o.radius = rad;
    o.friction = friction;
    grid.add(c, static_cast<int>(placed.size()));
    placed.push_back(o);
  }
  if (static_cast<long>(placed.size()) < count) {
    r.fail("density",
           "only " + std::to_string(placed.size()) + " of " + std::to_string(count) +
               " obstacles fit in the region with this min_spacing, radius and keep_clear");
    return false;
  }
  out.insert(out.end(), placed.begin(), placed.end());
  return true;
}

bool expand_rows(ObjectReader& r, size_t errors_before, std::vector<Obstacle>& out,
                 double friction) {
  double x0 = -1.2, spacing = 0.8, clearance = 0.15;
  r.number("x0", x0, Bound::Any);
  r.number("spacing", spacing, Bound::Positive);
  r.number("clearance", clearance, Bound::NonNegative);
  std::vector<double> radii = kPaperRadii;
  if (const json* v = r.get("radii"); v != nullptr) {
    auto positive = [](const json& e) {
      return e.is_number() && std::isfinite(e.get<double>()) && e.get<double>() > 0.0;
    };
    if (positive(*v)) {
      radii = {v->get<double>()};
    } else if (v->is_array() && !v->empty() && std::all_of(v->begin(), v->end(), positive)) {
      radii.clear();
      for (const json& e : *v) radii.push_back(e.get<double>());
    } else {
      r.fail("radii", "must be a number > 0 or a non-empty array of numbers > 0");
    }
  }
  std::int64_t count = static_cast<std::int64_t>(radii.size());
  r.integer64("count", count, 0, kMaxFieldObstacles);
  r.finish();
  if (r.error_count() != errors_before) return false;
  for (std::int64_t j = 0; j < count; ++j) {
    Obstacle o;
    o.shape = Obstacle::Shape::Cylinder;
    o.radius = radii[static_cast<size_t>(j) % radii.size()];
    const double side = j % 2 == 0 ? -1.0 : 1.0;
    o.center = V2(x0 + spacing * static_cast<double>(j), side * (clearance + o.radius));
    o.friction = friction;
    out.push_back(o);
  }
  return true;
}

}  // namespace

bool expand_obstacle_field(const json& spec, const std::string& path, const Model& model,
                           const StartParams& start, std::vector<Obstacle>& out, Errors& err) {
  if (!spec.is_object()) {
    err.add(path, "must be an object");
    return false;
  }
  ObjectReader r(&spec, path, err);
  const size_t errors_before = err.count();
  double friction = 0.0;
  r.number("friction", friction, Bound::NonNegative);
  const json* type = r.get("type");
  if (type == nullptr) return r.fail("type", "required field missing (random or rows)");
  if (!type->is_string()) return r.fail("type", "must be a string (random or rows)");
  const std::string t = type->get<std::string>();
  if (t == "random")
    return expand_random(r, errors_before, model, start, out, friction) &&
           err.count() == errors_before;
  if (t == "rows")
    return expand_rows(r, errors_before, out, friction) && err.count() == errors_before;
  return r.fail("type", "unknown obstacle field type " + in_quotes(t) + " (expected random, rows)");
}

}  // namespace snake::io
