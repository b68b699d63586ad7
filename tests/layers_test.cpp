// Every library's includes point one way: each folder may include its own headers,
// the layers below it, and the outside libraries it is allowed (GL in the renderer's
// module only, OpenCV's video I/O in the video module only, its image codecs nowhere,
// Bullet in the plant only). Fails naming the file and the include line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Layer {
  std::set<std::string> project;   // project folders it may include
  std::set<std::string> external;  // outside include families it may use
};

const std::map<std::string, Layer>& Layers() {
  const std::set<std::string> posix{"unistd.h", "sys", "spawn.h", "signal.h", "fcntl.h", "sched.h", "poll.h"};
  auto with = [](std::set<std::string> a, const std::set<std::string>& b) {
    a.insert(b.begin(), b.end());
    return a;
  };
  static const std::map<std::string, Layer> layers{
      // (dlopen for the modules, module.h; the usable CPUs, cpus.h)
      {"engine/core", {{"engine/core"}, {"dlfcn.h", "sched.h"}}},
      // the physical lab bench as data, below the plant and vision alike
      {"engine/rig", {{"engine/rig", "engine/core"}, {}}},
      // (POSIX sockets for the twin's UDP protocol, udp_socket.h)
      {"network", {{"network", "engine/core"}, with({"netinet", "arpa"}, posix)}},
      {"control", {{"control", "engine/core"}, {"Eigen"}}},
      // (POSIX for the renderer's copy in a process of its own, render_process.h)
      {"vision",
       {{"vision", "engine/rig", "engine/core"},
        with({"Eigen", "opencv2", "GL", "png.h", "assimp", "emmintrin.h", "immintrin.h"}, posix)}},
      {"engine/plant",
       {{"engine/plant", "engine/rig", "engine/core", "control", "network"}, {"Eigen", "bullet"}}},
      {"engine/loop",
       {{"engine/loop", "engine/plant", "engine/rig", "engine/core", "control", "network", "vision"}, {"Eigen", "opencv2"}}},
      {"engine/scene",
       {{"engine/scene", "engine/loop", "engine/plant", "engine/rig", "engine/core", "control", "network", "vision"},
        {"Eigen", "opencv2", "yaml-cpp", "nlohmann"}}},
      {"engine/outputs",
       {{"engine/outputs", "engine/loop", "engine/plant", "engine/scene", "engine/rig", "engine/core", "control",
         "network", "vision"},
        with({"Eigen", "opencv2", "nlohmann", "libavcodec", "libavformat", "libavutil"}, posix)}},
      {"engine/bench",
       {{"engine/bench", "engine/outputs", "engine/loop", "engine/plant", "engine/scene", "engine/rig", "engine/core",
         "control", "network", "vision"},
        with({"Eigen", "opencv2", "nlohmann", "boost", "openssl"}, posix)}},
      // the UDP plant and its peer (`twin serve`, `twin control`), on the loop
      {"engine/serve",
       {{"engine/serve", "engine/loop", "engine/plant", "engine/rig", "engine/core", "control", "network", "vision"},
        with({"Eigen", "nlohmann", "netinet"}, posix)}},
      {"engine/cli",
       {{"engine/cli", "engine/serve", "engine/bench", "engine/outputs", "engine/loop", "engine/plant", "engine/scene", "engine/rig",
         "engine/core", "control", "network", "vision"},
        with({"Eigen", "opencv2", "nlohmann", "CLI"}, posix)}},
      // the Python module, beside the command line on top
      {"engine/python",
       {{"engine/python", "engine/bench", "engine/outputs", "engine/loop", "engine/plant", "engine/scene",
         "engine/rig", "engine/core", "control", "network", "vision"},
        with({"Eigen", "opencv2", "nlohmann", "pybind11"}, posix)}},
  };
  return layers;
}

// the project folder of a quoted include: "engine/scene/scene.h" -> "engine/scene"
std::string ProjectFolder(const std::string& path) {
  const size_t slash = path.find('/');
  if (slash == std::string::npos) return "";
  const std::string top = path.substr(0, slash);
  if (top != "engine") return top;
  const size_t second = path.find('/', slash + 1);
  return second == std::string::npos ? "engine" : path.substr(0, second);
}

// the family of an angle-bracket include; "" for the C++ standard library
std::string ExternalFamily(const std::string& path) {
  const bool bullet = path.rfind("bt", 0) == 0 || path.rfind("BulletDynamics/", 0) == 0 ||
                      path.rfind("BulletCollision/", 0) == 0 || path.rfind("LinearMath/", 0) == 0;
  if (bullet) return "bullet";
  if (path.rfind("unsupported/Eigen", 0) == 0) return "Eigen";
  const size_t slash = path.find('/');
  if (slash != std::string::npos) return path.substr(0, slash);
  if (path.size() > 2 && path.substr(path.size() - 2) == ".h") return path;  // a C or POSIX header
  return "";
}

TEST(Layers, EveryIncludePointsDownward) {
  const fs::path root = TWIN_SOURCE_DIR;
  int files = 0;
  for (const auto& [folder, layer] : Layers()) {
    for (const auto& entry : fs::recursive_directory_iterator(root / folder)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".h" && ext != ".cpp") continue;
      const std::string rel = fs::relative(entry.path(), root).string();
      // a subfolder with a layer of its own is checked as that layer
      if (ProjectFolder(rel) != folder && Layers().count(ProjectFolder(rel))) continue;
      ++files;
      std::ifstream in(entry.path());
      std::string line;
      while (std::getline(in, line)) {
        if (line.rfind("#include", 0) != 0) continue;
        const size_t q = line.find('"'), a = line.find('<');
        if (q != std::string::npos) {
          const std::string path = line.substr(q + 1, line.find('"', q + 1) - q - 1);
          EXPECT_TRUE(layer.project.count(ProjectFolder(path))) << rel << ": " << line;
        } else if (a != std::string::npos) {
          const std::string family = ExternalFamily(line.substr(a + 1, line.find('>') - a - 1));
          if (family.empty()) continue;
          EXPECT_TRUE(layer.external.count(family) || layer.external.count(family.substr(0, family.find('/'))))
              << rel << ": " << line;
          if (family == "GL") {
            EXPECT_TRUE(rel == "vision/render/renderer_gl.cpp" || rel == "vision/render/gl_bodies.cpp")
                << "only the renderer's module includes GL: " << line;
          }
          // the modules a command opens only when it renders or writes video (engine/core/module.h)
          if (line.find("opencv2/videoio") != std::string::npos || family.rfind("libav", 0) == 0) {
            EXPECT_EQ(rel, "engine/outputs/video_ffmpeg.cpp")
                << "only the video module includes videoio or FFmpeg: " << line;
          }
          EXPECT_EQ(line.find("opencv2/imgcodecs"), std::string::npos) << rel << ": PNG files go through libpng";
          if (family == "assimp") {
            EXPECT_EQ(rel, "vision/render/mesh_assimp.cpp") << "only the mesh module includes Assimp: " << line;
          }
          if (family == "bullet") {
            EXPECT_EQ(rel, "engine/plant/bullet_plant.cpp") << "only the Bullet plant includes Bullet: " << line;
          }
        }
      }
    }
  }
  EXPECT_GT(files, 60);
}

// vision's folders by job: each includes only its own and those below it
const std::map<std::string, std::set<std::string>>& VisionFolders() {
  static const std::map<std::string, std::set<std::string>> folders{
      {"pixels", {"pixels"}},
      {"optics", {"optics", "pixels"}},
      {"render", {"render", "optics", "pixels"}},
      {"camera", {"camera", "render", "optics", "pixels"}},
      {"estimate", {"estimate", "optics", "pixels"}},
      {"calibrate", {"calibrate", "camera", "render", "optics", "pixels"}},
  };
  return folders;
}

// "vision/render/renderer.h" -> "render"; "" outside vision's folders
std::string VisionFolder(const std::string& path) {
  if (path.rfind("vision/", 0) != 0) return "";
  const size_t slash = path.find('/', 7);
  return slash == std::string::npos ? "" : path.substr(7, slash - 7);
}

TEST(Layers, VisionsFoldersIncludeOnlyDownward) {
  const fs::path root = TWIN_SOURCE_DIR;
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root / "vision")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".h" && ext != ".cpp") continue;
    const std::string rel = fs::relative(entry.path(), root).string();
    const std::string folder = VisionFolder(rel);
    ASSERT_TRUE(VisionFolders().count(folder)) << rel << " is in no folder of vision's";
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("#include \"vision/", 0) != 0) continue;
      const std::string path = line.substr(10, line.find('"', 10) - 10);
      EXPECT_TRUE(VisionFolders().at(folder).count(VisionFolder(path))) << rel << ": " << line;
    }
  }
  EXPECT_GT(files, 25);
}

// the checker itself: a wrong direction is caught
TEST(Layers, ClassifiesIncludes) {
  EXPECT_EQ(ProjectFolder("engine/scene/scene.h"), "engine/scene");
  EXPECT_EQ(ProjectFolder("control/design.h"), "control");
  EXPECT_FALSE(Layers().at("engine/loop").project.count(ProjectFolder("engine/scene/scene.h")));
  EXPECT_FALSE(Layers().at("engine/plant").project.count(ProjectFolder("engine/loop/closed_loop.h")));
  EXPECT_FALSE(Layers().at("network").project.count(ProjectFolder("control/types.h")));
  // the plant sees the rig's data, never the camera or the estimator
  EXPECT_FALSE(Layers().at("engine/plant").project.count(ProjectFolder("vision/camera/camera_sensor.h")));
  EXPECT_TRUE(Layers().at("engine/plant").project.count(ProjectFolder("engine/rig/pose.h")));
  EXPECT_FALSE(Layers().at("engine/rig").project.count(ProjectFolder("vision/render/renderer.h")));
  EXPECT_EQ(ExternalFamily("vector"), "");
  EXPECT_EQ(ExternalFamily("btBulletDynamicsCommon.h"), "bullet");
  EXPECT_EQ(ExternalFamily("opencv2/core.hpp"), "opencv2");
  EXPECT_EQ(ExternalFamily("sys/utsname.h"), "sys");
  EXPECT_EQ(VisionFolder("vision/render/renderer.h"), "render");
  EXPECT_FALSE(VisionFolders().at("render").count(VisionFolder("vision/camera/camera_sensor.h")));
  EXPECT_FALSE(VisionFolders().at("estimate").count(VisionFolder("vision/render/renderer.h")));
}

}  // namespace
