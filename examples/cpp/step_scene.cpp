// Loads a scene, steps it and prints the centre of gravity every 0.5 s.
//   step_scene SCENE.json [SECONDS]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <snakesim/snakesim.hpp>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENE.json [SECONDS]\n", argv[0]);
    return 2;
  }
  const double seconds = argc > 2 ? std::atof(argv[2]) : 2.0;
  try {
    snake::Simulation sim(snake::load_scene_or_throw(argv[1]));
    const long per_print = static_cast<long>(0.5 / sim.options().step.dt + 0.5);
    std::printf("t,x_cg,y_cg,z_cg\n");
    while (true) {
      const snake::Vec3 cg = sim.cg();
      std::printf("%.3f,%.6f,%.6f,%.6f\n", sim.time(), cg.x(), cg.y(), cg.z());
      if (sim.time() >= seconds - 1e-9) break;
      if (!sim.step(per_print)) {
        std::fprintf(stderr, "stopped: %s\n", sim.summary().message.c_str());
        return 3;
      }
    }
    const snake::RunResult r = sim.summary();
    std::printf("%ld steps, %.2f us a step, max penetration %.3g m\n", r.steps,
                1e6 * r.wall_seconds / static_cast<double>(r.steps), r.max_penetration);
  } catch (const snake::SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());  // the lines of `snakesim validate`
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
