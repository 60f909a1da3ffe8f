// A RunObserver that renders a frame at every sample (fps samples per second of simulated
// time): (model, state, forces) -> RenderScene -> OsmesaRenderer -> FrameWriter (async PNG)
// and/or a VideoStream (raw frames piped into ffmpeg while the run goes on).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/run.hpp"
#include "render/frame_writer.hpp"
#include "render/osmesa_renderer.hpp"
#include "render/render_scene.hpp"
#include "render/video_stream.hpp"

namespace snake::render {

class FrameRecorder : public RunObserver {
 public:
  /// Writes `frames_dir`/frame_00000.png, ... (the app passes OUT/frames; empty: no PNG files,
  /// for a recording that only streams a video). Creates the directory and the GL context
  /// here: throws std::runtime_error naming what failed (no OSMesa context, a directory that
  /// cannot be made, a link mesh that does not load).
  FrameRecorder(std::string frames_dir, RenderOptions options, double fps);
  /// Also hands every frame to `video` (not owned; it must outlive the run), e.g. --video.
  void set_video(VideoStream* video) { video_ = video; }
  ~FrameRecorder() override;

  double sample_rate() const override { return fps_; }
  void on_start(const Model& model, const Options& options, const State& state) override;
  void on_sample(const Model& model, const State& state,
                 const std::vector<ContactForce>& forces) override;
  void on_finish(const Model& model, const State& state, const RunResult& result) override;

  /// Waits for the PNG worker (also done by on_finish). False if any frame failed; see error().
  bool finish();
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  int frames() const { return frames_; }
  const std::string& frames_dir() const { return dir_; }

 private:
  std::string dir_;
  RenderOptions options_;
  double fps_;
  OsmesaRenderer renderer_;
  std::unique_ptr<FrameWriter> writer_;  // null without PNG files
  VideoStream* video_ = nullptr;
  std::vector<std::uint8_t> frame_;  // the frame buffer when there is no writer
  SceneResources resources_;
  bool have_resources_ = false;
  std::shared_ptr<const MeshData> link_mesh_;
  double last_t_ = -1e300;
  int frames_ = 0;
  bool finished_ = false;
  std::string error_;
};

}  // namespace snake::render
