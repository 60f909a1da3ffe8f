#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>

#include "engine/control.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "output/ledger_writers.hpp"
#include "scene/scene_override.hpp"
#include "sim/detector.hpp"
#include "sim/driver.hpp"
#include "sim/run_dir.hpp"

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
                              std::vector<std::string>* warnings, const std::string& label) {
  std::vector<io::SceneOverride> sets;
  for (const auto& [key, value] : overrides) sets.push_back({key, value});
  io::SceneLoad load = io::load_scene(path, sets, label);  // validated like `--set KEY.PATH=VALUE`
  if (!load.ok) throw SceneError(load.errors);
  if (warnings) *warnings = load.warnings;
  return std::move(load.scene);
}

namespace {

// set_joint_reference's references, held until changed.
class HeldReferences final : public Controller {
 public:
  std::vector<JointCommand> ref;
  void command(const ControlInput&, JointCommand* out) override {
    std::copy(ref.begin(), ref.end(), out);
  }
};

}  // namespace

struct Simulation::Impl {
  Impl(io::Scene s, const std::string& detector_kind)
      : scene(std::move(s)),
        detector(make_detector(scene.model, detector_kind)),  // as `snakesim run --detector`
        drv(scene.model, scene.options, detector.get(), initial_state(scene.model, scene.start)) {}
  io::Scene scene;
  std::unique_ptr<ObstacleDetector> detector;
  Driver drv;  // the loop, the state and the run's statistics
  HeldReferences held;
  std::atomic<bool> busy{false};
  std::thread::id user;
};

namespace {

const std::string& checked_detector(const std::string& detector) {
  if (!is_detector_kind(detector))
    throw std::invalid_argument("detector: expected auto, fcl or brute, got " + detector);
  return detector;
}

}  // namespace

Simulation::Simulation(io::Scene scene, const std::string& detector)
    : impl_(std::make_unique<Impl>(std::move(scene), checked_detector(detector))) {}

Simulation::~Simulation() = default;

// Marks the simulation in use for one call (README, "Python": one call at a time).
class Simulation::Busy {
 public:
  explicit Busy(Simulation& s) : s_(*s.impl_) {
    bool expected = false;
    if (!s_.busy.compare_exchange_strong(expected, true))
      throw SimulationBusy(
          "Simulation: in use by another call (step or run in another thread, or a call from "
          "inside the controller's command): one call at a time");
    s_.user = std::this_thread::get_id();
  }
  ~Busy() {
    s_.user = std::thread::id();
    s_.busy.store(false);
  }
  Busy(const Busy&) = delete;
  Busy& operator=(const Busy&) = delete;

 private:
  Impl& s_;
};

const Model& Simulation::model() const { return impl_->scene.model; }
const Options& Simulation::options() const { return impl_->scene.options; }
const io::Scene& Simulation::scene() const { return impl_->scene; }
const State& Simulation::state() const { return impl_->drv.state; }
double Simulation::time() const { return impl_->drv.state.t; }
int Simulation::links() const { return impl_->scene.model.n; }
double Simulation::dt() const { return impl_->scene.options.step.dt; }
double Simulation::next_step_end() const { return impl_->drv.next_step_end(); }
double Simulation::next_midpoint() const {
  const double t = impl_->drv.state.t;
  return t + 0.5 * (next_step_end() - t);
}
long Simulation::steps() const { return impl_->drv.result.steps; }
bool Simulation::stopped() const { return impl_->drv.stopped; }
bool Simulation::interrupted() const { return impl_->drv.interrupted; }
bool Simulation::busy() const { return impl_->busy.load(); }
std::thread::id Simulation::user() const { return impl_->user; }
Vec3 Simulation::cg() const { return center_of_gravity(impl_->scene.model, impl_->drv.state.q); }
const StepReport& Simulation::last_report() const { return impl_->drv.report; }
const LedgerTotals& Simulation::totals() const { return impl_->drv.totals; }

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
  const Driver& d = impl_->drv;
  Snapshot snap;
  snap.d_ = std::make_shared<const Snapshot::Data>(
      Snapshot::Data{d.state, d.ws->warm, d.ws->out, d.report, d.result, d.tally, d.ledger,
                     d.totals, impl_->held.ref, d.t0, d.grid, d.stopped, impl_->scene.model.n,
                     impl_->scene.options.step.dt});
  return snap;
}

void Simulation::restore(const Snapshot& snap) {
  const Busy busy(*this);
  if (!snap.d_) throw std::invalid_argument("restore: an empty snapshot");
  const Snapshot::Data& s = *snap.d_;
  const int n = impl_->scene.model.n;
  const double dt = impl_->scene.options.step.dt;
  if (s.links != n || s.dt != dt)
    throw std::invalid_argument("restore: the snapshot is of a snake of " +
                                std::to_string(s.links) + " links at dt = " + std::to_string(s.dt) +
                                " s, this simulation has " + std::to_string(n) +
                                " links at dt = " + std::to_string(dt) + " s");
  Driver& d = impl_->drv;
  d.state = s.state;
  d.prev = s.state;
  d.ws->warm = s.warm;
  d.ws->out = s.out;
  d.report = s.report;
  if (d.report.joint_command) d.report.joint_command = d.ws->out.joint_command.data();
  if (d.report.joint_torque) d.report.joint_torque = d.ws->out.joint_torque.data();
  d.result = s.result;
  d.tally = s.tally;
  d.ledger = s.ledger;
  d.totals = s.totals;
  impl_->held.ref = s.held;
  d.t0 = s.t0;
  d.grid = s.grid;
  d.stopped = s.stopped;
  d.interrupted = false;
}

void Simulation::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& u, const double* t) {
  const Busy busy(*this);
  const Model& model = impl_->scene.model;
  const int n = model.n;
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
  Driver& d = impl_->drv;
  d.state.q = qn;
  d.state.u = u;
  if (t) {
    d.state.t = *t;
    d.t0 = *t;
    d.grid = 0;
  }
  d.prev = d.state;
  clear_warm_starts(d.ws->warm);
  d.ledger.contacts.clear();
  d.ledger.impulses.clear();
  d.ledger.with_contacts = true;
  d.stopped = false;
  d.interrupted = false;
  d.result.reason = StopReason::Completed;
  d.result.message.clear();
  d.totals = LedgerTotals();
  d.totals.on_start(model, impl_->scene.options, d.state);
}

void Simulation::reset() {
  const Busy busy(*this);
  impl_->drv.restart(initial_state(impl_->scene.model, impl_->scene.start));
}

void Simulation::set_poll(std::function<bool()> poll, double interval) {
  impl_->drv.set_poll(std::move(poll), interval);
}

void Simulation::set_stop_flag(const std::atomic<bool>* stop) { impl_->drv.set_stop_flag(stop); }

void Simulation::set_ledger_contacts(bool on) {
  const Busy busy(*this);
  impl_->drv.ledger_contacts = on;
}

void Simulation::add_observer(RunObserver* observer) {
  const Busy busy(*this);
  impl_->drv.add_observer(observer);
}

RunResult Simulation::finish() {
  const Busy busy(*this);
  return impl_->drv.finish();
}

void Simulation::set_controller(Controller* controller) {
  const Busy busy(*this);
  impl_->drv.set_controller(controller);
}

void Simulation::set_joint_reference(const double* alpha_h, long n_h, const double* alpha_v,
                                     long n_v) {
  const long nj = std::max(impl_->scene.model.n - 1, 0);
  for (const auto& [name, size] : {std::pair{"alpha_h", n_h}, std::pair{"alpha_v", n_v}})
    if (size != nj)
      throw std::invalid_argument(std::string(name) + ": expected " + std::to_string(nj) +
                                  " values, got " + std::to_string(size));
  const Busy busy(*this);
  impl_->held.ref.resize(static_cast<std::size_t>(nj));
  for (long j = 0; j < nj; ++j) impl_->held.ref[j] = {alpha_h[j], alpha_v[j]};
  impl_->drv.set_controller(&impl_->held);
}

bool Simulation::step(long n) {
  if (n < 0) throw std::invalid_argument("step: n must be >= 0, got " + std::to_string(n));
  const Busy busy(*this);
  return impl_->drv.steps(n);
}

bool Simulation::run(double duration) {
  if (!std::isfinite(duration) || duration < 0.0)
    throw std::invalid_argument("run: duration must be a finite number >= 0 [s], got " +
                                std::to_string(duration));
  const Busy busy(*this);
  Driver& d = impl_->drv;
  if (!(duration > 0.0)) {
    d.interrupted = false;
    return !d.stopped;
  }
  return d.run_until(d.state.t + duration);
}

Eigen::MatrixX2d Simulation::joint_angles() const {
  const Model& model = impl_->scene.model;
  const State& state = impl_->drv.state;
  Eigen::MatrixX2d a(std::max(model.n - 1, 0), 2);
  for (int i = 0; i + 1 < model.n; ++i) {
    const JointAngles ja =
        snake::joint_angles(link_pose(state.q, i).R, link_pose(state.q, i + 1).R);
    a(i, 0) = ja.alpha_h;
    a(i, 1) = ja.alpha_v;
  }
  return a;
}

std::vector<io::ContactRow> Simulation::contacts() const {
  const Driver& d = impl_->drv;
  std::vector<io::ContactRow> out;
  if (d.result.steps == 0) return out;
  // contacts.csv with one step per interval: in key order, impulses over the step's length.
  // A ledger kept without its list (set_ledger_contacts(false)) has it made from the step's
  // output, which is still the last step's.
  const StepLedger* ledger = &d.ledger;
  std::unique_ptr<StepLedger> listed;
  if (!d.ledger.with_contacts) {
    listed = std::make_unique<StepLedger>(impl_->scene.model);
    step_ledger(impl_->scene.model, impl_->scene.options.run, d.ws->out, d.ledger.t_A,
                d.ledger.t_E - d.ledger.t_A, *listed, true);
    ledger = listed.get();
  }
  std::vector<const ContactImpulse*> by_key;
  by_key.reserve(ledger->contacts.size());
  for (const ContactImpulse& c : ledger->contacts) by_key.push_back(&c);
  std::sort(by_key.begin(), by_key.end(),
            [](const ContactImpulse* a, const ContactImpulse* b) { return a->id < b->id; });
  const double T = d.report.t - d.ledger.t_A;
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
  return impl_->drv.result.steps > 0 ? impl_->drv.ws->out.forces : none;
}

RunResult Simulation::summary() const { return impl_->drv.summary(); }

std::string Simulation::summary_json() const {
  SummaryContext context;
  context.wall_seconds = impl_->drv.result.wall_seconds;
  return summary_text(impl_->scene, summary(), impl_->drv.totals, context);
}

}  // namespace snake
