// What vision sees of the world: the bench's geometry and a snapshot of the two
// moving bodies' poses (like an abstract scene), never the physics engine.
// World frame W: x along the rail, y up, z toward the camera; the pivot moves on
// the line y = 0, z = 0. θ is counter-clockwise from upright seen from +z, the
// convention of (90).
#pragma once

#include "engine/core/bench_bodies.h"

namespace twin::vision {

struct BenchPose {
  double cart_position_m = 0.0;     // α
  double pendulum_angle_rad = 0.0;  // θ
  bool operator==(const BenchPose& o) const {
    return cart_position_m == o.cart_position_m && pendulum_angle_rad == o.pendulum_angle_rad;
  }
};

// The bench's bodies (sizes, reflectances): engine/core/bench_bodies.h.
using core::BenchBodies;

}  // namespace twin::vision
