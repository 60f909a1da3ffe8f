// The renderer for --frames, --video and `figures`, loaded from its plugin on first use
// (render/renderer_plugin.hpp), so that other runs never load OSMesa and LLVM.
#pragma once

#include <memory>
#include <string>

#include "engine/run.hpp"
#include "render/render_scene.hpp"

namespace snake::render {
struct RendererPlugin;
class VideoStream;
}  // namespace snake::render

namespace snake::app {

/// The loaded renderer plugin; nullptr with `error` saying why it could not be loaded.
const render::RendererPlugin* renderer(std::string& error);

/// A frame recorder made by the plugin: the run's observer, and finish/error/frames.
class Recorder {
 public:
  /// Loads the plugin and makes the recorder (`frames_dir` empty: no PNG files, for a video
  /// alone); throws std::runtime_error naming what failed
  /// (no plugin, no OSMesa context, a folder that cannot be made, a link mesh that does not load).
  Recorder(const std::string& frames_dir, const render::RenderOptions& options, double fps);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  RunObserver* get() const { return observer_; }
  /// Also hands every frame to `video` (not owned; it must outlive the run): --video.
  void set_video(render::VideoStream* video);
  bool finish();
  const std::string& error() const;
  int frames() const;
  const std::string& frames_dir() const { return dir_; }

 private:
  const render::RendererPlugin* api_ = nullptr;
  RunObserver* observer_ = nullptr;
  std::string dir_;
};

/// OsmesaRenderer::check_frame_size through the plugin (false with `error` also when the
/// plugin cannot be loaded).
bool check_frame_size(int width, int height, std::string& error);

}  // namespace snake::app
