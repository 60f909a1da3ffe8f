#include "output/version.hpp"

#ifndef SNAKESIM_VERSION
#define SNAKESIM_VERSION "unknown"
#endif

namespace snake::io {

const char* version() { return SNAKESIM_VERSION; }

}  // namespace snake::io
