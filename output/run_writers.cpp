#include "output/run_writers.hpp"

#include <cstdio>

#include "base/csv_number.hpp"
#include "base/json_text.hpp"
#include "engine/kinematics.hpp"

namespace snake::io {

TrajectoryWriter::TrajectoryWriter(std::string path, double rate, bool velocities)
    : CsvWriter(std::move(path), rate), velocities_(velocities) {}

Columns TrajectoryWriter::columns(const Model& model, bool velocities) {
  Columns c{{"t", "s", "time of the sample"},
            {"x_cg", "m", "x of the snake's centre of gravity, in I"},
            {"y_cg", "m", "y of the snake's centre of gravity, in I"},
            {"z_cg", "m", "z of the snake's centre of gravity, in I"}};
  for (int i = 1; i <= model.n; ++i) {
    const std::string k = std::to_string(i), l = " of link " + k + " (1 = tail)";
    c.push_back({"x_" + k, "m", "x of the centre of gravity" + l + ", in I"});
    c.push_back({"y_" + k, "m", "y of the centre of gravity" + l + ", in I"});
    c.push_back({"z_" + k, "m", "z of the centre of gravity" + l + ", in I"});
    for (int e = 0; e < 4; ++e)
      c.push_back({"e" + std::to_string(e) + "_" + k, "1",
                   "Euler parameter e" + std::to_string(e) + l + " (R_IB = H Hbar^T, eq. 3)"});
  }
  for (int i = 1; velocities && i <= model.n; ++i) {
    const std::string k = std::to_string(i), l = " of link " + k;
    c.push_back({"vx_" + k, "m/s", "x velocity of the centre of gravity" + l + ", in I"});
    c.push_back({"vy_" + k, "m/s", "y velocity of the centre of gravity" + l + ", in I"});
    c.push_back({"vz_" + k, "m/s", "z velocity of the centre of gravity" + l + ", in I"});
    for (int e = 1; e <= 3; ++e)
      c.push_back(
          {"omega" + std::to_string(e) + "_" + k, "rad/s",
           "angular velocity" + l + " about e_" + std::to_string(e) + " of its body frame B"});
  }
  return c;
}

void TrajectoryWriter::on_start(const Model& model, const Options&, const State&) {
  if (!open(columns(model, velocities_))) return;
  line_.reserve(4 + 13 * static_cast<std::size_t>(model.n), 1);
}

void TrajectoryWriter::on_sample(const Model& model, const State& s,
                                 const std::vector<ContactForce>&) {
  if (!writable()) return;
  line_.clear();
  line_.number(s.t);
  const Vec3 cg = center_of_gravity(model, s.q);
  for (int k = 0; k < 3; ++k) line_.field(cg(k));
  for (int i = 0; i < 7 * model.n; ++i) line_.field(s.q(i));
  for (int i = 0; velocities_ && i < 6 * model.n; ++i) line_.field(s.u(i));
  line_.put('\n');
  if (write_row(line_.view())) ++rows_;
}

EventWriter::EventWriter(std::string path) : CsvWriter(std::move(path)) {}

Columns EventWriter::columns() {
  return {{"t", "s", "end of the step in which the event was detected"},
          {"kind", "", "contact_close, contact_open, stick, slip or impact"},
          {"link", "", "link, 1-based (1 = tail)"},
          {"target", "", "ground_front, ground_rear, obstacle_J or terrain_K (1-based)"}};
}

void EventWriter::on_start(const Model&, const Options&, const State&) {
  line_.reserve(1, 64);  // t, then the kind, link and target
  open(columns());
}

// The row printf's "%.17g,%s,%d,%s\n" would write, built in place (format_number is %.17g).
void EventWriter::on_event(const Event& e) {
  if (!writable()) return;
  line_.clear();
  line_.number(e.t);
  line_.put(',');
  line_.text(event_kind_name(e.kind));
  line_.put(',');
  line_.integer(e.link + 1);
  line_.put(',');
  char name[kTargetNameChars];
  line_.text({name, static_cast<std::size_t>(write_target_name(name, e.target) - name)});
  line_.put('\n');
  if (write_row(line_.view())) ++count_;
}

const char* run_status(const RunResult& r) {
  if (r.reason != StopReason::Completed) return "stopped";
  return r.unconverged_steps > 0 ? "unconverged" : "ok";
}

}  // namespace snake::io
