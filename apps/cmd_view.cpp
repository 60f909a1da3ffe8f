// snakesim view DIR: DIR/replay.html, the browser replay of a run folder (render/replay.hpp).
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "render/replay.hpp"

namespace snake::app {

int write_replay_or_report(const std::string& dir, bool quiet) {
  render::ReplayResult r;
  std::string err;
  if (!render::write_replay(dir, r, err)) {
    std::cerr << "snakesim view: " << err << "\n";
    return r.write_failed ? 3 : 2;
  }
  if (!quiet)
    std::printf("  replay: %s (%d samples, %ld contacts, %.1f MB)\n", r.path.c_str(), r.samples,
                r.contacts, double(r.bytes) / 1e6);
  return 0;
}

void add_view_command(CLI::App& app) {
  struct Args {
    std::string dir;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "view", "Write DIR/replay.html, a self-contained browser replay of a run folder");
  cmd->add_option("dir", a->dir, "Run folder (of snakesim run, or a sweep's runs/case_...)")
      ->required();
  cmd->add_flag("--quiet", a->quiet, "No summary line");
  cmd->callback([a] { set_exit_code(write_replay_or_report(a->dir, a->quiet)); });
}

}  // namespace snake::app
