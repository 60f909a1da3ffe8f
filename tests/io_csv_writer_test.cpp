// The CsvWriter base (output/csv_writer.hpp): each writer's header row is its columns() names in
// order, columns.json lists the same columns (output/columns.hpp), and a file that cannot be
// created raises the failure flag and names the file, for every writer alike.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "engine/kinematics.hpp"
#include "output/columns.hpp"
#include "output/joint_writer.hpp"
#include "output/ledger_writers.hpp"
#include "output/run_writers.hpp"
#include "tests/support/files.hpp"
#include "tests/support/scenes.hpp"
#include "tests/test_temp_dir.hpp"

namespace snake::io {
namespace {

using snake::test::TempDir;

using snake::test::first_line;

std::string names(const Columns& c) {
  std::string s;
  for (const Column& col : c) s += (s.empty() ? "" : ",") + col.name;
  return s;
}

struct Writers {
  std::vector<std::unique_ptr<CsvWriter>> all;
  std::vector<Columns> columns;
  std::vector<std::string> files;
  Writers(const std::string& dir, const Model& m) {
    all.push_back(std::make_unique<TrajectoryWriter>(dir + "/trajectory.csv", 10.0, true));
    columns.push_back(TrajectoryWriter::columns(m, true));
    all.push_back(std::make_unique<EventWriter>(dir + "/events.csv"));
    columns.push_back(EventWriter::columns());
    all.push_back(std::make_unique<JointWriter>(dir + "/joints.csv", 10.0));
    columns.push_back(JointWriter::columns(m));
    all.push_back(std::make_unique<ContactWriter>(dir + "/contacts.csv", 10.0));
    columns.push_back(ContactWriter::columns());
    all.push_back(std::make_unique<EnergyWriter>(dir + "/energy.csv", 10.0));
    columns.push_back(EnergyWriter::columns());
    files = {"trajectory.csv", "events.csv", "joints.csv", "contacts.csv", "energy.csv"};
  }
};

TEST(CsvWriter, HeaderRowAndColumnsJsonComeFromColumns) {
  TempDir dir("snakesim_csv_writer_");
  const Model m = scenes::straight_snake(0.05, 3);
  const State s = initial_state(m, StartParams{});
  Writers w(dir.str(), m);
  OutputSelection all;
  all.contacts = true;
  const nlohmann::json cj = columns_json(m, all, true);
  for (std::size_t k = 0; k < w.all.size(); ++k) {
    w.all[k]->on_start(m, Options{}, s);
    w.all[k]->on_finish(m, s, RunResult{});
    EXPECT_EQ(w.all[k]->error(), "") << w.files[k];
    EXPECT_EQ(first_line(dir / w.files[k]), names(w.columns[k])) << w.files[k];
    ASSERT_TRUE(cj.contains(w.files[k])) << w.files[k];
    ASSERT_EQ(cj[w.files[k]].size(), w.columns[k].size()) << w.files[k];
    for (std::size_t c = 0; c < w.columns[k].size(); ++c) {
      EXPECT_EQ(cj[w.files[k]][c]["name"], w.columns[k][c].name);
      EXPECT_EQ(cj[w.files[k]][c]["unit"], w.columns[k][c].unit);
      EXPECT_FALSE(w.columns[k][c].meaning.empty()) << w.columns[k][c].name;
    }
  }
  // 3 links: t, the CG, 7 numbers and 6 velocities a link; 2 joints of 6 columns.
  EXPECT_EQ(w.columns[0].size(), 4u + 13u * 3u);
  EXPECT_EQ(w.columns[2].size(), 1u + 6u * 2u);
  EXPECT_EQ(names(w.columns[1]), "t,kind,link,target");
}

TEST(CsvWriter, AFileThatCannotBeCreatedRaisesTheFlagAndNamesIt) {
  TempDir dir("snakesim_csv_writer_");
  const Model m = scenes::straight_snake(0.05, 3);
  const State s = initial_state(m, StartParams{});
  Writers w(dir.str() + "/missing_folder", m);
  for (std::size_t k = 0; k < w.all.size(); ++k) {
    std::atomic<bool> flag{false};
    w.all[k]->set_failure_flag(&flag);
    w.all[k]->on_start(m, Options{}, s);
    EXPECT_TRUE(flag.load()) << w.files[k];
    EXPECT_NE(w.all[k]->error().find("missing_folder/" + w.files[k]), std::string::npos)
        << w.all[k]->error();
    w.all[k]->on_finish(m, s, RunResult{});
    EXPECT_FALSE(std::filesystem::exists(dir.str() + "/missing_folder")) << w.files[k];
  }
}

}  // namespace
}  // namespace snake::io
