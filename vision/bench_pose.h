// What vision sees of the world: the bench's geometry and a snapshot of the two
// moving bodies' poses (like an abstract scene), never the physics engine.
// World frame W: x along the rail, y up, z toward the camera; the pivot moves on
// the line y = 0, z = 0. θ is counter-clockwise from upright seen from +z, the
// convention of (90).
#pragma once

namespace twin::vision {

struct BenchPose {
  double cart_position_m = 0.0;     // α
  double pendulum_angle_rad = 0.0;  // θ
};

// Sizes of the drawn bench, metres.
struct BenchGeometry {
  double rod_length_m = 0.5;  // pivot to tip (Table I: centre of mass at 0.25 m)
  double rod_width_m = 0.012;
  double cart_width_m = 0.12;
  double cart_height_m = 0.07;  // the pivot sits 0.01 m below the cart's top edge
  double cart_depth_m = 0.06;   // its front face is the plane z = 0, the rod in front of it
  double rail_half_length_m = 0.55;
  double rail_height_m = 0.02;
};

}  // namespace twin::vision
