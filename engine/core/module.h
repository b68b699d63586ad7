// Parts of the twin built as shared objects of their own and opened when a command
// first needs them: the OSMesa renderer (libtwin_gl.so, which brings LLVM), the FFmpeg
// video codec (libtwin_video.so, which brings OpenCV's video and image I/O with some
// 240 libraries) and the mesh reader (libtwin_mesh.so, Assimp). A command that neither
// renders, writes video nor reads a mesh (validate, design, network, a ground-truth
// run) then starts without mapping and relocating them.
//
// A module is looked for in $TWIN_MODULE_DIR when it is set, else in lib/twin beside
// the executable (the build tree: build/twin, build/lib/twin) and in ../lib/twin (an
// installed prefix: PREFIX/bin/twin, PREFIX/lib/twin).
#pragma once

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace twin::core {

// A module that cannot be found or opened: the twin is installed incompletely (an
// internal failure, exit code 1, not the user's input).
class ModuleError : public std::runtime_error {
 public:
  explicit ModuleError(const std::string& what) : std::runtime_error(what) {}
};

// the folders a module is looked for in, first match wins
inline std::vector<std::filesystem::path> ModuleDirs() {
  if (const char* dir = std::getenv("TWIN_MODULE_DIR"); dir && *dir) return {dir};
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const std::filesystem::path bin = exe.parent_path();
  return {bin / "lib" / "twin", bin.parent_path() / "lib" / "twin"};
}

namespace detail {

// the modules opened
struct Modules {
  std::mutex mutex;  // held while a module is opened
  std::map<std::string, void*> opened;
};

inline Modules& AllModules() {
  static Modules modules;
  return modules;
}

// the handle of `file`, opened once; throws ModuleError
inline void* ModuleHandle(const std::string& file) {
  Modules& m = AllModules();
  const std::lock_guard<std::mutex> lock(m.mutex);
  void*& handle = m.opened[file];
  if (handle) return handle;
  std::string searched;
  for (const std::filesystem::path& dir : ModuleDirs()) {
    const std::filesystem::path path = dir / file;
    searched += (searched.empty() ? "" : ", ") + dir.string();
    if (!std::filesystem::exists(path)) continue;
    handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) throw ModuleError(path.string() + ": cannot be loaded: " + dlerror());
    break;
  }
  if (!handle)
    throw ModuleError(file + " is not installed (looked in " + (searched.empty() ? "no folder" : searched) +
                      "; set TWIN_MODULE_DIR to its folder)");
  return handle;
}

}  // namespace detail

// The address of `symbol` in the module `file` (for example "libtwin_gl.so"), which is
// opened once and stays open. Throws ModuleError naming the folders searched, or
// dlerror()'s message when the file is there but does not load.
inline void* ModuleSymbol(const std::string& file, const char* symbol) {
  void* address = dlsym(detail::ModuleHandle(file), symbol);
  if (!address) throw ModuleError(file + ": has no symbol " + symbol);
  return address;
}

// a function of a module, typed
template <class F>
F* ModuleFunction(const std::string& file, const char* symbol) {
  return reinterpret_cast<F*>(ModuleSymbol(file, symbol));
}

}  // namespace twin::core
