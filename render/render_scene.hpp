// The render scene: (model, state, contact forces) -> plain primitives, lights and a camera.
// No GL here: the scene is plain data, testable without a context, and any rasteriser
// (render/osmesa_renderer.hpp) draws it. World frame I: z up, metres.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/contact.hpp"
#include "engine/model.hpp"
#include "engine/state.hpp"

namespace snake::render {

/// A colour in [0, 1], sRGB-encoded as the PNG's bytes are (0.5 is byte 128, not half the
/// light). The rasteriser turns object and ground colours to linear light before shading (it
/// squares them: gamma 2, close to sRGB) and back after; sky, text and overlay colours are
/// written as they are. Exception: Lights::sun_color and Lights::ambient are linear intensities.
using Color = Eigen::Vector3f;

/// Camera presets. Names for the command line: "follow", "top", "side", "fixed".
enum class CameraPreset {
  Follow,  // perspective three-quarter view tracking the CG (paper's Fig. 1)
  Top,     // orthographic from above, x to the right, y up (paper's Fig. 6)
  Side,    // perspective from -y, looking along +y at the CG
  Fixed,   // perspective from RenderOptions::fixed_eye towards fixed_target, z up
};
/// Parses "follow", "top", "side" or "fixed" (exact, lower case). Returns false for any other.
bool camera_from_name(const std::string& name, CameraPreset& out);
const char* camera_name(CameraPreset preset);

/// An axis-aligned rectangle of the ground plane for the top view [m].
struct ViewRect {
  double x_min = -1.0, y_min = -1.0, x_max = 1.0, y_max = 1.0;
};

struct RenderOptions {
  int width = 1280;  // image width [px]
  int height = 720;  // image height [px]
  CameraPreset camera = CameraPreset::Follow;
  bool show_forces = false;    // contact force arrows
  bool tint_touched = true;    // obstacles touched by a link are tinted
  bool show_timestamp = true;  // "t = 1.23 s" in the top-left corner
  // Top view only: show exactly this rectangle (grown to the image's aspect ratio) instead of
  // following the CG, so several snapshots share one frame.
  std::optional<ViewRect> top_view;
  double top_half_height = 1.6;        // Top view following the CG: half the visible height [m]
  double follow_distance = 4.6;        // Follow / Side: eye distance from the CG [m]
  double follow_elevation_deg = 35.0;  // Follow: eye elevation above the horizon [deg]
  double follow_azimuth_deg = -62.0;   // Follow: eye direction from the CG, from e_x [deg]
  Eigen::Vector3d fixed_eye = Eigen::Vector3d(0.0, -6.0, 3.0);  // Fixed: eye position in I [m]
  Eigen::Vector3d fixed_target = Eigen::Vector3d::Zero();       // Fixed: looked-at point [m]
  bool show_scale = true;         // Top view: axis ticks in metres and a scale bar
  double force_scale = 0.004;     // arrow length per newton [m/N]
  double max_arrow_length = 0.6;  // arrows are clamped to this length [m]
  // Optional render mesh for every link (OBJ/STL via io::load_mesh), in the link frame B_i:
  // z along the link axis, origin at G_i. Empty: capsules (the default).
  std::string link_mesh;
  double link_mesh_scale = 1.0;  // [-]
  int msaa_samples = 0;          // 0/1 (default): FXAA post-process; 4: 4x MSAA, ~2x slower [-]
};

/// A capsule: segment a-b swept by a sphere of `radius`.
struct Capsule {
  Eigen::Vector3d a, b;  // segment end points S_R, S_F in I [m]
  double radius = 0.0;   // [m]
  Color color;
  int link = -1;  // link index i (0-based), -1 for other capsules
};

struct Sphere {
  Eigen::Vector3d center;
  double radius = 0.0;  // [m]
  Color color;
};

/// A vertical cylinder standing on z = base_z.
struct Cylinder {
  Eigen::Vector3d base;  // centre of the bottom face in I [m]
  double radius = 0.0;   // [m]
  double height = 0.0;   // [m]
  Color color;
  int obstacle = -1;  // obstacle index j, -1 for none
};

struct Box {
  Eigen::Vector3d center;  // in I [m]
  Eigen::Vector3d size;    // full extents along the box's own axes [m]
  double yaw = 0.0;        // rotation about e_z^I [rad]
  Color color;
  int obstacle = -1;
};

/// Triangle soup shared between frames (the renderer caches it on the GPU by address).
struct MeshData {
  std::vector<Eigen::Vector3f> vertices;   // in the object frame [m]
  std::vector<Eigen::Vector3i> triangles;  // counter-clockwise seen from outside
};

/// A mesh placed in the world: p_I = position + R * (scale * v).
struct MeshInstance {
  std::shared_ptr<const MeshData> mesh;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1.0;
  Color color;
  int obstacle = -1;  // obstacle index j, -1 for a link mesh
  int link = -1;
  int terrain = -1;  // terrain piece k, -1 for none
};

/// An arrow from `tail` to `head` (shaft and cone).
struct Arrow {
  Eigen::Vector3d tail, head;  // in I [m]
  double radius = 0.01;        // shaft radius [m]
  Color color;
};

/// The ground plane z = 0 with grid lines every `grid_spacing`, drawn around `center`.
struct Ground {
  bool enabled = false;                              // Model::has_ground
  double z = 0.0;                                    // [m]
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // [m]
  double half_extent = 40.0;                         // the plane is a square of this half size [m]
  double grid_spacing = 0.5;                         // [m]
  Color color{0.80f, 0.80f, 0.78f};
  Color line_color{0.55f, 0.56f, 0.58f};
};

struct Lights {
  // Unit vector from the scene towards the sun (I frame).
  Eigen::Vector3d sun_direction = Eigen::Vector3d(-0.45, -0.55, 0.70).normalized();
  Color sun_color{1.0f, 0.97f, 0.90f};  // linear intensity (multiplies the linear albedo)
  Color ambient{0.32f, 0.34f, 0.38f};   // linear intensity
  bool shadows = true;
};

struct Camera {
  Eigen::Vector3d eye = Eigen::Vector3d(0, -5, 3);
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  bool orthographic = false;
  double fov_y_deg = 40.0;         // perspective: vertical field of view [deg]
  double ortho_half_height = 2.0;  // orthographic: half the visible height [m]
  double near_plane = 0.05;        // [m]
  double far_plane = 200.0;        // [m]
};

struct TextOverlay {
  std::string text;  // digits, space and "t=s.:-" are supported
  int x = 0, y = 0;  // top-left corner of the text [px from the image's top-left]
  int scale = 2;     // pixel size of one font cell [px]
  Color color{1.0f, 1.0f, 1.0f};
  Color shadow{0.0f, 0.0f, 0.0f};  // a one-cell drop shadow for legibility
  float backdrop = 0.45f;          // the box behind the text is darkened by this fraction [0, 1]
};

/// A filled rectangle over the image (ticks, scale bar) [px from the image's top-left].
struct OverlayRect {
  int x = 0, y = 0, w = 0, h = 0;
  Color color{1.0f, 1.0f, 1.0f};
};

struct RenderScene {
  int width = 1280, height = 720;   // [px]
  std::vector<Capsule> capsules;    // the links, i = 0..n-1 in order
  std::vector<Sphere> spheres;      // joints
  std::vector<Cylinder> cylinders;  // cylinder obstacles (finite height for display)
  std::vector<Box> boxes;
  std::vector<MeshInstance> meshes;
  std::vector<Arrow> arrows;  // contact forces (overlay)
  Ground ground;
  Lights lights;
  Camera camera;
  Color background_top{0.50f, 0.66f, 0.86f};     // sky gradient, top of the image
  Color background_bottom{0.86f, 0.90f, 0.95f};  // ... bottom of the image
  std::optional<TextOverlay> text;
  std::vector<OverlayRect> overlay_rects;  // drawn over the image after `text`
  std::vector<TextOverlay> labels;         // ... then these (tick labels, legends)
};

/// Colours used by the builder (exposed for tests).
struct Palette {
  Color link_a{0.93f, 0.52f, 0.13f};  // odd-numbered links (i = 1, 3, ...; index 0, 2, ...)
  Color link_b{0.22f, 0.24f, 0.28f};  // even-numbered links
  Color head{0.80f, 0.10f, 0.10f};    // link n
  Color joint{0.12f, 0.12f, 0.13f};
  Color obstacle{0.42f, 0.55f, 0.70f};
  Color obstacle_touched{0.25f, 0.80f, 0.35f};
  Color terrain{0.66f, 0.60f, 0.50f};       // terrain pieces (Model::terrain)
  Color force_normal{0.85f, 0.15f, 0.65f};  // force arrows on obstacles (magenta)
  Color force_ground{0.95f, 0.80f, 0.10f};  // ... on the ground and terrain (yellow)
};
const Palette& palette();

/// Height of the display cylinders (the paper's obstacles are infinitely tall) [m].
inline constexpr double kObstacleDisplayHeight = 0.5;

/// Meshes shared by every frame of a run (so the renderer uploads them once): the
/// obstacles' triangle lists converted once, and the optional link mesh.
struct SceneResources {
  std::vector<std::shared_ptr<const MeshData>> obstacle_meshes;  // per obstacle j; null if none
  std::shared_ptr<const MeshData> link_mesh;                     // replaces the capsules when set
  std::vector<std::shared_ptr<const MeshData>> terrain_meshes;   // per terrain piece k
};
/// Converts Obstacle::mesh_vertices / mesh_triangles of every mesh obstacle.
SceneResources make_scene_resources(const Model& model,
                                    std::shared_ptr<const MeshData> link_mesh = nullptr);

/// Builds the scene of one frame. `forces` may be empty. Without `resources`, mesh obstacles
/// are converted on every call (fine for a single frame).
RenderScene build_render_scene(const Model& model, const State& state,
                               const std::vector<ContactForce>& forces,
                               const RenderOptions& options,
                               const SceneResources* resources = nullptr);

/// The camera of a preset looking at `cg` (exposed for tests and figure layouts).
Camera make_camera(const RenderOptions& options, const Eigen::Vector3d& cg);

/// Column-major 4x4 view and projection matrices of the camera (OpenGL conventions).
Eigen::Matrix4d view_matrix(const Camera& camera);
Eigen::Matrix4d projection_matrix(const Camera& camera, double aspect);
/// Pixel coordinates (x right, y down, from the top-left corner; pixel centres at +0.5) of a
/// world point. Returns false when the point is behind the camera.
bool project_to_pixel(const Camera& camera, int width, int height, const Eigen::Vector3d& p,
                      double& px, double& py);

/// "t = 12.34 s"
std::string format_timestamp(double t);

}  // namespace snake::render
