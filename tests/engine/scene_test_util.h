// Helpers for tests that write scene files and run the `twin` binary.
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace twin::testing {

inline std::string SourcePath(const std::string& relative) { return std::string(TWIN_SOURCE_DIR) + "/" + relative; }

// a fresh directory under the system temp dir, removed by the destructor
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "twin-test-XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::string Write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  std::filesystem::path path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// runs a shell command; stderr joins the output unless `stderr_too` is false
inline CommandResult RunCommand(const std::string& command, bool stderr_too = true) {
  CommandResult r;
  FILE* pipe = popen((command + (stderr_too ? " 2>&1" : " 2>/dev/null")).c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, pipe)) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace twin::testing
