// snakesim_render.so's entry point (see render/renderer_plugin.hpp).
#include "render/renderer_plugin.hpp"

#include <exception>

#include "render/frame_recorder.hpp"
#include "render/osmesa_renderer.hpp"

namespace snake::render {
namespace {

RunObserver* make_recorder(const std::string& dir, const RenderOptions& o, double fps,
                           std::string& error) {
  try {
    return new FrameRecorder(dir, o, fps);
  } catch (const std::exception& e) {
    error = e.what();
    return nullptr;
  }
}
void destroy(RunObserver* r) { delete static_cast<FrameRecorder*>(r); }
bool finish(RunObserver* r) { return static_cast<FrameRecorder*>(r)->finish(); }
const std::string& error(const RunObserver* r) {
  return static_cast<const FrameRecorder*>(r)->error();
}
int frames(const RunObserver* r) { return static_cast<const FrameRecorder*>(r)->frames(); }
void set_video(RunObserver* r, VideoStream* v) { static_cast<FrameRecorder*>(r)->set_video(v); }

}  // namespace
}  // namespace snake::render

extern "C" __attribute__((visibility("default"))) const snake::render::RendererPlugin*
snakesim_renderer_plugin_v1() {
  using namespace snake::render;
  static const RendererPlugin api{&OsmesaRenderer::check_frame_size,
                                  &make_recorder,
                                  &destroy,
                                  &finish,
                                  &error,
                                  &frames,
                                  &set_video};
  return &api;
}
