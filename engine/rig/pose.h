// What the camera sees of the rig's motion: a snapshot of the two moving bodies'
// poses (like an abstract scene), never the physics engine. The plant gives it, the
// renderer draws it, the estimator is compared with it.
// World frame W: x along the rail, y up, z toward the camera; the pivot moves on
// the line y = 0, z = 0. θ is counter-clockwise from upright seen from +z, the
// convention of (90).
#pragma once

namespace twin::rig {

struct Pose {
  double cart_position_m = 0.0;     // α
  double pendulum_angle_rad = 0.0;  // θ
  bool operator==(const Pose& o) const {
    return cart_position_m == o.cart_position_m && pendulum_angle_rad == o.pendulum_angle_rad;
  }
};

}  // namespace twin::rig
