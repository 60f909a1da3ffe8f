// OSMesa back end, one frame. Per frame: a depth-only pass into the sun's shadow map, then the
// colour pass (objects, ground, sky) into a single-sampled texture, copied to OSMesa's
// framebuffer with FXAA applied only in screen rectangles around the objects (default), or into
// a multisampled FBO blitted to it (msaa_samples 4); glFinish then copies the framebuffer into
// OSMesa's RGBA buffer top row first (OSMESA_Y_UP 0), and one pass packs it to RGB8. The unit
// meshes (capsule, sphere, cylinder, box, cone) are made once; objects differ only by uniforms.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/osmesa_impl.hpp"

namespace snake::render {
namespace {

using Mat4f = Eigen::Matrix4f;
using Mat3f = Eigen::Matrix3f;
using Vec3f = Eigen::Vector3f;

// Rotation taking e_z to the unit vector `d`.
Eigen::Matrix3d frame_z_to(const Eigen::Vector3d& d) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
}

Mat4f affine(const Eigen::Matrix3d& RS, const Eigen::Vector3d& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = RS;
  m.block<3, 1>(0, 3) = t;
  return m.cast<float>();
}

}  // namespace

const GpuMesh* OsmesaRenderer::Impl::mesh_for(const std::shared_ptr<const MeshData>& m) {
  auto it = mesh_cache.find(m.get());
  if (it != mesh_cache.end()) {
    if (it->second.owner.lock() == m) return &it->second.gpu;
    release(it->second.gpu);
    mesh_cache.erase(it);
  }
  CachedMesh c;
  c.owner = m;
  c.gpu = upload(flat_shaded(*m));
  return &mesh_cache.emplace(m.get(), c).first->second.gpu;
}

void OsmesaRenderer::Impl::purge_cache() {
  for (auto it = mesh_cache.begin(); it != mesh_cache.end();) {
    if (it->second.owner.expired()) {
      release(it->second.gpu);
      it = mesh_cache.erase(it);
    } else {
      ++it;
    }
  }
}

void OsmesaRenderer::Impl::collect(const RenderScene& s) {
  draws.clear();
  for (const Capsule& c : s.capsules) {
    const Eigen::Vector3d axis = c.b - c.a;
    const double len = axis.norm();
    const Eigen::Matrix3d R = len > 1e-12 ? frame_z_to(axis / len) : Eigen::Matrix3d::Identity();
    Draw d;
    d.mesh = &capsule;
    d.model = affine(R * c.radius, 0.5 * (c.a + c.b));
    d.normal_mat = R.cast<float>();
    d.stretch = (0.5 * axis).cast<float>();
    d.color = c.color;
    draws.push_back(d);
  }
  for (const Sphere& sp : s.spheres) {
    Draw d;
    d.mesh = &sphere;
    d.model = affine(Eigen::Matrix3d::Identity() * sp.radius, sp.center);
    d.color = sp.color;
    draws.push_back(d);
  }
  for (const Cylinder& c : s.cylinders) {
    Draw d;
    d.mesh = &cylinder;
    d.model = affine(Eigen::Vector3d(c.radius, c.radius, c.height).asDiagonal(), c.base);
    d.normal_mat =
        Eigen::Vector3f(float(1.0 / c.radius), float(1.0 / c.radius), float(1.0 / c.height))
            .asDiagonal();
    d.color = c.color;
    draws.push_back(d);
  }
  for (const Box& b : s.boxes) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(b.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Draw d;
    d.mesh = &cube;
    d.model = affine(R * b.size.asDiagonal(), b.center);
    d.normal_mat = (R * b.size.cwiseInverse().asDiagonal()).cast<float>();
    d.color = b.color;
    draws.push_back(d);
  }
  for (const MeshInstance& m : s.meshes) {
    if (!m.mesh || m.mesh->triangles.empty()) continue;
    Draw d;
    d.mesh = mesh_for(m.mesh);
    d.model = affine(m.rotation * m.scale, m.position);
    d.normal_mat = m.rotation.cast<float>();
    d.color = m.color;
    draws.push_back(d);
  }
  first_arrow = draws.size();
  for (const Arrow& a : s.arrows) {
    const Eigen::Vector3d v = a.head - a.tail;
    const double len = v.norm();
    if (len < 1e-9) continue;
    const Eigen::Vector3d dir = v / len;
    const Eigen::Matrix3d R = frame_z_to(dir);
    const double head_len = std::min(0.4 * len, 5.0 * a.radius);
    const double shaft = len - head_len;
    Draw d;
    d.mesh = &cylinder;
    d.model = affine(R * Eigen::Vector3d(a.radius, a.radius, shaft).asDiagonal(), a.tail);
    d.normal_mat = (R * Eigen::Vector3d(1.0 / a.radius, 1.0 / a.radius, 1.0 / shaft).asDiagonal())
                       .cast<float>();
    d.color = a.color;
    draws.push_back(d);
    const double hr = 2.4 * a.radius;
    d.mesh = &cone;
    d.model = affine(R * Eigen::Vector3d(hr, hr, head_len).asDiagonal(), a.tail + shaft * dir);
    d.normal_mat =
        (R * Eigen::Vector3d(1.0 / hr, 1.0 / hr, 1.0 / head_len).asDiagonal()).cast<float>();
    draws.push_back(d);
  }
}

// Light view-projection: an orthographic box along the sun direction around the objects
// (at most 16 m across, centred on the links, so the map keeps its resolution).
Mat4f OsmesaRenderer::Impl::light_matrix(const RenderScene& s) const {
  Eigen::AlignedBox3d all, links;
  for (const Capsule& c : s.capsules) {
    for (const auto& p : {c.a, c.b}) {
      links.extend(p + Eigen::Vector3d::Constant(c.radius));
      links.extend(p - Eigen::Vector3d::Constant(c.radius));
    }
  }
  for (const MeshInstance& m : s.meshes)
    if (m.link >= 0) links.extend(m.position);
  all = links;
  for (const Sphere& sp : s.spheres) all.extend(sp.center);
  for (const Cylinder& c : s.cylinders) {
    all.extend(c.base - Eigen::Vector3d(c.radius, c.radius, 0.0));
    all.extend(c.base + Eigen::Vector3d(c.radius, c.radius, c.height));
  }
  for (const Box& b : s.boxes) {
    const double r = 0.5 * b.size.norm();
    all.extend(b.center - Eigen::Vector3d::Constant(r));
    all.extend(b.center + Eigen::Vector3d::Constant(r));
  }
  for (const MeshInstance& m : s.meshes) {
    if (m.link >= 0 || !m.mesh) continue;
    float r = 0.0f;
    for (const auto& v : m.mesh->vertices) r = std::max(r, v.norm());
    all.extend(m.position - Eigen::Vector3d::Constant(r * m.scale));
    all.extend(m.position + Eigen::Vector3d::Constant(r * m.scale));
  }
  for (const Arrow& a : s.arrows) {
    all.extend(a.tail);
    all.extend(a.head);
  }
  if (all.isEmpty()) all.extend(Eigen::Vector3d::Zero());
  Eigen::Vector3d centre = all.center();
  double radius = 0.5 * all.diagonal().norm() + 0.2;
  if (radius > 8.0 && !links.isEmpty()) {
    centre = links.center();
    radius = 8.0;
  }
  if (s.ground.enabled) {  // make sure the ground below the centre is inside the box
    radius = std::max(radius, std::abs(centre.z() - s.ground.z) + 0.2);
  }
  Camera lc;
  const Eigen::Vector3d L = s.lights.sun_direction.normalized();
  lc.target = centre;
  lc.eye = centre + (radius + 1.0) * L;
  lc.up = std::abs(L.z()) > 0.99 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  lc.orthographic = true;
  lc.ortho_half_height = radius;
  lc.near_plane = 0.5;
  lc.far_plane = 2.0 * radius + 1.5;
  return (projection_matrix(lc, 1.0) * view_matrix(lc)).cast<float>();
}

void OsmesaRenderer::Impl::draw_list(const Program& p, bool colour, std::size_t begin,
                                     std::size_t end) {
  for (std::size_t k = begin; k < std::min(end, draws.size()); ++k) {
    const Draw& d = draws[k];
    glUniformMatrix4fv(p.model, 1, GL_FALSE, d.model.data());
    glUniform3f(p.stretch, d.stretch.x(), d.stretch.y(), d.stretch.z());
    if (colour) {
      glUniformMatrix3fv(p.normal_mat, 1, GL_FALSE, d.normal_mat.data());
      set3(p.color, d.color);
      triangles += d.mesh->count / 3;
    }
    glBindVertexArray(d.mesh->vao);
    glDrawElements(GL_TRIANGLES, d.mesh->count, GL_UNSIGNED_INT, nullptr);
  }
}

void OsmesaRenderer::Impl::set_lighting(const Program& p, const RenderScene& s,
                                        const Mat4f& light_vp) {
  const Camera& cam = s.camera;
  set3(p.sun_dir, s.lights.sun_direction.normalized());
  Vec3f sun = s.lights.sun_color, amb = s.lights.ambient;
  set3(p.sun_color, sun);
  set3(p.ambient, amb);
  set3(p.eye, cam.eye);
  set3(p.view_dir, (cam.target - cam.eye).normalized());
  glUniform1i(p.ortho, cam.orthographic ? 1 : 0);
  glUniform1i(p.shadows, s.lights.shadows ? 1 : 0);
  glUniform1i(p.shadow_map, 0);
  glUniform1f(p.texel, 1.0f / float(kShadowSize));
  glUniformMatrix4fv(p.light_vp, 1, GL_FALSE, light_vp.data());
}

// FXAA in place in the default framebuffer, in the merged screen rectangles of the objects
// (3 pixels wider than their bounding boxes: FXAA changes pixels next to an edge). Each
// rectangle, 5 pixels wider again (FXAA's reach), is first copied into post_tex, the source.
void OsmesaRenderer::Impl::fxaa_rects(const Mat4f& view_proj) {
  rects.clear();
  for (const Draw& d : draws) {
    PixelRect r;
    if (screen_rect(view_proj, d.model, d.mesh->lo, d.mesh->hi, d.stretch, width, height, 3, r))
      rects.push_back(r);
  }
  if (rects.empty()) return;
  merge_rects(rects, 64 * 64);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, post_tex);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  for (const PixelRect& r : rects) {
    const int x0 = std::max(r.x0 - 5, 0), y0 = std::max(r.y0 - 5, 0);
    const int x1 = std::min(r.x1 + 5, width), y1 = std::min(r.y1 + 5, height);
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, x0, y0, x0, y0, x1 - x0, y1 - y0);
  }
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_SCISSOR_TEST);
  glUseProgram(fxaa.id);
  glUniform1i(fxaa.src, 1);
  glUniform2f(fxaa.rcp, 1.0f / float(width), 1.0f / float(height));
  glBindVertexArray(sky_vao);
  for (const PixelRect& r : rects) {
    glScissor(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
  glBindVertexArray(0);
  glActiveTexture(GL_TEXTURE0);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
}

// Shadow lookups cost the ground shader more than all else: the shadowed program runs only
// in the screen rectangles of the objects' shadows on the ground, the plain one elsewhere.
void OsmesaRenderer::Impl::draw_ground(const RenderScene& s, const Mat4f& view_proj,
                                       const Mat4f& light_vp) {
  const double he = s.ground.half_extent;
  const Mat4f m = affine(Eigen::Vector3d(he, he, 1.0).asDiagonal(),
                         Eigen::Vector3d(s.ground.center.x(), s.ground.center.y(), s.ground.z));
  auto draw = [&](const Program& p) {
    glUseProgram(p.id);
    set_lighting(p, s, light_vp);
    glUniformMatrix4fv(p.model, 1, GL_FALSE, m.data());
    glUniformMatrix4fv(p.view_proj, 1, GL_FALSE, view_proj.data());
    set3(p.color, s.ground.color);
    set3(p.line_color, s.ground.line_color);
    glUniform1f(p.spacing, float(s.ground.grid_spacing > 0 ? s.ground.grid_spacing : 1e9));
    set3(p.fog, s.background_bottom);
    glBindVertexArray(quad.vao);
    glDrawElements(GL_TRIANGLES, quad.count, GL_UNSIGNED_INT, nullptr);
  };
  const Vec3f L = s.lights.sun_direction.normalized().cast<float>();
  // ground_lit's colours: to_srgb(to_linear(c) * k) = min(c sqrt(k), 1) for the constant light k.
  const Vec3f k = s.lights.ambient + s.lights.sun_color * std::max(L.z(), 0.0f);
  const Vec3f sk = k.cwiseMax(0.0f).cwiseSqrt();
  glUseProgram(ground_lit.id);
  set3(ground_lit.lit, s.ground.color.cwiseProduct(sk).cwiseMin(1.0f).eval());
  set3(ground_lit.lit_line, s.ground.line_color.cwiseProduct(sk).cwiseMin(1.0f).eval());
  rects.clear();
  if (s.lights.shadows && L.z() > 0.05f) {
    for (const Draw& d : draws) {
      Vec3f lo, hi;
      ground_shadow_box(d.model, d.mesh->lo, d.mesh->hi, d.stretch, L, float(s.ground.z), 0.1f, lo,
                        hi);
      PixelRect r;
      if (screen_rect(view_proj, Mat4f::Identity(), lo, hi, Vec3f::Zero(), width, height, 2, r))
        rects.push_back(r);
    }
    merge_rects(rects, 64 * 64);
  } else if (s.lights.shadows) {
    rects.push_back(PixelRect{0, 0, width, height});  // low sun: long shadows everywhere
  }
  if (!rects.empty()) {
    glEnable(GL_SCISSOR_TEST);
    for (const PixelRect& r : rects) {
      glScissor(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0);
      draw(ground);
    }
    glDisable(GL_SCISSOR_TEST);
  }
  draw(ground_lit);  // the rest: fails the depth test where the shadowed ground was drawn
  triangles += 2;
}

void OsmesaRenderer::Impl::render(const RenderScene& s, std::vector<std::uint8_t>& rgb) {
  make_current();
  purge_cache();
  collect(s);
  triangles = 0;
  const Mat4f light_vp = light_matrix(s);
  const double aspect = double(width) / double(height);
  const Eigen::Matrix4d view_proj_d = projection_matrix(s.camera, aspect) * view_matrix(s.camera);
  const Mat4f view_proj = view_proj_d.cast<float>();
  // Even rejected by the depth test, a full-screen sky costs ~2 ms: skip it when hidden.
  const bool draw_sky =
      !s.ground.enabled ||
      !ground_covers_view(view_proj_d, s.ground.center.head<2>(), s.ground.half_extent, s.ground.z);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);

  // 1. Shadow map (the ground receives but does not cast).
  if (s.lights.shadows) {
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
    glViewport(0, 0, kShadowSize, kShadowSize);
    glClear(GL_DEPTH_BUFFER_BIT);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.5f, 2.0f);
    glUseProgram(depth.id);
    glUniformMatrix4fv(depth.light_vp, 1, GL_FALSE, light_vp.data());
    draw_list(depth, false);
    glDisable(GL_POLYGON_OFFSET_FILL);
  }

  // 2. Colour pass into the multisampled FBO (or straight into OSMesa's buffer), front to
  // back so that the early depth test skips hidden fragments: objects, ground, then the sky
  // on the far plane where nothing else was drawn. Every pixel is written: no colour clear.
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);  // 0 (OSMesa's) without MSAA
  glViewport(0, 0, width, height);
  glClear(GL_DEPTH_BUFFER_BIT);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, shadow_tex);

  glUseProgram(object.id);
  set_lighting(object, s, light_vp);
  glUniformMatrix4fv(object.view_proj, 1, GL_FALSE, view_proj.data());
  draw_list(object, true, 0, first_arrow);

  // The ground a little behind in depth: terrain lying on z = 0 (a flat heightfield, rubble's
  // low stones) is drawn, not the plane's grid through it.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 4.0f);
  if (s.ground.enabled) draw_ground(s, view_proj, light_vp);
  glDisable(GL_POLYGON_OFFSET_FILL);

  if (draw_sky) {
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glUseProgram(sky.id);
    set3(sky.top, s.background_top);
    set3(sky.bottom, s.background_bottom);
    glBindVertexArray(sky_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glBindVertexArray(0);
  }
  // Force arrows over everything (an arrow on an obstacle starts inside the link and points
  // into the obstacle: both would hide it), depth-tested among themselves.
  if (first_arrow < draws.size()) {
    glClear(GL_DEPTH_BUFFER_BIT);
    glUseProgram(object.id);
    draw_list(object, true, first_arrow);
  }

  if (msaa_fbo != 0) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  } else if (post_tex != 0) {
    fxaa_rects(view_proj);
  }
  glFinish();  // OSMesa copies the framebuffer into `buffer`, top row first

  // 3. RGBA -> RGB: 4-byte stores 3 bytes apart (each overlap is rewritten by the next pixel).
  const std::size_t n = std::size_t(width) * std::size_t(height);
  rgb.resize(n * 3u);
  const std::uint8_t* src = buffer.data();
  std::uint8_t* dst = rgb.data();
  for (std::size_t i = 0; i + 1 < n; ++i) std::memcpy(dst + 3 * i, src + 4 * i, 4);
  std::memcpy(dst + 3 * (n - 1), src + 4 * (n - 1), 3);
  if (s.text) draw_text(rgb, width, height, *s.text);
  for (const OverlayRect& r : s.overlay_rects) draw_rect(rgb, width, height, r);
  for (const TextOverlay& t : s.labels) draw_text(rgb, width, height, t);
}

}  // namespace snake::render
