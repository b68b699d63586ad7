// The rig description (engine/rig/bodies.h): the shipped asset is Table I's
// pendulum, the physics and the design model take their masses from it, and its
// mistakes are reported in its own file.
#include "engine/rig/bodies.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/plant/bullet_plant.h"
#include "engine/scene/scene.h"
#include "scene_test_util.h"

namespace twin::engine {
namespace {

using testing::SourcePath;
using testing::TempDir;

// J about a transverse axis through one end of a solid cylinder, by a midpoint rule
// over its volume: ∫ (x² + y²) dm with y along the axis, x across it
double NumericalInertia(const rig::RodBody& rod) {
  const int ny = 400, nd = 60;
  const double r = rod.diameter_m / 2, dy = rod.length_m / ny, dd = 2 * r / nd;
  double sum = 0, volume = 0;
  for (int i = 0; i < nd; ++i) {
    for (int k = 0; k < nd; ++k) {
      const double x = -r + (i + 0.5) * dd, z = -r + (k + 0.5) * dd;
      if (x * x + z * z > r * r) continue;
      for (int j = 0; j < ny; ++j) {
        const double y = (j + 0.5) * dy;
        sum += (x * x + y * y) * dd * dd * dy;
      }
      volume += dd * dd * rod.length_m;
    }
  }
  return rod.mass_kg * sum / volume;
}

TEST(RigBodies, TheShippedRodIsTableIsPendulum) {
  const Scene s = LoadScene(SourcePath("scenes/nipvss.yaml"));
  const CartPendulumParams& p = *s.cart_pendulum();
  EXPECT_NE(p.bodies->file.find("assets/rig/nipvss.yaml"), std::string::npos);
  // Table I: m = 0.109 kg, l = 0.25 m, J = 0.009083 kg m²
  EXPECT_DOUBLE_EQ(p.pendulum_mass_kg(), 0.109);
  EXPECT_DOUBLE_EQ(p.com_length_m(), 0.25);
  EXPECT_NEAR(p.inertia_pivot_kgm2() / 0.009083, 1.0, 2e-4);
  EXPECT_NEAR(p.inertia_pivot_kgm2() / NumericalInertia(p.rig_bodies.rod), 1.0, 1e-4);
  // (90) on these: lmg/J and ml/J in A and B of the design model
  EXPECT_NEAR(s.design.plant.A(3, 1), 0.25 * 0.109 * 9.81 / p.inertia_pivot_kgm2(), 1e-12);
  EXPECT_NEAR(s.design.plant.B(3, 0), 0.25 * 0.109 / p.inertia_pivot_kgm2(), 1e-12);
  // the camera films the same bodies
  EXPECT_EQ(s.vision.geometry.rod.length_m, p.rig_bodies.rod.length_m);
  EXPECT_DOUBLE_EQ(s.vision.geometry.rail_half_length_m, p.rail_half_length_m + p.rig_bodies.rail.overhang_m);
}

TEST(RigBodies, TheInertiaFormulaMatchesTheVolumeIntegral) {
  for (const rig::RodBody rod :
       {rig::RodBody{0.5, 0.012, 0.109}, rig::RodBody{0.3, 0.04, 1.0}, rig::RodBody{1.2, 0.1, 2.5}}) {
    EXPECT_NEAR(rod.inertia_pivot_kgm2() / NumericalInertia(rod), 1.0, 2e-4) << rod.length_m;
  }
}

// The Bullet builder takes the rod of the description: a longer, heavier rod swings
// with the small-amplitude period 2π √(J / (m g l)) of its own J
TEST(RigBodies, BulletSwingsWithTheDescriptionsRod) {
  BulletPlantOptions o;
  o.fall_angle_rad = 100;
  o.params.rail_half_length_m = 100;
  o.params.rig_bodies.rod = rig::RodBody{0.8, 0.05, 0.3};
  const double J = 0.3 * (0.8 * 0.8 / 3 + 0.025 * 0.025 / 4), l = 0.4;
  const double T_small = 2 * M_PI * std::sqrt(J / (0.3 * o.params.gravity_mps2 * l));
  Eigen::VectorXd x0(4);
  x0 << 0, M_PI - 0.01, 0, 0;  // hanging, 10 mrad off
  BulletCartPendulum p(o, x0);
  std::vector<double> crossings;
  double prev = p.State()(1) - M_PI;
  for (int i = 1; crossings.size() < 3 && i < 100000; ++i) {
    p.AdvanceTo(core::SecondsToTicks(i * 1e-4));
    const double now = p.State()(1) - M_PI;
    if (prev < 0 && now >= 0) crossings.push_back((i - 1) * 1e-4 + 1e-4 * (-prev) / (now - prev));
    prev = now;
  }
  ASSERT_EQ(crossings.size(), 3u);
  EXPECT_NEAR((crossings[2] - crossings[0]) / 2 / T_small, 1.0, 1e-3);
}

// a scene in DIR/scenes naming the asset DIR/assets/bench.yaml
std::string SceneWithBodies(const TempDir& dir, const std::string& asset) {
  std::filesystem::create_directories(dir.path() / "scenes");
  std::filesystem::create_directories(dir.path() / "assets");
  dir.Write("assets/bench.yaml", asset);
  return dir.Write("scenes/s.yaml",
                   "plant:\n  type: cart_pendulum\n  bodies: {file: ../assets/bench.yaml}\n"
                   "sampling: {period_s: 0.02, N1: 2, N2: 1, tau_ca_nominal_s: 0, short_tail: true}\n"
                   "controller: {design: poles, poles_s: [-1.6, -1.7, -3, -19, -35, -36, -37, -38]}\n");
}

std::string LoadError(const std::string& file) {
  try {
    LoadScene(file);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(RigBodies, TheDesignFollowsTheDescription) {
  TempDir dir;
  const Scene s = LoadScene(SceneWithBodies(dir, "rod: {length_m: 0.8, mass_kg: 0.2}\n"));
  const double J = 0.2 * (0.64 / 3 + 0.006 * 0.006 / 4);
  EXPECT_NEAR(s.design.plant.A(3, 1), 0.4 * 0.2 * 9.81 / J, 1e-9);
  EXPECT_EQ(s.vision.geometry.rod.length_m, 0.8);
}

TEST(RigBodies, MistakesInTheAssetNameItsFileLineAndKey) {
  TempDir dir;
  const std::string asset = (dir.path() / "assets" / "bench.yaml").string();
  struct Case {
    std::string text, expect;
  };
  std::filesystem::create_directories(dir.path() / "assets");
  dir.Write("assets/bad.stl", "solid nothing\nthis is not an stl\n");
  dir.Write("assets/box.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  std::filesystem::create_symlink("loop.obj", dir.path() / "assets" / "loop.obj");
  std::filesystem::create_directories(dir.path() / "assets" / "folder.png");
  std::string cover = "v -50 -50 -0.15\nv 50 -50 -0.15\nv 0 50 -0.15\n", clutter = "clutter:\n";
  for (int i = 0; i < 17; ++i) cover += "f 1 2 3\n";  // the view covered 17 times over
  dir.Write("assets/cover.obj", cover);
  for (int i = 0; i < 65; ++i) clutter += "  - {mesh: {file: box.obj}}\n";
  for (const Case& c :
       {Case{"rod:\n  mass_kg: -1\n", asset + ":2:12: rod.mass_kg: must lie in"},
        // a size no bench in a room has
        Case{"cart:\n  width_m: 1e9\n", asset + ":2:12: cart.width_m: must lie in (0, 10]"},
        Case{"wall:\n  half_width_m: 1e6\n", asset + ":2:17: wall.half_width_m: must lie in (0, 100]"},
        Case{"rod:\n  colour: 3\n", asset + ":2:3: rod.colour: unknown key 'colour'"},
        Case{"cart: {width_m: 0.01}\n", "rod.diameter_m: the rod must be narrower than the cart"},
        Case{"wall:\n  texture: {file: none.png}\n", "none.png: cannot open the file"},
        // a mesh's error at its own key: file:line:col of the asset
        Case{"cart:\n  mesh: {file: none.obj}\n", asset + ":2:16: cart.mesh.file: "},
        Case{"cart:\n  mesh: {file: none.obj}\n", "none.obj: cannot open the file"},
        Case{"clutter:\n  - {mesh: {file: bad.stl}}\n", asset + ":2:19: clutter[0].mesh.file: "},
        Case{"clutter:\n  - {mesh: {file: bad.stl}}\n", "bad.stl: not a mesh Assimp can read"},
        Case{"clutter:\n  - {mesh: {file: box.obj, scale: 0}}\n", "clutter[0].mesh.scale: must lie in"},
        // a symlink loop or a folder where a file should be: located, not a bare filesystem error
        Case{"cart:\n  mesh: {file: loop.obj}\n", asset + ":2:16: cart.mesh.file: "},
        Case{"cart:\n  mesh: {file: loop.obj}\n", "loop.obj: cannot open the file: Too many levels of symbolic links"},
        Case{"wall:\n  texture: {file: folder.png}\n", "folder.png: cannot open the file: not a regular file"},
        // what a render would draw is bounded, at the key of the mesh that costs most
        Case{"clutter:\n  - {mesh: {file: box.obj}}\n  - {mesh: {file: cover.obj}}\n",
             asset + ":3:19: clutter[1].mesh.file: the rig's meshes fill 17"},
        Case{clutter, asset + ":2:3: clutter: at most 64 objects (got 65)"}}) {
    const std::string scene = SceneWithBodies(dir, c.text);
    const std::string what = LoadError(scene);
    EXPECT_NE(what.find(scene + ":3:"), std::string::npos) << what;  // the scene's key
    EXPECT_NE(what.find("plant.bodies.file"), std::string::npos) << what;
    EXPECT_NE(what.find(c.expect), std::string::npos) << what << "\nexpected: " << c.expect;
  }
  const std::string scene = SceneWithBodies(dir, "{}\n");
  EXPECT_EQ(LoadError(scene), "");  // an empty description is the defaults
  std::filesystem::remove(asset);
  EXPECT_NE(LoadError(scene).find(asset + ": cannot open the file"), std::string::npos) << LoadError(scene);
}

}  // namespace
}  // namespace twin::engine
