// joints.csv: t, then for each joint j = 1..n-1 alpha_h_j, alpha_v_j (measured cardan angles,
// eq. 53), alpha_h_ref_j, alpha_v_ref_j (the gait's references at the row's own t, eq. 63),
// tau_h_j, tau_v_j (the PD torques of eqs. 61-62 at the row's state and references) [rad, N m].
#pragma once

#include <string>
#include <vector>

#include "engine/kinematics.hpp"
#include "engine/run.hpp"
#include "output/csv_writer.hpp"

namespace snake::io {

class JointWriter : public CsvWriter {
 public:
  JointWriter(std::string path, double rate);
  static Columns columns(const Model& model);
  void on_start(const Model& model, const Options&, const State&) override;
  void on_sample(const Model& model, const State& s, const std::vector<ContactForce>&) override;

 private:
  std::vector<LinkPose> poses_;
};

}  // namespace snake::io
