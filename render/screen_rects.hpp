// Screen rectangles that bound drawn objects, for passes that only matter near objects (the
// FXAA post-process: sky, ground and grid are smooth or anti-aliased by their own shader).
// Pure math on Eigen types: no GL.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace snake::render {

/// Pixel rectangle [x0, x1) x [y0, y1) in GL window coordinates (y up from the bottom row).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  long area() const { return long(x1 - x0) * long(y1 - y0); }
};

/// Bounds, in pixels of a width x height viewport, of the box [lo, hi] (object space) placed by
/// `model` and seen through `view_proj`, with every corner also shifted by +-`stretch` (world
/// space; the capsule's hemispheres). Grown by `margin` pixels and clipped to the viewport.
/// A box reaching behind the eye gives the whole viewport. Returns false if nothing is visible.
bool screen_rect(const Eigen::Matrix4f& view_proj, const Eigen::Matrix4f& model,
                 const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                 const Eigen::Vector3f& stretch, int width, int height, int margin, PixelRect& out);

/// Box on the ground plane z = `ground_z` (flat: lo.z = hi.z = ground_z) that holds the shadow,
/// cast along -`to_sun` (unit, to_sun.z > 0), of the box [lo, hi] placed by `model` and
/// shifted by +-`stretch`, grown by `margin` metres. Parts below the ground cast nothing.
void ground_shadow_box(const Eigen::Matrix4f& model, const Eigen::Vector3f& lo,
                       const Eigen::Vector3f& hi, const Eigen::Vector3f& stretch,
                       const Eigen::Vector3f& to_sun, float ground_z, float margin,
                       Eigen::Vector3f& out_lo, Eigen::Vector3f& out_hi);

/// True if the square |x - cx|, |y - cy| <= half_extent of the plane z = `ground_z` covers the
/// whole viewport of `view_proj` between its near and far planes (then no sky can show): the
/// rays through the four corners all hit it, and the covered part of the screen is convex.
bool ground_covers_view(const Eigen::Matrix4d& view_proj, const Eigen::Vector2d& centre,
                        double half_extent, double ground_z);

/// Merges rectangles in place while the union of two costs no more pixels than the two apart
/// plus `slack` (the fixed cost of one more draw, in pixels). Overlaps may remain.
void merge_rects(std::vector<PixelRect>& rects, long slack);

}  // namespace snake::render
