#include "sim/simulation.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>

#include "base/json_text.hpp"
#include "engine/control.hpp"
#include "engine/stepper.hpp"
#include "output/run_folder.hpp"
#include "scene/scene_override.hpp"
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

// Marks the simulation in use for one call (README, "Python": one call at a time).
class Simulation::Busy {
 public:
  explicit Busy(Simulation& s) : s_(s) {
    bool expected = false;
    if (!s_.busy_.compare_exchange_strong(expected, true))
      throw SimulationBusy(
          "Simulation: in use by another call (step or run in another thread, or a call from "
          "inside the controller's command): one call at a time");
    s_.user_ = std::this_thread::get_id();
  }
  ~Busy() {
    s_.user_ = std::thread::id();
    s_.busy_.store(false);
  }
  Busy(const Busy&) = delete;
  Busy& operator=(const Busy&) = delete;

 private:
  Simulation& s_;
};

struct Simulation::Snapshot::Data {
  State state;
  WarmStartStore warm;
  StepOutput out;
  StepReport report;
  RunResult result;
  RunTally tally;
  StepLedger ledger;
  LedgerTotals totals;
  std::vector<JointCommand> held;
  double t0 = 0.0;
  long grid = 0;
  bool stopped = false;
  int links = 0;
  double dt = 0.0;
};

double Simulation::Snapshot::time() const { return d_ ? d_->state.t : 0.0; }
long Simulation::Snapshot::steps() const { return d_ ? d_->result.steps : 0; }

Simulation::Snapshot Simulation::save() const {
  Snapshot snap;
  snap.d_ = std::make_shared<const Snapshot::Data>(
      Snapshot::Data{state_, ws_->warm, ws_->out, report_, result_, tally_, ledger_, totals_,
                     held_.ref, t0_, grid_, stopped_, scene_.model.n, scene_.options.dt});
  return snap;
}

void Simulation::restore(const Snapshot& snap) {
  const Busy busy(*this);
  if (!snap.d_) throw std::invalid_argument("restore: an empty snapshot");
  const Snapshot::Data& d = *snap.d_;
  if (d.links != scene_.model.n || d.dt != scene_.options.dt)
    throw std::invalid_argument("restore: the snapshot is of a snake of " +
                                std::to_string(d.links) + " links at dt = " + std::to_string(d.dt) +
                                " s, this simulation has " + std::to_string(scene_.model.n) +
                                " links at dt = " + std::to_string(scene_.options.dt) + " s");
  state_ = d.state;
  prev_ = d.state;
  ws_->warm = d.warm;
  ws_->out = d.out;
  report_ = d.report;
  if (report_.joint_command) report_.joint_command = ws_->out.joint_command.data();
  if (report_.joint_torque) report_.joint_torque = ws_->out.joint_torque.data();
  result_ = d.result;
  tally_ = d.tally;
  ledger_ = d.ledger;
  totals_ = d.totals;
  held_.ref = d.held;
  t0_ = d.t0;
  grid_ = d.grid;
  stopped_ = d.stopped;
  interrupted_ = false;
}

namespace {

void clear_warm_starts(WarmStartStore& w) {
  w.Lambda_prev.setZero();
  std::fill(w.Lambda_prev_step.begin(), w.Lambda_prev_step.end(), -1L);
  w.warm.clear();
  w.warm_next.clear();
}

}  // namespace

void Simulation::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& u, const double* t) {
  const Busy busy(*this);
  const int n = scene_.model.n;
  if (q.size() != 7 * n)
    throw std::invalid_argument("set_state: q: expected " + std::to_string(7 * n) + " values (" +
                                std::to_string(n) + " links x 7), got " + std::to_string(q.size()));
  if (u.size() != 6 * n)
    throw std::invalid_argument("set_state: u: expected " + std::to_string(6 * n) + " values (" +
                                std::to_string(n) + " links x 6), got " + std::to_string(u.size()));
  if (!q.allFinite() || !u.allFinite())
    throw std::invalid_argument("set_state: q and u must be finite");
  if (t && !std::isfinite(*t)) throw std::invalid_argument("set_state: t must be finite");
  Eigen::VectorXd qn = q;
  for (int i = 0; i < n; ++i) {
    const double norm = qn.segment<4>(7 * i + 3).norm();
    if (!(norm > 1e-12))
      throw std::invalid_argument("set_state: q: link " + std::to_string(i) +
                                  ": the Euler parameters (e0, e1, e2, e3) are zero");
    qn.segment<4>(7 * i + 3) /= norm;
  }
  state_.q = qn;
  state_.u = u;
  if (t) {
    state_.t = *t;
    t0_ = *t;
    grid_ = 0;
  }
  prev_ = state_;
  clear_warm_starts(ws_->warm);
  ledger_.contacts.clear();
  stopped_ = false;
  interrupted_ = false;
  result_.reason = StopReason::Completed;
  result_.message.clear();
  totals_ = LedgerTotals();
  totals_.on_start(scene_.model, scene_.options, state_);
}

void Simulation::reset() {
  const Busy busy(*this);
  state_ = initial_state(scene_.model, scene_.start);
  prev_ = state_;
  t0_ = state_.t;
  grid_ = 0;
  clear_warm_starts(ws_->warm);
  ws_->warm.step_count = 0;
  report_ = StepReport();
  result_ = RunResult();
  result_.cg_start = result_.cg_end = cg();
  result_.t_end = t0_;
  tally_ = RunTally();
  ledger_ = StepLedger(scene_.model);
  totals_ = LedgerTotals();
  totals_.on_start(scene_.model, scene_.options, state_);
  stopped_ = false;
  interrupted_ = false;
}

void Simulation::set_poll(std::function<bool()> poll, double interval) {
  poll_ = std::move(poll);
  poll_interval_ = interval;
}

bool Simulation::poll_due() {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - poll_last_).count() < poll_interval_) return false;
  poll_last_ = now;
  return true;
}

void Simulation::set_controller(Controller* controller) {
  const Busy busy(*this);
  controller_ = controller;
}

void Simulation::set_joint_reference(const double* alpha_h, long n_h, const double* alpha_v,
                                     long n_v) {
  const long nj = std::max(scene_.model.n - 1, 0);
  for (const auto& [name, size] : {std::pair{"alpha_h", n_h}, std::pair{"alpha_v", n_v}})
    if (size != nj)
      throw std::invalid_argument(std::string(name) + ": expected " + std::to_string(nj) +
                                  " values, got " + std::to_string(size));
  const Busy busy(*this);
  held_.ref.resize(static_cast<std::size_t>(nj));
  for (long j = 0; j < nj; ++j) held_.ref[j] = {alpha_h[j], alpha_v[j]};
  controller_ = &held_;
}

// One step to t_E, with run()'s bookkeeping (engine/runner.hpp) and its always-on ledger
// (LedgerTotals: summary.json's energy and propulsion).
bool Simulation::advance(double t_E) {
  const Model& model = scene_.model;
  const Options& opt = scene_.options;
  const double t_A = state_.t;
  const double grid_end = next_step_end();
  bool ok = false;
  try {
    ok = advance_step(model, opt, t_E, detector_.get(), state_, prev_, *ws_, report_, tally_,
                      result_, StepHooks{controller_});
  } catch (...) {  // the controller threw (a Python exception): back to the step's start
    state_ = prev_;
    throw;
  }
  if (!ok) {
    stopped_ = true;
    return false;
  }
  if (std::abs(t_E - grid_end) <= 1e-9 * opt.dt) ++grid_;
  step_ledger(model, opt, ws_->out, t_A, t_E - t_A, ledger_);
  totals_.on_ledger(model, state_, ledger_);
  if (!keep_going(opt, report_, t_E, tally_, result_)) {
    stopped_ = true;
    return false;
  }
  return true;
}

namespace {

// Adds the wall time of a call to wall_seconds however it ends (a controller may throw).
struct WallClock {
  double& total;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  ~WallClock() {
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
};

}  // namespace

bool Simulation::step(long n) {
  if (n < 0) throw std::invalid_argument("step: n must be >= 0, got " + std::to_string(n));
  const Busy busy(*this);
  interrupted_ = false;
  if (stopped_) return false;
  const WallClock wall{result_.wall_seconds};
  poll_last_ = wall.t0;
  for (long k = 0; k < n && advance(next_step_end()); ++k) {
    if (poll_ && poll_due() && poll_()) {
      interrupted_ = k + 1 < n;
      break;
    }
  }
  return !stopped_;
}

bool Simulation::run(double duration) {
  if (!std::isfinite(duration) || duration < 0.0)
    throw std::invalid_argument("run: duration must be a finite number >= 0 [s], got " +
                                std::to_string(duration));
  const Busy busy(*this);
  interrupted_ = false;
  if (stopped_) return false;
  if (!(duration > 0.0)) return true;
  const WallClock wall{result_.wall_seconds};
  poll_last_ = wall.t0;
  // run()'s steps: ends at t_0 + (k + 1) dt, the last one cut to t_end.
  const double t_end = state_.t + duration;
  const double eps_t = 1e-9 * scene_.options.dt;
  while (state_.t < t_end - eps_t && advance(std::min(next_step_end(), t_end))) {
    if (poll_ && poll_due() && poll_()) {
      interrupted_ = state_.t < t_end - eps_t;
      break;
    }
  }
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

const std::vector<ContactForce>& Simulation::forces() const {
  static const std::vector<ContactForce> none;
  return result_.steps > 0 ? ws_->out.forces : none;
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
