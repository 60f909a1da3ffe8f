// Simulation.render(): a frame drawn by the --frames renderer (render/), pixel-equal to the
// command line's PNG of the same state.
#include <algorithm>

#include "python/module_common.hpp"

namespace snakesim_py {

namespace {

// render()'s options: the --frames defaults and names (apps/cmd_run.cpp).
snake::render::RenderOptions render_options(const snake::io::Scene& scene,
                                            const std::string& camera, int width, int height,
                                            bool show_forces, bool timestamp,
                                            const py::object& camera_position,
                                            const py::object& camera_target) {
  snake::render::RenderOptions ro;
  if (width < 1 || height < 1) throw py::value_error("render: width and height must be >= 1 [px]");
  ro.width = width;
  ro.height = height;
  ro.show_forces = show_forces;
  ro.show_timestamp = timestamp;
  if (!snake::render::camera_from_name(camera, ro.camera))
    throw py::value_error("render: camera: unknown camera \"" + camera +
                          "\" (expected follow, top, side, fixed)");
  if (camera != "fixed" && (!camera_position.is_none() || !camera_target.is_none()))
    throw py::value_error("render: camera_position and camera_target need camera=\"fixed\"");
  if (camera == "fixed") {
    if (camera_position.is_none())
      throw py::value_error("render: camera=\"fixed\" needs camera_position (x, y, z) [m]");
    const Doubles e = shaped(camera_position, {3}, "render: camera_position");
    ro.fixed_eye = snake::Vec3(e.data()[0], e.data()[1], e.data()[2]);
  }
  ro.fixed_target = snake::Vec3(scene.start.position.x(), scene.start.position.y(), 0.0);
  if (!camera_target.is_none()) {
    const Doubles c = shaped(camera_target, {3}, "render: camera_target");
    ro.fixed_target = snake::Vec3(c.data()[0], c.data()[1], c.data()[2]);
  }
  std::string err;
  if (!snake::render::OsmesaRenderer::check_frame_size(width, height, err))
    throw py::value_error("render: " + err);
  return ro;
}

}  // namespace

py::array_t<std::uint8_t> render_frame(py::handle self, const std::string& camera, int width,
                                       int height, bool show_forces, bool timestamp,
                                       const py::object& camera_position,
                                       const py::object& camera_target) {
  const Simulation& sim = readable(self);
  const snake::render::RenderOptions ro = render_options(
      sim.scene(), camera, width, height, show_forces, timestamp, camera_position, camera_target);
  Frames& f = pysim(self)->frames;
  std::vector<std::uint8_t> rgb;
  {
    py::gil_scoped_release release;  // GL work in C++ (the simulation is not stepped meanwhile)
    if (!f.renderer || f.renderer->width() != width || f.renderer->height() != height ||
        f.thread != std::this_thread::get_id()) {
      f.renderer.reset();
      f.renderer = std::make_unique<snake::render::OsmesaRenderer>(width, height);
      f.thread = std::this_thread::get_id();
    }
    if (!f.have_resources) {
      f.resources = snake::render::make_scene_resources(sim.model());
      f.have_resources = true;
    }
    const snake::render::RenderScene scene =
        snake::render::build_render_scene(sim.model(), sim.state(), sim.forces(), ro, &f.resources);
    f.renderer->render(scene, rgb);
  }
  py::array_t<std::uint8_t> img({static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width),
                                 static_cast<py::ssize_t>(3)});
  std::copy(rgb.begin(), rgb.end(), img.mutable_data());
  return img;
}

}  // namespace snakesim_py
