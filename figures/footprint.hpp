// What the top-view figures draw of a scene: what each obstacle covers of the ground plane, and
// the terrain's heights.
#pragma once

#include <vector>

#include "engine/model.hpp"
#include "figures/plot.hpp"

namespace snake::io {

/// One PlotCircle per obstacle: cylinders as circles of their radius; boxes as their rotated
/// rectangle; meshes as the convex hull of their vertices projected on the ground (scaled,
/// rotated by yaw and moved to the centre), counter-clockwise. r is the circle's radius or
/// the largest distance of a polygon vertex from the centre.
std::vector<PlotCircle> obstacle_footprints(const Model& model);

/// One PlotTerrain per terrain piece, its heights as colours: heightfields as their grid, box
/// tops and the upward triangles of meshes as polygons (at most ~20000 a piece: a figure, not a
/// renderer).
std::vector<PlotTerrain> terrain_heights(const Model& model);

}  // namespace snake::io
