#include "render/screen_rects.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace snake::render {

bool screen_rect(const Eigen::Matrix4f& view_proj, const Eigen::Matrix4f& model,
                 const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                 const Eigen::Vector3f& stretch, int width, int height, int margin,
                 PixelRect& out) {
  float xmin = INFINITY, ymin = INFINITY, xmax = -INFINITY, ymax = -INFINITY;
  bool behind = false;
  const bool stretched = stretch.squaredNorm() > 0.0f;
  for (int c = 0; c < 8 && !behind; ++c) {
    const Eigen::Vector3f p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                            (c & 4) ? hi.z() : lo.z());
    const Eigen::Vector4f w = model * p.homogeneous();
    for (int s = stretched ? -1 : 0; s <= (stretched ? 1 : 0); s += 2) {
      const Eigen::Vector4f clip =
          view_proj * (w + float(s) * Eigen::Vector4f(stretch.x(), stretch.y(), stretch.z(), 0.0f));
      if (!(clip.w() > 1e-6f)) {
        behind = true;
        break;
      }
      const float x = clip.x() / clip.w(), y = clip.y() / clip.w();
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
  }
  if (behind) {
    out = PixelRect{0, 0, width, height};
    return true;
  }
  auto to_px = [](float ndc, int size) { return 0.5f * (ndc + 1.0f) * float(size); };
  const float fx0 = std::max(to_px(xmin, width) - float(margin), 0.0f);
  const float fy0 = std::max(to_px(ymin, height) - float(margin), 0.0f);
  const float fx1 = std::min(to_px(xmax, width) + float(margin), float(width));
  const float fy1 = std::min(to_px(ymax, height) + float(margin), float(height));
  if (!(fx0 < fx1 && fy0 < fy1)) return false;  // off screen (or NaN)
  out = PixelRect{int(std::floor(fx0)), int(std::floor(fy0)), int(std::ceil(fx1)),
                  int(std::ceil(fy1))};
  return true;
}

void ground_shadow_box(const Eigen::Matrix4f& model, const Eigen::Vector3f& lo,
                       const Eigen::Vector3f& hi, const Eigen::Vector3f& stretch,
                       const Eigen::Vector3f& to_sun, float ground_z, float margin,
                       Eigen::Vector3f& out_lo, Eigen::Vector3f& out_hi) {
  Eigen::Vector2f bmin(INFINITY, INFINITY), bmax(-INFINITY, -INFINITY);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3f p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                            (c & 4) ? hi.z() : lo.z());
    const Eigen::Vector3f w = (model * p.homogeneous()).head<3>();
    for (int s = -1; s <= 1; s += 2) {
      Eigen::Vector3f q = w + float(s) * stretch;
      q.z() = std::max(q.z(), ground_z);  // the clipped box's corners
      const Eigen::Vector2f g = q.head<2>() - ((q.z() - ground_z) / to_sun.z()) * to_sun.head<2>();
      bmin = bmin.cwiseMin(g);
      bmax = bmax.cwiseMax(g);
    }
  }
  out_lo = Eigen::Vector3f(bmin.x() - margin, bmin.y() - margin, ground_z);
  out_hi = Eigen::Vector3f(bmax.x() + margin, bmax.y() + margin, ground_z);
}

bool ground_covers_view(const Eigen::Matrix4d& view_proj, const Eigen::Vector2d& centre,
                        double half_extent, double ground_z) {
  const Eigen::Matrix4d inv = view_proj.inverse();
  if (!inv.allFinite()) return false;
  for (int c = 0; c < 4; ++c) {
    const double x = (c & 1) ? 1.0 : -1.0, y = (c & 2) ? 1.0 : -1.0;
    const Eigen::Vector4d n = inv * Eigen::Vector4d(x, y, -1.0, 1.0),
                          f = inv * Eigen::Vector4d(x, y, 1.0, 1.0);
    const Eigen::Vector3d a = n.head<3>() / n.w(), b = f.head<3>() / f.w();
    const double dz = b.z() - a.z();
    if (!(std::abs(dz) > 1e-12)) return false;
    const double t = (ground_z - a.z()) / dz;
    if (!(t >= 0.0 && t <= 1.0)) return false;
    const Eigen::Vector3d p = a + t * (b - a);
    if (!(std::abs(p.x() - centre.x()) <= half_extent &&
          std::abs(p.y() - centre.y()) <= half_extent))
      return false;
  }
  return true;
}

void merge_rects(std::vector<PixelRect>& rects, long slack) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < rects.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < rects.size(); ++j) {
        const PixelRect& a = rects[i];
        const PixelRect& b = rects[j];
        const PixelRect u{std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1),
                          std::max(a.y1, b.y1)};
        if (u.area() <= a.area() + b.area() + slack) {
          rects[i] = u;
          rects[j] = rects.back();
          rects.pop_back();
          merged = true;
          break;
        }
      }
  }
}

}  // namespace snake::render
