#include "render/frame_recorder.hpp"

#include <stdexcept>

#include "scene/mesh.hpp"

namespace snake::render {

namespace {
std::shared_ptr<const MeshData> load_link_mesh(const RenderOptions& o) {
  if (o.link_mesh.empty()) return nullptr;
  io::TriMesh tm;
  std::string err;
  if (!io::load_mesh(o.link_mesh, o.link_mesh_scale, tm, err))
    throw std::runtime_error("link mesh: " + err);
  auto m = std::make_shared<MeshData>();
  for (const auto& v : tm.vertices) m->vertices.push_back(v.cast<float>());
  m->triangles = tm.triangles;
  return m;
}
}  // namespace

FrameRecorder::FrameRecorder(std::string frames_dir, RenderOptions options, double fps)
    : dir_(std::move(frames_dir)),
      options_(std::move(options)),
      fps_(fps),
      renderer_(options_.width, options_.height, options_.msaa_samples),
      writer_(dir_.empty()
                  ? nullptr
                  : std::make_unique<FrameWriter>(dir_, options_.width, options_.height, 3)),
      link_mesh_(load_link_mesh(options_)) {
  if (!(fps > 0.0)) throw std::runtime_error("FrameRecorder: fps must be > 0");
}

FrameRecorder::~FrameRecorder() { finish(); }

void FrameRecorder::on_start(const Model& model, const Options&, const State&) {
  resources_ = make_scene_resources(model, link_mesh_);
  have_resources_ = true;
}

void FrameRecorder::on_sample(const Model& model, const State& state,
                              const std::vector<ContactForce>& forces) {
  if (finished_ || !error_.empty()) return;
  if (state.t <= last_t_ + 1e-9) return;  // the final sample can repeat the last k / fps
  last_t_ = state.t;
  if (!have_resources_) {
    resources_ = make_scene_resources(model, link_mesh_);
    have_resources_ = true;
  }
  try {
    const RenderScene scene = build_render_scene(model, state, forces, options_, &resources_);
    std::vector<std::uint8_t> buf = writer_ ? writer_->acquire() : std::move(frame_);
    renderer_.render(scene, buf);
    if (video_) video_->write(buf);  // a copy, queued for the encoder
    if (writer_)
      writer_->submit(std::move(buf));
    else
      frame_ = std::move(buf);
    ++frames_;
  } catch (const std::exception& e) {
    error_ = std::string("frame ") + std::to_string(frames_) + ": " + e.what();
  }
}

void FrameRecorder::on_finish(const Model&, const State&, const RunResult&) { finish(); }

bool FrameRecorder::finish() {
  if (!finished_) {
    finished_ = true;
    std::string err;
    if (writer_ && !writer_->finish(err) && error_.empty()) error_ = err;
  }
  return error_.empty();
}

}  // namespace snake::render
