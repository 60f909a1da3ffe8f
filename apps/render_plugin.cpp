#include "apps/render_plugin.hpp"

#include <stdexcept>

#include "base/plugin.hpp"
#include "render/renderer_plugin.hpp"

namespace snake::app {

const render::RendererPlugin* renderer(std::string& error) {
  void* entry = io::plugin_symbol("render", "snakesim_renderer_plugin_v1", error);
  if (entry == nullptr) return nullptr;
  return reinterpret_cast<decltype(&snakesim_renderer_plugin_v1)>(entry)();
}

Recorder::Recorder(const std::string& frames_dir, const render::RenderOptions& options, double fps)
    : dir_(frames_dir) {
  std::string error;
  api_ = renderer(error);
  if (api_ == nullptr) throw std::runtime_error(error);
  observer_ = api_->make_recorder(frames_dir, options, fps, error);
  if (observer_ == nullptr) throw std::runtime_error(error);
}

Recorder::~Recorder() {
  if (observer_ != nullptr) api_->destroy(observer_);
}

bool Recorder::finish() { return api_->finish(observer_); }
const std::string& Recorder::error() const { return api_->error(observer_); }
int Recorder::frames() const { return api_->frames(observer_); }
void Recorder::set_video(render::VideoStream* video) { api_->set_video(observer_, video); }

bool check_frame_size(int width, int height, std::string& error) {
  const render::RendererPlugin* api = renderer(error);
  return api != nullptr && api->check_frame_size(width, height, error);
}

}  // namespace snake::app
