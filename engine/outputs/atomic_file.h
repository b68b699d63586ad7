// Output files appear whole or not at all: written to a temporary file in the same
// directory, then renamed over the target.
#pragma once

#include <fstream>
#include <stdexcept>
#include <string>

#include "engine/core/error.h"

namespace twin::engine {

// An output path that cannot be written: a user's mistake (exit code 2).
class OutputError : public core::UserError {
 public:
  explicit OutputError(const std::string& what) : core::UserError(what) {}
};

// A file written as a stream: to `path`.tmpPID until Commit() renames it over `path`;
// removed if destroyed uncommitted (an error or an interrupt on the way).
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws OutputError when it cannot be created
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();
  std::ostream& stream() { return out_; }
  void Commit();  // throws OutputError naming the path

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Throws OutputError naming the path when it cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace twin::engine
