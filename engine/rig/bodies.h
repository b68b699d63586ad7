// The rig's bodies as data (the physical lab bench: rig; `bench` is the benchmark
// campaign): one description of the cart, the rod and its pivot,
// the rail and its end stops, the wall and the table, and the checkerboard target,
// read from an asset file (assets/rig/*.yaml, strict like a scene) and used alike
// by the Bullet builder (masses and inertia), the renderer (shapes and reflectances)
// and the estimator's bench model (sizes). Defaults are the NIPVSS rig's.
//
// World frame W (engine/rig/pose.h): x along the rail, y up, z toward the camera;
// the pivot moves on the line y = 0, z = 0. The cart's front face is the plane z = 0,
// the rod a solid cylinder in front of it (axis in the plane z = r), hinged at its
// lower end. Its mass properties about the pivot (a uniform solid cylinder of mass m,
// length L, radius r hinged at one end, about a transverse axis):
//
//   l = L / 2,   J = m L² / 3 + m r² / 4
//
// Table I (m = 0.109 kg, l = 0.25 m, J = 0.009083 kg m²) is a uniform rod of 0.5 m:
// m L²/3 = 0.0090833 kg m², and a 12 mm diameter adds 1.0e-6 kg m² (0.01 %).
//
// Reflectances are diffuse (Lambertian) albedos at the camera's 780 nm; a wall
// texture is an image whose grey level g (0..255) is the reflectance g / 255.
//
// Shapes can come from triangle meshes (OBJ or STL, read by Assimp: vision/render/mesh.h):
// the cart's own shape in place of its box, and fixed objects on the bench (clutter).
// A mesh is seen only by the camera: the physics keeps the masses and inertia above,
// and the estimator's bench model the cart's box sizes, as a real estimator keeps its
// model when the real cart has a motor and clamps on it.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/fields.h"

namespace twin::rig {

using core::Between;
using core::NonNegative;
using core::Positive;
using core::Probability;
using core::Problem;

// The bounds of a physical bench: it fits in a room, so a body's size is above 0 and at
// most 10 m, and a wall's or a table's extent (or a picture on the wall) at most 100 m
inline core::Range BenchSize() { return {0.0, 10.0, true, false}; }
inline core::Range RoomSize() { return {0.0, 100.0, true, false}; }

// A triangle mesh file placed in a frame: p = scale · p_file + offset_m. Its triangles'
// winding or normals in the file need not be consistent: they are lit on both sides.
struct MeshPlacement {
  std::string file;    // OBJ or STL
  double scale = 1.0;  // metres per file unit (0.001 for a CAD export in mm)
  std::array<double, 3> offset_m{0.0, 0.0, 0.0};
  template <class V>
  void Fields(V& v) {
    v.Path("file", file, "an OBJ or STL file, relative to this file's folder");
    v.Field("scale", scale, Between(1e-6, 1e3), "metres per unit of the file (0.001 for millimetres)");
    v.Field("offset_m", offset_m, "added after scaling, m");
  }
};

// a fixed object on the bench (a box, a cable tray, a monitor), in the world frame W
struct ClutterBody {
  MeshPlacement mesh;
  double reflectance = 0.5;
  template <class V>
  void Fields(V& v) {
    v.Field("mesh", mesh, "its shape in the world frame");
    v.Field("reflectance", reflectance, Probability(), "diffuse reflectance");
  }
};

struct CartBody {
  double width_m = 0.12, height_m = 0.07, depth_m = 0.06;
  double top_above_pivot_m = 0.01;
  double mass_kg = 1.0;  // not in Table I; the servo drive hides it
  double reflectance = 0.24;
  std::optional<MeshPlacement> mesh;  // drawn instead of the box
  template <class V>
  void Fields(V& v) {
    v.Field("width_m", width_m, BenchSize(), "along the rail, m");
    v.Field("height_m", height_m, BenchSize(), "m");
    v.Field("depth_m", depth_m, BenchSize(), "toward the wall; its front face is the plane z = 0, m");
    v.Field("top_above_pivot_m", top_above_pivot_m, Between(0, 1), "its top edge above the pivot, m");
    v.Field("mass_kg", mass_kg, Between(1e-3, 1000), "kg (not in Table I; the servo drive hides it)");
    v.Field("reflectance", reflectance, Probability(), "diffuse reflectance");
    v.Field("mesh", mesh,
            "the cart's shape as the camera sees it, in its frame (origin at the pivot, x along the rail, "
            "y up, z toward the camera), drawn instead of the box");
  }
};

struct RodBody {
  double length_m = 0.5, diameter_m = 0.012, mass_kg = 0.109;
  double reflectance = 0.06;
  template <class V>
  void Fields(V& v) {
    v.Field("length_m", length_m, Between(0.01, 10), "pivot to tip, m");
    v.Field("diameter_m", diameter_m, Between(1e-4, 0.2), "m");
    v.Field("mass_kg", mass_kg, Between(1e-4, 100), "kg (uniform density)");
    v.Field("reflectance", reflectance, Probability(), "diffuse reflectance");
  }
  double com_length_m() const { return length_m / 2; }  // l
  double inertia_pivot_kgm2() const {                   // J
    const double r = diameter_m / 2;
    return mass_kg * (length_m * length_m / 3 + r * r / 4);
  }
};

struct PivotCap {
  double radius_m = 0.011, gap_m = 0.003, reflectance = 0.62;
  template <class V>
  void Fields(V& v) {
    v.Field("radius_m", radius_m, Between(0, 0.2), "the pivot's cap, a disk in front of the rod, m");
    v.Field("gap_m", gap_m, Between(0, 0.2), "between the rod's front and the cap, m");
    v.Field("reflectance", reflectance, Probability(), "diffuse reflectance");
  }
};

struct RailBody {
  double overhang_m = 0.05;  // beyond the cart's travel (plant.rail_half_length_m)
  double height_m = 0.02, front_z_m = -0.03, depth_m = 0.02;
  double top_above_cart_bottom_m = 0.005;
  double reflectance = 0.50;
  template <class V>
  void Fields(V& v) {
    v.Field("overhang_m", overhang_m, Between(0, 10), "the rail's ends beyond the cart's travel, m");
    v.Field("height_m", height_m, BenchSize(), "m");
    v.Field("front_z_m", front_z_m, Between(-10, 0), "its front face's z (behind the cart), m");
    v.Field("depth_m", depth_m, BenchSize(), "m");
    v.Field("top_above_cart_bottom_m", top_above_cart_bottom_m, Between(-1, 1), "m");
    v.Field("reflectance", reflectance, Probability(), "diffuse reflectance");
  }
};

struct EndStops {
  double width_m = 0.03, beyond_rail_m = 0.02, front_z_m = -0.015, depth_m = 0.03;
  double reflectance = 0.30;
  template <class V>
  void Fields(V& v) {
    v.Field("width_m", width_m, BenchSize(), "along the rail, centred on its ends, m");
    v.Field("beyond_rail_m", beyond_rail_m, Between(0, 10), "above and below the rail, m");
    v.Field("front_z_m", front_z_m, Between(-10, 0), "m");
    v.Field("depth_m", depth_m, BenchSize(), "m");
    v.Field("reflectance", reflectance, Probability(), "diffuse reflectance");
  }
};

// an image on the wall, repeated every width_m × height_m from (x = offset_m, the wall's bottom)
struct WallTexture {
  std::string file;  // a PNG, grey level = reflectance × 255 (colour made grey as OpenCV does)
  double width_m = 1.0, height_m = 0.5;
  double offset_m = 0.0;  // the image's left edge at x = offset_m (and every width_m from it)
  template <class V>
  void Fields(V& v) {
    v.Path("file", file, "a PNG image, grey level / 255 = reflectance, relative to this file's folder");
    v.Field("width_m", width_m, RoomSize(), "the image's width on the wall, m");
    v.Field("height_m", height_m, RoomSize(), "the image's height on the wall, m");
    v.Field("offset_m", offset_m, Between(-100, 100), "its left edge at x = offset_m, m");
  }
};

struct WallBody {
  double z_m = -0.2, bottom_m = -0.12, half_width_m = 3.0, top_m = 3.0;
  double reflectance = 0.80;
  std::optional<WallTexture> texture;
  template <class V>
  void Fields(V& v) {
    v.Field("z_m", z_m, Between(-100, 0), "the wall's plane behind the bench, m");
    v.Field("bottom_m", bottom_m, Between(-100, 100), "m");
    v.Field("half_width_m", half_width_m, RoomSize(), "m");
    v.Field("top_m", top_m, Between(-100, 100), "m");
    v.Field("reflectance", reflectance, Probability(), "diffuse reflectance without a texture");
    v.Field("texture", texture, "clutter on the wall (posters, cables): an image");
  }
};

struct TableBody {
  double front_z_m = -0.1, top_m = -0.12, bottom_m = -1.0, half_width_m = 3.0;
  double reflectance = 0.42;
  template <class V>
  void Fields(V& v) {
    v.Field("front_z_m", front_z_m, Between(-100, 0), "the table's front face, m");
    v.Field("top_m", top_m, Between(-100, 100), "m");
    v.Field("bottom_m", bottom_m, Between(-100, 100), "m");
    v.Field("half_width_m", half_width_m, RoomSize(), "m");
    v.Field("reflectance", reflectance, Probability(), "diffuse reflectance");
  }
};

// A printed checkerboard: cols × rows inner corners, squares of square_m, a white
// margin of one square; corner (i, j) lies at (i s, j s, 0) in the board's frame.
struct CheckerboardTarget {
  int cols = 9, rows = 6;
  double square_m = 0.06;
  double black_reflectance = 0.05, white_reflectance = 0.90;
  template <class V>
  void Fields(V& v) {
    v.Field("cols", cols, Between(3, 40), "inner corners along a row");
    v.Field("rows", rows, Between(3, 40), "inner corners along a column");
    v.Field("square_m", square_m, Between(1e-3, 1), "the squares' side, m");
    v.Field("black_reflectance", black_reflectance, Probability(), "diffuse reflectance");
    v.Field("white_reflectance", white_reflectance, Probability(), "diffuse reflectance");
  }
};

struct Bodies {
  CartBody cart;
  RodBody rod;
  PivotCap pivot;
  RailBody rail;
  EndStops end_stops;
  WallBody wall;
  TableBody table;
  CheckerboardTarget checkerboard;
  std::vector<ClutterBody> clutter;
  double rail_half_length_m = 0.55;  // drawn: the travel plus rail.overhang_m (not a key)

  template <class V>
  void Fields(V& v) {
    v.Field("cart", cart, "the cart, a box");
    v.Field("rod", rod, "the pendulum, a uniform solid cylinder hinged at its lower end");
    v.Field("pivot", pivot, "the pivot's cap");
    v.Field("rail", rail, "the rail behind the cart");
    v.Field("end_stops", end_stops, "the rail's end stops");
    v.Field("wall", wall, "the wall behind the bench");
    v.Field("table", table, "the table's front");
    v.Field("checkerboard", checkerboard, "the calibration target");
    v.Field("clutter", clutter, "fixed objects on the bench, each a mesh (at most 64)");
  }
  // objects on a bench, not a warehouse: each is drawn in every render
  static constexpr size_t kMaxClutter = 64;
  std::optional<Problem> Validate() const {
    if (clutter.size() > kMaxClutter)
      return Problem{"clutter", "at most " + std::to_string(kMaxClutter) + " objects (got " +
                                    std::to_string(clutter.size()) + "); each is drawn in every render"};
    if (rod.diameter_m >= cart.width_m) return Problem{"rod.diameter_m", "the rod must be narrower than the cart"};
    if (wall.top_m <= wall.bottom_m) return Problem{"wall.top_m", "must be above wall.bottom_m"};
    if (table.top_m <= table.bottom_m) return Problem{"table.top_m", "must be above table.bottom_m"};
    if (wall.z_m >= rail.front_z_m - rail.depth_m) return Problem{"wall.z_m", "the wall must be behind the rail"};
    return std::nullopt;
  }
};

}  // namespace twin::rig
