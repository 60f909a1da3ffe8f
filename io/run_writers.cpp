#include "io/run_writers.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "engine/kinematics.hpp"
#include "io/csv_number.hpp"
#include "io/json_text.hpp"

namespace snake::io {

TrajectoryWriter::TrajectoryWriter(std::string path, double rate, bool velocities)
    : path_(std::move(path)), rate_(rate), velocities_(velocities) {}

void TrajectoryWriter::on_start(const Model& model, const Options&, const State&) {
  if (!file_.open(path_, error_)) {
    if (flag_) flag_->store(true);
    return;
  }
  std::string h = "t,x_cg,y_cg,z_cg";
  for (int i = 1; i <= model.n; ++i) {
    const std::string k = std::to_string(i);
    h += ",x_" + k + ",y_" + k + ",z_" + k + ",e0_" + k + ",e1_" + k + ",e2_" + k + ",e3_" + k;
  }
  for (int i = 1; velocities_ && i <= model.n; ++i) {
    const std::string k = std::to_string(i);
    h += ",vx_" + k + ",vy_" + k + ",vz_" + k + ",omega1_" + k + ",omega2_" + k + ",omega3_" + k;
  }
  h += "\n";
  file_.write(h);
  line_.reserve(4 + 13 * static_cast<std::size_t>(model.n), 1);
}

void TrajectoryWriter::on_sample(const Model& model, const State& s,
                                 const std::vector<ContactForce>&) {
  if (!file_.is_open() || file_.failed()) return;
  line_.clear();
  line_.number(s.t);
  const Vec3 cg = center_of_gravity(model, s.q);
  for (int k = 0; k < 3; ++k) line_.field(cg(k));
  for (int i = 0; i < 7 * model.n; ++i) line_.field(s.q(i));
  for (int i = 0; velocities_ && i < 6 * model.n; ++i) line_.field(s.u(i));
  line_.put('\n');
  if (file_.write(line_.view())) ++rows_;
}

void TrajectoryWriter::on_finish(const Model&, const State&, const RunResult&) {
  if (file_.is_open()) file_.commit(error_);
}

EventWriter::EventWriter(std::string path) : path_(std::move(path)) {}

void EventWriter::on_start(const Model&, const Options&, const State&) {
  if (file_.open(path_, error_))
    file_.write("t,kind,link,target\n");
  else if (flag_)
    flag_->store(true);
}

void EventWriter::on_event(const Event& e) {
  if (!file_.is_open() || file_.failed()) return;
  if (file_.printf("%.17g,%s,%d,%s\n", e.t, event_kind_name(e.kind), e.link + 1,
                   target_name(e.target).c_str()))
    ++count_;
}

void EventWriter::on_finish(const Model&, const State&, const RunResult&) {
  if (file_.is_open()) file_.commit(error_);
}

const char* run_status(const RunResult& r) {
  if (r.reason != StopReason::Completed) return "stopped";
  return r.unconverged_steps > 0 ? "unconverged" : "ok";
}

std::string summary_json(const Model& model, const Options& opt, const RunResult& r,
                         const std::string& scene_path, const WriteFailure* write_failure) {
  using nlohmann::json;
  auto vec = [](const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); };
  json j;
  j["status"] = run_status(r);
  j["stop_reason"] = stop_reason_name(r.reason);
  j["message"] = r.message;
  j["scene"] = scene_path;
  j["links"] = model.n;
  j["obstacles"] = model.obstacles.size();
  j["dt"] = opt.dt;
  j["duration"] = opt.duration;
  j["t_end"] = r.t_end;
  j["steps"] = r.steps;
  j["wall_seconds"] = r.wall_seconds;
  j["step_microseconds"] = r.steps > 0 ? 1e6 * r.wall_seconds / r.steps : 0.0;
  j["max_penetration"] = r.max_penetration;
  j["max_joint_gap"] = r.max_joint_gap;
  j["solver"] = {{"max_residual", r.max_residual},
                 {"mean_iterations", r.mean_iterations},
                 {"max_iterations", r.max_iterations},
                 {"unconverged_steps", r.unconverged_steps},
                 {"longest_unconverged_run", r.longest_unconverged_run},
                 {"max_residual_t", r.max_residual_t},
                 {"fallback_steps", r.fallback_steps},
                 {"tolerance", opt.tolerance}};
  j["cg_start"] = vec(r.cg_start);
  j["cg_end"] = vec(r.cg_end);
  if (write_failure)
    j["write_error"] = {{"file", write_failure->file},
                        {"errno", write_failure->error_number},
                        {"message", write_failure->message}};
  const Vec3 d = r.cg_end - r.cg_start;
  j["distance"] = d.head<2>().norm();
  j["mean_speed"] = r.t_end > 0.0 ? d.head<2>().norm() / r.t_end : 0.0;
  return json_text(j, 2) + "\n";
}

}  // namespace snake::io
