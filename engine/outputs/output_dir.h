// The output folder of a command. Nothing is created before the scene and options
// are accepted; then a missing folder is created, and an existing one that holds
// anything needs `force`, which removes what this command writes there (its files,
// and partial files left by a killed run) before it starts. Files are written under
// temporary names and renamed (atomic_file.h). Abandon() removes what the command
// wrote and the folder if it made it: what an interrupted command leaves behind.
#pragma once

#include <string>
#include <vector>

namespace twin::engine {

class OutputDir {
 public:
  // `owned`: the names (files or folders) the command writes in `dir`.
  // Throws OutputError for a non-empty folder without `force`, or one it cannot make.
  OutputDir(std::string dir, std::vector<std::string> owned, bool force);
  const std::string& path() const { return dir_; }
  void Abandon() const;

 private:
  std::string dir_;
  std::vector<std::string> owned_;
  bool created_ = false;
};

}  // namespace twin::engine
