// The state of an OsmesaRenderer (internal to render/): the OSMesa context and its buffer,
// the GL programs, unit meshes and render targets made once (osmesa_renderer.cpp), and the
// per-frame draw list and passes (osmesa_passes.cpp).
#pragma once

// <GL/osmesa.h> includes <GL/gl.h>: GL's entry points beyond 1.1 (render/gl_helpers.hpp) are
// declared only when this is defined first.
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/osmesa.h>

#include <Eigen/Core>
#include <memory>
#include <unordered_map>
#include <vector>

#include "render/gl_helpers.hpp"
#include "render/osmesa_renderer.hpp"
#include "render/screen_rects.hpp"

namespace snake::render {

// Shadow map texels a side (2048 cost ~4x the clear and raster, no visible gain).
inline constexpr int kShadowSize = 1024;

/// One object to draw: a unit mesh and its placement.
struct Draw {
  const GpuMesh* mesh = nullptr;
  Eigen::Matrix4f model = Eigen::Matrix4f::Identity();
  Eigen::Matrix3f normal_mat = Eigen::Matrix3f::Identity();
  Eigen::Vector3f stretch = Eigen::Vector3f::Zero();  // capsule: half the axis (u_stretch)
  Eigen::Vector3f color = Eigen::Vector3f::Ones();    // sRGB
};

struct OsmesaRenderer::Impl {
  using Mat4f = Eigen::Matrix4f;

  int width = 0, height = 0, samples = 0;
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> buffer;  // OSMesa's RGBA colour buffer, top row first
  std::vector<PixelRect> rects;      // FXAA and shadowed-ground rectangles, reused every frame
  Program object, ground, ground_lit, sky, depth, fxaa;  // ground_lit: without shadow lookups
  GpuMesh capsule, sphere, cylinder, cone, cube, quad;
  GLuint sky_vao = 0;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
  GLuint post_tex = 0;  // no-MSAA path: the FXAA rectangles' source, copied from the framebuffer
  GLuint shadow_fbo = 0, shadow_tex = 0;
  struct CachedMesh {
    std::weak_ptr<const MeshData> owner;
    GpuMesh gpu;
  };
  std::unordered_map<const MeshData*, CachedMesh> mesh_cache;
  std::vector<Draw> draws;      // reused every frame
  std::size_t first_arrow = 0;  // draws[first_arrow..]: the force arrows, drawn over the rest
  long triangles = 0;

  // osmesa_renderer.cpp: the context and what lives as long as it.
  void make_current();
  void init();     // programs, unit meshes, shadow map, MSAA or FXAA targets
  void destroy();  // everything init() made, then the context

  // osmesa_passes.cpp: one frame.
  const GpuMesh* mesh_for(const std::shared_ptr<const MeshData>& m);  // uploads once
  void purge_cache();                  // drops the meshes whose MeshData is gone
  void collect(const RenderScene& s);  // the draw list
  Mat4f light_matrix(const RenderScene& s) const;
  void draw_list(const Program& p, bool colour, std::size_t begin = 0,
                 std::size_t end = std::size_t(-1));
  void set_lighting(const Program& p, const RenderScene& s, const Mat4f& light_vp);
  void fxaa_rects(const Mat4f& view_proj);
  void draw_ground(const RenderScene& s, const Mat4f& view_proj, const Mat4f& light_vp);
  void render(const RenderScene& s, std::vector<std::uint8_t>& rgb);
};

}  // namespace snake::render
