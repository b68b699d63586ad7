#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "engine/cli/cli.h"

namespace twin::cli {

void AddSceneArgs(CLI::App* cmd, SceneArgs* args) {
  cmd->add_option("scene", args->file, "Scene file (YAML)")->required();
  cmd->add_option("--set", args->overrides, "Override a scene value: key.path=value (repeatable)")
      ->type_size(1)
      ->allow_extra_args(false);
}

void ReexecWithHugePages(char** argv) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  (void)argv;  // the sanitizers' allocators take no glibc tunables
#else
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;
  std::string thp;
  std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), thp);
  if (thp.empty() || thp.find("[never]") != std::string::npos) return;
  const std::string value =
      tunables && *tunables ? std::string(tunables) + ":glibc.malloc.hugetlb=1" : "glibc.malloc.hugetlb=1";
  if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  // not run again (no /proc): go on as it is, without the variable
  if (tunables) {
    ::setenv("GLIBC_TUNABLES", tunables, 1);
  } else {
    ::unsetenv("GLIBC_TUNABLES");
  }
#endif
}

bool StderrIsTerminal() { return ::isatty(STDERR_FILENO) != 0; }

void ShowProgress(double fraction) {
  static int last = -1;
  const int percent = static_cast<int>(fraction * 100);
  if (percent == last) return;
  last = percent;
  std::fprintf(stderr, "\r  %3d%%", percent);
  if (percent >= 100) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void RequireCartPendulum(const engine::Scene& scene, const std::string& what) {
  if (!scene.cart_pendulum()) {
    throw engine::SceneError(scene.file + ": plant: " + what + " films the cart-pendulum; this scene has an LTI plant");
  }
}

}  // namespace twin::cli
