#include "sim/simulation.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>

#include "engine/control.hpp"
#include "engine/stepper.hpp"
#include "io/json_text.hpp"
#include "io/run_folder.hpp"
#include "io/scene_override.hpp"
#include "sim/detector.hpp"

namespace snake {

namespace {

std::string join_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += (s.empty() ? "" : "\n") + l;
  return s;
}

}  // namespace

SceneError::SceneError(const std::vector<std::string>& errors)
    : std::runtime_error(join_lines(errors)), errors_(errors) {}

io::Scene load_scene_or_throw(const std::string& path, const std::vector<SceneSet>& overrides,
                              std::vector<std::string>* warnings) {
  std::vector<io::SceneOverride> sets;
  for (const auto& [key, value] : overrides) sets.push_back({key, value});
  io::SceneLoad load = io::load_scene(path, sets);  // validated like `--set KEY.PATH=VALUE`
  if (!load.ok) throw SceneError(load.errors);
  if (warnings) *warnings = load.warnings;
  return std::move(load.scene);
}

Simulation::Simulation(io::Scene scene, const std::string& detector)
    : scene_(std::move(scene)), ledger_(scene_.model) {
  if (detector != "fcl" && detector != "brute")
    throw std::invalid_argument("detector: expected fcl or brute, got " + detector);
  detector_ = make_detector(scene_.model, detector);  // as `snakesim run --detector`
  ws_ = std::make_unique<Workspace>(scene_.model);
  state_ = initial_state(scene_.model, scene_.start);
  prev_ = state_;
  t0_ = state_.t;
  result_.cg_start = result_.cg_end = cg();
  result_.t_end = t0_;
  totals_.on_start(scene_.model, scene_.options, state_);
}

Simulation::~Simulation() = default;

void Simulation::set_controller(Controller* controller) { ws_->controller = controller; }

void Simulation::set_joint_reference(const double* alpha_h, long n_h, const double* alpha_v,
                                     long n_v) {
  const long nj = std::max(scene_.model.n - 1, 0);
  for (const auto& [name, size] : {std::pair{"alpha_h", n_h}, std::pair{"alpha_v", n_v}})
    if (size != nj)
      throw std::invalid_argument(std::string(name) + ": expected " + std::to_string(nj) +
                                  " values, got " + std::to_string(size));
  held_.ref.resize(static_cast<std::size_t>(nj));
  for (long j = 0; j < nj; ++j) held_.ref[j] = {alpha_h[j], alpha_v[j]};
  ws_->controller = &held_;
}

// One step to t_E, with run()'s bookkeeping (engine/runner.hpp) and its always-on ledger
// (LedgerTotals: summary.json's energy and propulsion).
bool Simulation::advance(double t_E) {
  const Model& model = scene_.model;
  const Options& opt = scene_.options;
  const double t_A = state_.t;
  const double grid_end = next_step_end();
  if (!advance_step(model, opt, t_E, detector_.get(), state_, prev_, *ws_, report_, tally_,
                    result_)) {
    stopped_ = true;
    return false;
  }
  if (std::abs(t_E - grid_end) <= 1e-9 * opt.dt) ++grid_;
  step_ledger(model, opt, *ws_, t_A, t_E - t_A, ledger_);
  totals_.on_ledger(model, state_, ledger_);
  if (!keep_going(opt, report_, t_E, tally_, result_)) {
    stopped_ = true;
    return false;
  }
  return true;
}

bool Simulation::step(long n) {
  if (stopped_) return false;
  const auto wall0 = std::chrono::steady_clock::now();
  for (long k = 0; k < n && advance(next_step_end()); ++k) {
  }
  result_.wall_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return !stopped_;
}

bool Simulation::run(double duration) {
  if (stopped_) return false;
  if (!(duration > 0.0)) return true;
  const auto wall0 = std::chrono::steady_clock::now();
  // run()'s steps: ends at t_0 + (k + 1) dt, the last one cut to t_end.
  const double t_end = state_.t + duration;
  const double eps_t = 1e-9 * scene_.options.dt;
  while (state_.t < t_end - eps_t && advance(std::min(next_step_end(), t_end))) {
  }
  result_.wall_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return !stopped_;
}

Eigen::MatrixX2d Simulation::joint_angles() const {
  const Model& model = scene_.model;
  Eigen::MatrixX2d a(std::max(model.n - 1, 0), 2);
  for (int i = 0; i + 1 < model.n; ++i) {
    const JointAngles ja =
        snake::joint_angles(link_pose(state_.q, i).R, link_pose(state_.q, i + 1).R);
    a(i, 0) = ja.alpha_h;
    a(i, 1) = ja.alpha_v;
  }
  return a;
}

std::vector<io::ContactRow> Simulation::contacts() const {
  std::vector<io::ContactRow> out;
  if (result_.steps == 0) return out;
  // contacts.csv with one step per interval: in key order, impulses over the step's length.
  std::vector<const ContactImpulse*> by_key;
  by_key.reserve(ledger_.contacts.size());
  for (const ContactImpulse& c : ledger_.contacts) by_key.push_back(&c);
  std::sort(by_key.begin(), by_key.end(),
            [](const ContactImpulse* a, const ContactImpulse* b) { return a->id < b->id; });
  const double T = report_.t - ledger_.t_A;
  out.reserve(by_key.size());
  for (const ContactImpulse* c : by_key) {
    // Summed from zero like ContactWriter's interval sums (so a -0 impulse reads as 0 there too).
    Vec3 P_N = Vec3::Zero(), P_T = Vec3::Zero();
    P_N += c->Lambda_N * c->normal;
    P_T += c->Lambda_T;
    out.push_back(io::contact_row(*c, P_N, P_T, T));
  }
  return out;
}

RunResult Simulation::summary() const {
  RunResult r = result_;
  r.t_end = state_.t;
  r.cg_end = cg();
  r.mean_iterations = r.steps > 0 ? tally_.iter_sum / static_cast<double>(r.steps) : 0.0;
  return r;
}

std::string Simulation::summary_json() const {
  io::RunInfo info;
  if (!scene_.path.empty()) {  // absolute, as `snakesim run` writes it
    std::error_code ec;
    const std::filesystem::path abs = std::filesystem::absolute(scene_.path, ec);
    info.scene_path = ec ? scene_.path : abs.lexically_normal().string();
  }
  info.wall_seconds = result_.wall_seconds;
  return io::json_text(io::run_summary(scene_, summary(), totals_, info), 2) + "\n";
}

}  // namespace snake
