#include "output/columns.hpp"

#include "output/joint_writer.hpp"
#include "output/ledger_writers.hpp"
#include "output/run_writers.hpp"

namespace snake::io {

namespace {
nlohmann::json to_json(const Columns& columns) {
  nlohmann::json list = nlohmann::json::array();
  for (const Column& c : columns)
    list.push_back({{"name", c.name}, {"unit", c.unit}, {"meaning", c.meaning}});
  return list;
}
}  // namespace

nlohmann::json columns_json(const Model& model, const OutputSelection& outputs, bool velocities) {
  nlohmann::json j = nlohmann::json::object();
  if (outputs.trajectory)
    j["trajectory.csv"] = to_json(TrajectoryWriter::columns(model, velocities));
  if (outputs.events) j["events.csv"] = to_json(EventWriter::columns());
  if (outputs.joints) j["joints.csv"] = to_json(JointWriter::columns(model));
  if (outputs.contacts) j["contacts.csv"] = to_json(ContactWriter::columns());
  if (outputs.energy) j["energy.csv"] = to_json(EnergyWriter::columns());
  return j;
}

}  // namespace snake::io
