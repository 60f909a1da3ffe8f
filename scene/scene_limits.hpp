// Limits that keep a scene runnable (issue 18): what a scene file may ask for before the run
// would crash, overflow a size, exhaust memory or never end. Each limit names why it is there;
// the scene validator (scene/scene.cpp) and `run` after its command-line overrides both apply
// check_scene_limits(), so `--dt`/`--sample-rate` cannot get around them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scene/scene.hpp"

namespace snake::io {

/// Scene files larger than this are refused before they are read (a scene is a few kB; 64 MB
/// holds ~1e6 obstacles, beyond kMaxObstacles anyway). Also bounds reading a non-regular file
/// such as /dev/zero or a pipe.
constexpr std::uintmax_t kMaxSceneFileBytes = 64u << 20;
/// Mesh files (obstacles and the link mesh), checked before assimp reads them.
constexpr std::uintmax_t kMaxMeshFileBytes = 64u << 20;
/// Triangles of one mesh: FCL's BVH and the renderer hold them all; 1e6 is ~100 MB there.
constexpr std::size_t kMaxMeshTriangles = 1'000'000;
/// |coordinate| of every position and extent in the scene [m]: beyond ~1e150 FCL's tree
/// arithmetic overflows to inf/NaN and crashes; 1e6 m (1000 km) is far beyond any obstacle
/// course and keeps contact geometry at ~1e-10 m resolution in double precision.
constexpr double kMaxCoordinate = 1e6;
/// Obstacles: FCL's broad phase and the start-overlap check are built once per run.
constexpr std::size_t kMaxObstacles = 100'000;
/// links x obstacles: the engine keeps per-(link, obstacle) contact state (warm start, 3 ids
/// and 32 bytes per pair; event flags, 6 bytes per pair), so 1e7 pairs is ~400 MB and the ids
/// 2n + 3 n nu stay far inside an int (int overflow at ~7e8 pairs crashed before).
constexpr double kMaxLinkObstaclePairs = 1e7;
/// links x mesh triangles: the validator's start-overlap check visits every pair (~50 ns each).
constexpr double kMaxLinkMeshTrianglePairs = 1e8;
/// Steps: duration / dt. 1e12 steps is years of wall time at ~15 us a step; at least 1e8 must
/// stay valid (long runs at fine dt).
constexpr double kMaxSteps = 1e12;
/// Gauss-Seidel sweeps of the fallback per step: each sweep is O(m^2); 1e5 sweeps of the paper
/// scene take ~0.1 s, beyond it a step could run for hours. 0 is valid (no fallback).
constexpr int kMaxFallbackIterations = 100'000;
/// Newton iterations per step (each O(n)); it converges in ~10 or not at all.
constexpr int kMaxNewtonIterations = 100'000;

/// The problems of a resolved scene against the limits above, as ("field", "message") pairs:
/// sample_rate at most 1/dt (one sample per step; more would only repeat interpolated
/// states and a huge rate never ends), duration / dt at most kMaxSteps, coordinates, counts
/// and work. Empty when the scene is within every limit.
std::vector<std::pair<std::string, std::string>> check_scene_limits(const Scene& scene);

/// Reads a scene file of at most kMaxSceneFileBytes into `text`; false with `error` ("cannot
/// open file", "file is larger than the 64 MB limit for scene files", ...) otherwise.
bool read_scene_file(const std::string& path, std::string& text, std::string& error);

}  // namespace snake::io
