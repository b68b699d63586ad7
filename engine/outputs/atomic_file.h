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
  // throws OutputError naming the path and the system's reason of the first write that
  // failed ("No space left on device")
  void Commit();

 private:
  // the file's buffer, which keeps the errno of the first write that failed, on
  // whichever thread wrote
  class Buffer : public std::filebuf {
   public:
    int error() const { return error_; }

   protected:
    int_type overflow(int_type c) override;
    std::streamsize xsputn(const char_type* s, std::streamsize n) override;
    int sync() override;

   private:
    void Keep();
    int error_ = 0;
  };
  std::string path_, tmp_;
  Buffer buffer_;
  std::ostream out_;
  bool committed_ = false;
};

// Throws OutputError naming the path when it cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace twin::engine
