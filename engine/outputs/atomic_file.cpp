#include "engine/outputs/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <utility>

namespace twin::engine {

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)),
      tmp_(path_ + ".tmp" + std::to_string(::getpid())),
      out_(tmp_, std::ios::binary | std::ios::trunc) {
  if (!out_) throw OutputError(path_ + ": cannot write (does the directory exist?)");
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::remove(tmp_.c_str());
}

void AtomicFile::Commit() {
  out_.flush();
  if (!out_) throw OutputError(path_ + ": write failed");
  out_.close();
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw OutputError(path_ + ": cannot rename into place: " + ec.message());
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.Commit();
}

}  // namespace twin::engine
