// The renderer against the camera model and Lambert's law, meshes, and PNG files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "vision/camera/camera_sensor.h"
#include "vision/estimate/estimator.h"
#include "vision/render/mesh.h"
#include "vision/render/png_file.h"

#include "normals.h"

namespace twin::vision {
namespace {

using testing::Normals;

TEST(Renderer, SameSceneSameImageOnOneMachine) {
  CameraConfig cam;
  Renderer a(cam, rig::Bodies{});
  const std::vector<float> first = a.Render({0.1, 0.2});
  const std::vector<float> again = a.Render({0.1, 0.2});
  Renderer b(cam, rig::Bodies{});
  EXPECT_EQ(first, again);
  EXPECT_EQ(first, b.Render({0.1, 0.2}));
  EXPECT_NE(first, b.Render({0.1, 0.21}));
}

// A moving box holds the pixels the whole frame has there: the rail's and the stops'
// quads that cannot reach the box are not drawn, and none that can is left out (the
// cart beside a stop, the rod leaning over the rail, at each of the sub-frames' jitters)
TEST(Renderer, TheMovingBoxHoldsTheWholeFramesPixels) {
  CameraConfig cam;
  const rig::Bodies g;
  Renderer r(cam, g);
  const int w = r.view().width_px, h = r.view().height_px;
  const Renderer::PixelBox all{0, 0, w - 1, h - 1};
  std::vector<float> whole(static_cast<size_t>(w) * static_cast<size_t>(h));
  int compared = 0;
  for (const rig::Pose pose : {rig::Pose{0.0, 0.0}, rig::Pose{0.47, 0.3}, rig::Pose{-0.5, -1.2}, rig::Pose{0.2, 1.5}}) {
    for (const auto& [ju, jv] : {std::pair{0.0, 0.0}, {0.125, 0.375}, {-0.375, 0.125}}) {
      const Renderer::PixelBox box = r.MovingBox(pose, ju, jv);
      const size_t box_w = static_cast<size_t>(box.col1 - box.col0 + 1);
      std::vector<float> part(box_w * static_cast<size_t>(box.row1 - box.row0 + 1));
      r.ComposeMoving(pose, ju, jv, box, part.data(), box_w);
      r.ComposeMoving(pose, ju, jv, all, whole.data(), static_cast<size_t>(w));
      for (int row = box.row0; row <= box.row1; ++row) {
        const float* in_whole = whole.data() + static_cast<size_t>(row) * static_cast<size_t>(w) + box.col0;
        const float* in_part = part.data() + static_cast<size_t>(row - box.row0) * box_w;
        ASSERT_EQ(std::memcmp(in_whole, in_part, box_w * sizeof(float)), 0)
            << "row " << row << " of the box at cart " << pose.cart_position_m << " m, rod " << pose.pendulum_angle_rad
            << " rad, jitter (" << ju << ", " << jv << ")";
      }
      compared += box.col1 > box.col0 && box.row1 > box.row0 && box.col1 - box.col0 < w - 1;
    }
  }
  EXPECT_EQ(compared, 12);  // every box smaller than the frame
}

// A body far larger than the view (the renderer bounds what it is given, whatever the
// scene reader let through) boxes the whole frame, and the frame is drawn
TEST(Renderer, ABodyFarLargerThanTheViewBoxesTheFrame) {
  CameraConfig cam;
  for (const double width_m : {10.0, 1e9, 1e300}) {
    rig::Bodies g;
    g.cart.width_m = width_m;
    Renderer r(cam, g);
    const int w = r.view().width_px, h = r.view().height_px;
    const Renderer::PixelBox box = r.MovingBox({0.0, 0.0}, 0.125, 0.375);
    EXPECT_EQ(box.col0, 0) << width_m;
    EXPECT_TRUE(box.row0 >= 0 && box.row0 < box.row1 && box.row1 <= h - 1) << width_m;
    EXPECT_EQ(box.col1, w - 1) << width_m;
    const std::vector<float> image = r.Render({0.0, 0.0});
    ASSERT_EQ(image.size(), static_cast<size_t>(w) * static_cast<size_t>(h));
    for (const float i : image) ASSERT_TRUE(std::isfinite(i)) << width_m;
  }
}


// what Lambert's law gives a surface of reflectance ρ at p with normal n:
// I = ρ (a + (1 − a) cos i (d0 / d)²), the lamp at d from p and d0 from the origin
double Lambert(const LightConfig& light, double rho, const cv::Vec3d& p, const cv::Vec3d& n) {
  const cv::Vec3d lamp(light.position_m.data());
  const cv::Vec3d to_lamp = lamp - p;
  const double d = cv::norm(to_lamp), cos_i = std::max(0.0, n.dot(to_lamp) / d);
  return rho * (light.ambient + (1 - light.ambient) * cos_i * lamp.dot(lamp) / (d * d));
}

TEST(Renderer, BodiesAppearWhereTheCameraModelProjectsThem) {
  CameraConfig cam;
  cam.distortion.assign(5, 0.0);  // the renderer's own pinhole image
  const Calibration pinhole = Calibration::Ideal(cam);
  Renderer r(cam, rig::Bodies{});
  const rig::Pose p{-0.2, 0.1};
  const std::vector<float>& img = r.Render(p);
  auto at = [&](const cv::Vec3d& w) {
    const Pixel px = pinhole.Project(w);
    return img[static_cast<size_t>(std::lround(px.v)) * CameraConfig::kWidthPx +
               static_cast<size_t>(std::lround(px.u))];
  };
  // rod midpoint is dark, a point beside it is wall
  const double rod_r = rig::Bodies{}.rod.diameter_m / 2;
  EXPECT_LT(at({-0.2 - 0.25 * std::sin(0.1), 0.25 * std::cos(0.1), 2 * rod_r}), 0.15f);
  EXPECT_GT(at({-0.2 - 0.25 * std::sin(0.1) + 0.05, 0.25 * std::cos(0.1), 0}), 0.55f);
  // the cart's front and top faces as Lambert's law lights them:
  // I = ρ (a + (1 − a) cos i (d0 / d)²), ρ = 0.24
  const LightConfig light;
  auto lambert = [&](const cv::Vec3d& p, const cv::Vec3d& n) { return Lambert(light, 0.24, p, n); };
  const cv::Vec3d front(-0.2 + 0.03, -0.03, 0), top(-0.2 + 0.03, 0.01, -0.03);
  EXPECT_NEAR(at(front), lambert(front, {0, 0, 1}), 0.01);
  EXPECT_NEAR(at(top), lambert(top, {0, 1, 0}), 0.01);
  EXPECT_GT(std::abs(lambert(front, {0, 0, 1}) - lambert(top, {0, 1, 0})), 0.02);  // the faces differ
}

// The rod is a solid cylinder lit by Lambert's law on its side and on its end, seen from
// the bench camera and from above: its back faces are culled, so a wrong winding would
// show the unlit inside, and an open end would show the cart through the tube.
TEST(Renderer, TheRodIsASolidCylinderLitOnItsSideAndItsEnd) {
  rig::Bodies g;
  g.rod.reflectance = 0.8;  // bright, so that lit and unlit faces differ widely
  const double r = g.rod.diameter_m / 2;
  const LightConfig light;
  auto lambert = [&](const cv::Vec3d& p, const cv::Vec3d& n) { return Lambert(light, 0.8, p, n); };
  auto at = [](const CameraConfig& cam, const std::vector<float>& img, const cv::Vec3d& w) {
    const Pixel px = Calibration::Ideal(cam).Project(w);
    return img[static_cast<size_t>(std::lround(px.v)) * CameraConfig::kWidthPx +
               static_cast<size_t>(std::lround(px.u))];
  };
  CameraConfig front;
  front.distortion.assign(5, 0.0);
  const cv::Vec3d side_point(0, 0.25, 2 * r);  // the upright rod's middle, facing the camera
  EXPECT_NEAR(at(front, Renderer(front, g).Render({0, 0}), side_point), lambert(side_point, {0, 0, 1}), 0.02);
  CameraConfig above = front;
  above.position_m = {0.0, 1.0, 0.5};
  above.look_at_m = {0.0, 0.5, r};
  const cv::Vec3d end_point(0, g.rod.length_m, r);  // the centre of the rod's top end
  const float end_px = at(above, Renderer(above, g).Render({0, 0}), end_point);
  EXPECT_NEAR(end_px, lambert(end_point, {0, 1, 0}), 0.02);
  EXPECT_GT(std::abs(lambert(end_point, {0, 1, 0}) - 0.8 * light.ambient), 0.1);  // lit, not the ambient alone
}

// The renderer draws the rig description it is given: a body's reflectance scales
// its pixels, and a wall texture's grey levels are the wall's reflectance.
TEST(Renderer, DrawsTheBenchDescriptionsReflectancesAndWallTexture) {
  CameraConfig cam;
  cam.distortion.assign(5, 0.0);
  const Calibration pinhole = Calibration::Ideal(cam);
  auto at = [&](const std::vector<float>& img, const cv::Vec3d& w) {
    const Pixel px = pinhole.Project(w);
    return img[static_cast<size_t>(std::lround(px.v)) * CameraConfig::kWidthPx +
               static_cast<size_t>(std::lround(px.u))];
  };
  rig::Bodies plain, bright;
  bright.cart.reflectance = 2 * plain.cart.reflectance;
  const cv::Vec3d cart_front(0.03, -0.03, 0);
  const float dim_px = at(Renderer(cam, plain).Render({0, 0}), cart_front);
  const float bright_px = at(Renderer(cam, bright).Render({0, 0}), cart_front);
  EXPECT_NEAR(bright_px / dim_px, 2.0, 0.03);
  // an image 8 × 2 px, grey 50 on its left half and 200 on the right, 2 m wide on the
  // wall from x = 0: x in [0, 1) m sees 50 / 255, x in [-1, 0) m (the tile before) 200 / 255
  const std::string file = (std::filesystem::temp_directory_path() / "twin-wall-texture-test.png").string();
  cv::Mat image(2, 8, CV_8U, cv::Scalar(50));
  image.colRange(4, 8).setTo(200);
  ASSERT_TRUE(cv::imwrite(file, image));
  rig::Bodies textured;
  textured.wall.texture = rig::WallTexture{file, 2.0, 0.5};
  const std::vector<float> with = Renderer(cam, textured).Render({0, 0});
  const std::vector<float> without = Renderer(cam, plain).Render({0, 0});
  for (const auto& [x, grey] : {std::pair{0.5, 50.0}, {-0.5, 200.0}}) {
    const cv::Vec3d wall(x, 0.3, plain.wall.z_m);
    // the lit colour is the same: the ratio is the reflectance's
    EXPECT_NEAR(at(with, wall) / at(without, wall), grey / 255 / plain.wall.reflectance, 0.03) << "x = " << x;
  }
  std::filesystem::remove(file);
  EXPECT_THROW(ReadReflectanceImage(file), RenderError);
}

// A box as an OBJ in metres (every other face wound the wrong way) and as ASCII and
// binary STL in millimetres
struct BoxFiles {
  std::string obj, ascii_stl, binary_stl;
};
BoxFiles WriteBoxMeshes(const std::string& stem, cv::Vec3d lo, cv::Vec3d hi) {
  std::vector<cv::Vec3d> v;
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]);
  // two triangles a face, outward by the right hand
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  BoxFiles f{stem + ".obj", stem + "_ascii.stl", stem + "_binary.stl"};
  std::ofstream obj(f.obj), ascii(f.ascii_stl);
  std::ofstream binary(f.binary_stl, std::ios::binary);
  for (const cv::Vec3d& p : v) obj << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << "\n";
  ascii << "solid box\n";
  char header[80] = {0};
  binary.write(header, 80);
  const std::uint32_t n = 12;
  binary.write(reinterpret_cast<const char*>(&n), 4);
  for (int t = 0; t < 12; ++t) {
    const int* q = faces[t];
    if (t % 2)
      obj << "f " << q[0] + 1 << ' ' << q[1] + 1 << ' ' << q[2] + 1 << "\n";
    else
      obj << "f " << q[0] + 1 << ' ' << q[2] + 1 << ' ' << q[1] + 1 << "\n";  // the wrong way
    ascii << "facet normal 0 0 0\nouter loop\n";
    const float zero[3] = {0, 0, 0};
    binary.write(reinterpret_cast<const char*>(zero), 12);
    for (int k = 0; k < 3; ++k) {
      const cv::Vec3d mm = 1000.0 * v[static_cast<size_t>(q[k])];
      ascii << "vertex " << mm[0] << ' ' << mm[1] << ' ' << mm[2] << "\n";
      const float xyz[3] = {float(mm[0]), float(mm[1]), float(mm[2])};
      binary.write(reinterpret_cast<const char*>(xyz), 12);
    }
    ascii << "endloop\nendfacet\n";
    const std::uint16_t attributes = 0;
    binary.write(reinterpret_cast<const char*>(&attributes), 2);
  }
  ascii << "endsolid box\n";
  return f;
}

// A cart given as a mesh of its own box renders as the box (lit by Lambert's law on
// either winding, in place, from OBJ in metres and STL in millimetres alike); a part
// of the mesh beyond the box is redrawn with the moving bodies; a fixed object in
// front of the rail hides the cart passing behind it.
TEST(Mesh, ACartMeshOfItsBoxRendersAsTheBoxAndClutterHidesIt) {
  CameraConfig cam;
  cam.distortion.assign(5, 0.0);
  const Calibration pinhole = Calibration::Ideal(cam);
  const rig::Bodies plain;
  const rig::CartBody& c = plain.cart;
  const std::string stem = (std::filesystem::temp_directory_path() / "twin-mesh-test").string();
  const cv::Vec3d lo(-c.width_m / 2, c.top_above_pivot_m - c.height_m, -c.depth_m),
      hi(c.width_m / 2, c.top_above_pivot_m, 0);
  const BoxFiles box = WriteBoxMeshes(stem, lo, hi);
  const rig::Pose pose{-0.2, 0.1};
  auto at = [&](const std::vector<float>& img, const cv::Vec3d& w) {
    const Pixel px = pinhole.Project(w);
    return img[static_cast<size_t>(std::lround(px.v)) * CameraConfig::kWidthPx +
               static_cast<size_t>(std::lround(px.u))];
  };
  auto differing = [](const std::vector<float>& a, const std::vector<float>& b) {
    int n = 0;
    for (size_t i = 0; i < a.size(); ++i) n += std::abs(a[i] - b[i]) > 0.1f;
    return n;
  };
  const std::vector<float> reference = Renderer(cam, plain).Render(pose);
  std::vector<std::vector<float>> renders;
  for (const auto& [file, scale] : {std::pair{box.obj, 1.0}, {box.ascii_stl, 0.001}, {box.binary_stl, 0.001}}) {
    rig::Bodies meshed = plain;
    meshed.cart.mesh = rig::MeshPlacement{file, scale, {0, 0, 0}};
    renders.push_back(Renderer(cam, meshed).Render(pose));
    const std::vector<float>& img = renders.back();
    // the box's 1 800 pixels differ from the box's own render at its edges only
    EXPECT_LT(differing(img, reference), 40) << file;
    for (const cv::Vec3d& p :
         {cv::Vec3d(-0.2 + 0.03, -0.03, 0), cv::Vec3d(-0.2 - 0.04, -0.01, 0), cv::Vec3d(-0.2 + 0.03, 0.01, -0.03)})
      EXPECT_NEAR(at(img, p), at(reference, p), 0.01) << file << " at " << p;
  }
  EXPECT_EQ(renders[1], renders[2]);  // ASCII and binary STL
  // the same mesh 3 cm to the side: a column of pixels 3 cm wide changes on each side
  rig::Bodies shifted = plain;
  shifted.cart.mesh = rig::MeshPlacement{box.obj, 1.0, {0.03, 0, 0}};
  EXPECT_GT(differing(Renderer(cam, shifted).Render(pose), reference), 500);
  // a mast 8 cm above the cart's top, beyond the box the moving bodies are redrawn in
  const BoxFiles mast = WriteBoxMeshes(stem + "_mast", {-0.06, -0.06, -0.06}, {-0.04, 0.09, 0.0});
  rig::Bodies masted = plain;
  masted.cart.mesh = rig::MeshPlacement{mast.obj, 1.0, {0, 0, 0}};
  Renderer masted_renderer(cam, masted);
  masted_renderer.Render({0.1, 0.0});  // the kept static layer, and a frame elsewhere
  const std::vector<float> moved = masted_renderer.Render(pose);
  EXPECT_LT(at(moved, {-0.25, 0.07, 0}), 0.4f);       // the mast's front
  EXPECT_GT(at(reference, {-0.25, 0.07, 0}), 0.55f);  // the wall without it
  // a box on the table in front of the rail, the cart behind it or away
  rig::Bodies cluttered = plain;
  const BoxFiles crate = WriteBoxMeshes(stem + "_crate", {0.15, -0.12, 0.02}, {0.25, -0.02, 0.08});
  cluttered.clutter.push_back(rig::ClutterBody{rig::MeshPlacement{crate.obj, 1.0, {0, 0, 0}}, 0.9});
  Renderer cluttered_renderer(cam, cluttered);
  const cv::Vec3d crate_front(0.2, -0.03, 0.08);
  const float away = at(cluttered_renderer.Render({-0.3, 0.0}), crate_front);
  const float behind = at(cluttered_renderer.Render({0.2, 0.0}), crate_front);
  EXPECT_GT(away, 0.6f);  // lit, reflectance 0.9
  EXPECT_FLOAT_EQ(behind, away);
  EXPECT_LT(at(Renderer(cam, plain).Render({0.2, 0.0}), crate_front), 0.3f);  // the cart, without the crate
  for (const BoxFiles& f : {box, mast, crate})
    for (const std::string& file : {f.obj, f.ascii_stl, f.binary_stl}) std::filesystem::remove(file);
}

TEST(Mesh, AFileThatIsNotAMeshIsNamed) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string missing = dir + "/twin-no-such-mesh.obj";
  const std::string garbage = dir + "/twin-garbage-mesh.stl";
  const std::string empty = dir + "/twin-empty-mesh.obj";
  std::ofstream(garbage) << "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n";
  std::ofstream(empty) << "# nothing\nv 0 0 0\n";
  for (const auto& [file, expect] : {std::pair{missing, "cannot open the file"},
                                     {garbage, "not a mesh Assimp can read"},
                                     {empty, "the mesh has no triangle"}}) {
    try {
      MeshReader().Read({file, 1.0, {0, 0, 0}});
      ADD_FAILURE() << file << " was read";
    } catch (const RenderError& e) {
      EXPECT_NE(std::string(e.what()).find(file + ": " + expect), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove(garbage);
  std::filesystem::remove(empty);
}

// libpng, set up as OpenCV's decoder is, reads every kind of PNG to the same grey
// pixels as cv::imread(IMREAD_GRAYSCALE), and what EncodePng writes OpenCV reads back

TEST(PngFile, ReadsAndWritesTheSamePixelsAsOpenCv) {
  const std::string file = (std::filesystem::temp_directory_path() / "twin-png-test.png").string();
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), word(0, 65535);
  auto random_image = [&](int type) {
    cv::Mat m(37, 53, type);
    for (int r = 0; r < m.rows; ++r) {
      for (int c = 0; c < m.cols * m.channels(); ++c) {
        if (m.depth() == CV_8U)
          m.ptr<uchar>(r)[c] = static_cast<uchar>(byte(rng));
        else
          m.ptr<ushort>(r)[c] = static_cast<ushort>(word(rng));
      }
    }
    return m;
  };
  for (int type : {CV_8UC1, CV_16UC1, CV_8UC3, CV_8UC4, CV_16UC3}) {
    ASSERT_TRUE(cv::imwrite(file, random_image(type)));
    std::string error;
    const cv::Mat ours = ReadPngGray(file, &error);
    const cv::Mat theirs = cv::imread(file, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(ours.empty()) << error;
    ASSERT_EQ(ours.size(), theirs.size());
    EXPECT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0.0) << "type " << type;
  }
  // the shipped lab wall (RGBA)
  const std::string wall = std::string(TWIN_SOURCE_DIR) + "/assets/textures/lab_wall.png";
  std::string error;
  EXPECT_EQ(cv::norm(ReadPngGray(wall, &error), cv::imread(wall, cv::IMREAD_GRAYSCALE), cv::NORM_INF), 0.0);
  for (int type : {CV_8UC1, CV_8UC3, CV_16UC1}) {
    const cv::Mat image = random_image(type);
    const std::vector<unsigned char> png = EncodePng(image);
    const cv::Mat back = cv::imdecode(png, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.type(), image.type());
    EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0) << "type " << type;
  }
  EXPECT_THROW(EncodePng(random_image(CV_16UC3)), std::invalid_argument);
  // not a PNG, and a PNG cut short
  { std::ofstream(file) << "P5 2 2 255\n...."; }
  EXPECT_TRUE(ReadPngGray(file, &error).empty());
  EXPECT_EQ(error, "not a PNG image (no PNG signature)");
  const std::vector<unsigned char> png = EncodePng(random_image(CV_8UC1));
  { std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), 60); }
  error.clear();
  EXPECT_TRUE(ReadPngGray(file, &error).empty());
  EXPECT_NE(error.find("not a PNG image libpng can read ("), std::string::npos) << error;
  // one bound on the sides, read before the pixels are
  for (const auto& [rows, cols, expect] : {std::tuple{2, 8193, "got 8193 × 2"}, {1, 5, "got 5 × 1"}}) {
    const std::vector<unsigned char> bytes = EncodePng(cv::Mat(rows, cols, CV_8UC1, cv::Scalar(9)));
    std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    EXPECT_TRUE(ReadPngGray(file, &error).empty());
    EXPECT_EQ(error, std::string("the image must be 2 to 8192 pixels on a side, ") + expect);
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace twin::vision
