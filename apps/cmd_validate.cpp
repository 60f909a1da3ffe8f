// snakesim validate SCENE.json: exit 0 if valid, else 2 with one line per problem on stderr.
#include <iostream>

#include "apps/app_common.hpp"
#include "apps/commands.hpp"

namespace snake::app {

namespace {
int g_exit = 0;
}

void set_exit_code(int code) { g_exit = code; }
int exit_code() { return g_exit; }

void add_validate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("validate", "Check a scene file; exit 0 if valid, else 2");
  auto scene = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  cmd->add_option("scene", *scene, "Scene file (JSON)")->required();
  add_set_option(cmd, *sets);
  cmd->callback([scene, sets] {
    io::Scene s;
    if (!load_scene_or_report(*scene, *sets, s)) {
      set_exit_code(2);
      return;
    }
    std::cout << *scene << ": ok (" << s.model.n << " links, " << s.model.obstacles.size()
              << " obstacles, " << s.options.run.duration << " s at dt = " << s.options.step.dt
              << " s)\n";
  });
}

}  // namespace snake::app
