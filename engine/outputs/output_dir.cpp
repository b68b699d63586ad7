#include "engine/outputs/output_dir.h"

#include <algorithm>
#include <filesystem>

#include "engine/outputs/atomic_file.h"

namespace twin::engine {
namespace fs = std::filesystem;

namespace {

// a temporary or partial file of ours: NAME.tmpPID (atomic_file.cpp), NAME.partial.EXT (videos)
bool Leftover(const std::string& name) {
  return name.find(".partial.") != std::string::npos || name.find(".tmp") != std::string::npos ||
         name.rfind(".part_", 0) == 0;
}

}  // namespace

OutputDir::OutputDir(std::string dir, std::vector<std::string> owned, bool force)
    : dir_(std::move(dir)), owned_(std::move(owned)) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec)) throw OutputError(dir_ + ": exists and is not a folder");
  if (fs::is_directory(dir_, ec)) {
    if (fs::is_empty(dir_, ec)) return;
    if (!force) {
      throw OutputError(dir_ + ": the output folder is not empty; --force clears what this command writes there first");
    }
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (std::find(owned_.begin(), owned_.end(), name) != owned_.end() || Leftover(name)) fs::remove_all(entry.path(), ec);
    }
    return;
  }
  fs::create_directories(dir_, ec);
  if (ec) throw OutputError(dir_ + ": cannot create the output folder: " + ec.message());
  created_ = true;
}

void OutputDir::Abandon() const {
  std::error_code ec;
  if (!fs::is_directory(dir_, ec)) return;
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    if (std::find(owned_.begin(), owned_.end(), name) != owned_.end() || Leftover(name)) fs::remove_all(entry.path(), ec);
  }
  if (created_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);
}

}  // namespace twin::engine
