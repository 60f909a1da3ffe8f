// The renderer as a plugin (base/plugin.hpp): snakesim_render.so holds render/ with OSMesa (and
// through it LLVM), libpng and libdeflate; the command line loads it for --frames, --video and
// `figures` only (apps/render_plugin.hpp). Programs that link snakesim::snakesim use
// render/frame_recorder.hpp directly.
#pragma once

#include <string>

#include "engine/run.hpp"
#include "render/render_scene.hpp"

namespace snake::render {

class VideoStream;

/// The plugin's functions. A recorder is a FrameRecorder (render/frame_recorder.hpp) seen as
/// the run's observer; the other calls take it back.
struct RendererPlugin {
  /// OsmesaRenderer::check_frame_size.
  bool (*check_frame_size)(int width, int height, std::string& error);
  /// A FrameRecorder(frames_dir, options, fps); nullptr with `error` when it cannot be made.
  RunObserver* (*make_recorder)(const std::string& frames_dir, const RenderOptions& options,
                                double fps, std::string& error);
  void (*destroy)(RunObserver* recorder);
  /// FrameRecorder::finish, error, frames.
  bool (*finish)(RunObserver* recorder);
  const std::string& (*error)(const RunObserver* recorder);
  int (*frames)(const RunObserver* recorder);
  /// FrameRecorder::set_video: also hand every frame to `video` (owned by the caller, which
  /// outlives the run; a VideoStream is GL-free, so the command line makes it itself).
  void (*set_video)(RunObserver* recorder, VideoStream* video);
};

}  // namespace snake::render

/// The plugin's one entry point.
extern "C" const snake::render::RendererPlugin* snakesim_renderer_plugin_v1();
