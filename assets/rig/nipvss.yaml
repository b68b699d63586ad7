# The NIPVSS rig's bodies (engine/rig/bodies.h): one description read by the
# Bullet builder (masses, inertia), the renderer (shapes, reflectances) and the
# estimator (sizes). World frame: x along the rail, y up, z toward the camera; the
# pivot moves on y = 0, z = 0 and the cart's front face is the plane z = 0.
#
# The pendulum is Table I's: a uniform rod of m = 0.109 kg and L = 0.5 m, so
# l = L/2 = 0.25 m and J = m L²/3 + m r²/4 = 0.0090843 kg m² (Table I: 0.009083; the
# 12 mm diameter adds 1.0e-6). The paper gives no other sizes: those of the cart, rail
# and stops are plausible for a bench of this kind and provisional, as are the
# reflectances (diffuse albedos near 780 nm: a dark anodized cart 0.24, a black rod
# 0.06, a white painted wall 0.8) until the bench is measured.
cart:
  width_m: 0.12
  height_m: 0.07
  depth_m: 0.06
  top_above_pivot_m: 0.01
  mass_kg: 1.0          # not in Table I; the servo drive hides it
  reflectance: 0.24
rod:
  length_m: 0.5
  diameter_m: 0.012
  mass_kg: 0.109
  reflectance: 0.06
pivot:
  radius_m: 0.011
  gap_m: 0.003
  reflectance: 0.62
rail:
  overhang_m: 0.05      # beyond the travel, plant.rail_half_length_m
  height_m: 0.02
  front_z_m: -0.03
  depth_m: 0.02
  top_above_cart_bottom_m: 0.005
  reflectance: 0.50
end_stops:
  width_m: 0.03
  beyond_rail_m: 0.02
  front_z_m: -0.015
  depth_m: 0.03
  reflectance: 0.30
wall:
  z_m: -0.2
  bottom_m: -0.12
  half_width_m: 3.0
  top_m: 3.0
  reflectance: 0.80     # where no texture is given
  # a lab wall behind the bench: a poster, a cable duct with a cable hanging from it
  # (behind the rail near x = -0.38 m), a socket, a skirting board; made by
  # scripts/make_wall_texture.py
  texture: {file: ../textures/lab_wall.png, width_m: 2.0, height_m: 1.5}
table:
  front_z_m: -0.1
  top_m: -0.12
  bottom_m: -1.0
  half_width_m: 3.0
  reflectance: 0.42
checkerboard:           # a printed 10 × 7 squares board, 60 mm squares
  cols: 9
  rows: 6
  square_m: 0.06
  black_reflectance: 0.05
  white_reflectance: 0.90
