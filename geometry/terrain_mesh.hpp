// Triangulation of the terrain pieces (beyond the paper): heightfields and box steps become
// triangle surfaces in I (TerrainPiece::vertices / triangles), counter-clockwise seen from
// outside (from above for a heightfield). Eigen only.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/shapes.hpp"

namespace snake::geometry {

/// Heightfield: sample (c, r) at (origin.x + c cell, origin.y + r cell, heights[r cols + c]);
/// two triangles per cell, split along the diagonal from sample (c, r) to (c+1, r+1).
void triangulate_heightfield(TerrainPiece& piece);

/// Box standing on z = 0: centre (center, size.z / 2), extents size, yaw about e_z^I; the top
/// and the four sides (10 triangles; the bottom rests on the ground and is left out).
void triangulate_box(TerrainPiece& piece);

/// Mesh: vertices given in the piece frame are scaled, yawed and moved to position, in place.
void place_mesh(TerrainPiece& piece);

/// Height of a heightfield at (x, y) on its triangulation (NaN outside it) [m].
double heightfield_height(const TerrainPiece& piece, double x, double y);

}  // namespace snake::geometry
