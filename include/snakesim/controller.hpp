// Controller: your own joint references or torques from the midpoint time and state
// (GaitController is the built-in gaits).
#pragma once

#include "engine/controller.hpp"
