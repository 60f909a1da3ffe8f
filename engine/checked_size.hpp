// Sizes of buffers computed from scene counts (links, obstacles, rows) in std::size_t, with
// the product checked: an overflow throws std::length_error instead of wrapping to a small or
// negative size. The scene validator's work limits (scene/scene_limits.hpp) keep real scenes far
// below; this is the engine's own guard.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>

namespace snake {

/// The product of `factors`; throws std::length_error if it does not fit a std::size_t.
inline std::size_t checked_size(std::initializer_list<std::size_t> factors) {
  std::size_t p = 1;
  for (std::size_t f : factors) {
    if (f != 0 && p > std::numeric_limits<std::size_t>::max() / f)
      throw std::length_error("buffer size overflows std::size_t");
    p *= f;
  }
  return p;
}

}  // namespace snake
