// Plugs its own controller into the engine: a lateral undulation whose direction offset psi_h
// (eq. 63) steers the snake towards a goal point, from the midpoint poses the stepper passes
// to every Controller (engine/controller.hpp). Prints the CG and the distance to the goal.
//   own_controller SCENE.json [SECONDS] [GOAL_X GOAL_Y]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <snakesim/snakesim.hpp>

namespace {

class SteerTowards final : public snake::Controller {
 public:
  SteerTowards(double x, double y) : goal_(x, y) {}
  // References for the PD joints: A sin(omega t + i delta) + psi, psi from the heading error.
  void command(const snake::ControlInput& in, snake::JointCommand* out) override {
    const int n = in.model.n;
    Eigen::Vector2d cg = Eigen::Vector2d::Zero(), axis = Eigen::Vector2d::Zero();
    for (int i = 0; i < n; ++i) {
      cg += in.P[i].r_G.head<2>() / n;
      axis += in.P[i].e_z.head<2>();  // the body's mean direction, tail to head
    }
    const Eigen::Vector2d to_goal = goal_ - cg;
    const double error =
        std::atan2(axis.x() * to_goal.y() - axis.y() * to_goal.x(), axis.dot(to_goal));
    const double psi = std::clamp(-0.5 * error, -0.3, 0.3);  // [rad]; sign: alpha_h about e_y^B
    for (int j = 0; j + 1 < n; ++j)
      out[j] = {kAmplitude * std::sin(kOmega * in.t + j * kDelta) + psi, 0.0};
  }

 private:
  static constexpr double kAmplitude = 30.0 * M_PI / 180.0, kOmega = 60.0 * M_PI / 180.0,
                          kDelta = 50.0 * M_PI / 180.0;
  Eigen::Vector2d goal_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENE.json [SECONDS] [GOAL_X GOAL_Y]\n", argv[0]);
    return 2;
  }
  const double seconds = argc > 2 ? std::atof(argv[2]) : 10.0;
  const double gx = argc > 4 ? std::atof(argv[3]) : 0.0, gy = argc > 4 ? std::atof(argv[4]) : 1.0;
  try {
    snake::Simulation sim(snake::load_scene_or_throw(argv[1]));
    SteerTowards steer(gx, gy);
    sim.set_controller(&steer);  // not owned; nullptr restores the scene's gait
    const snake::Vec3 start = sim.cg();
    const double d0 = std::hypot(gx - start.x(), gy - start.y());
    std::printf("t,x_cg,y_cg,distance_to_goal\n");
    const long per_print = static_cast<long>(1.0 / sim.options().step.dt + 0.5);
    while (sim.time() < seconds - 1e-9) {
      if (!sim.step(per_print)) {
        std::fprintf(stderr, "stopped: %s\n", sim.summary().message.c_str());
        return 3;
      }
      const snake::Vec3 cg = sim.cg();
      std::printf("%.2f,%.4f,%.4f,%.4f\n", sim.time(), cg.x(), cg.y(),
                  std::hypot(gx - cg.x(), gy - cg.y()));
    }
    const snake::Vec3 cg = sim.cg();
    const double d1 = std::hypot(gx - cg.x(), gy - cg.y());
    std::printf("distance to the goal (%.2f, %.2f): %.3f m -> %.3f m\n", gx, gy, d0, d1);
    return d1 < d0 ? 0 : 1;  // the controller must bring the snake closer
  } catch (const snake::SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
