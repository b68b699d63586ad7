#include "engine/outputs/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <utility>

namespace twin::engine {

void AtomicFile::Buffer::Keep() {
  if (error_ == 0) error_ = errno != 0 ? errno : EIO;
}

AtomicFile::Buffer::int_type AtomicFile::Buffer::overflow(int_type c) {
  errno = 0;
  const int_type r = std::filebuf::overflow(c);
  if (traits_type::eq_int_type(r, traits_type::eof())) Keep();
  return r;
}

std::streamsize AtomicFile::Buffer::xsputn(const char_type* s, std::streamsize n) {
  errno = 0;
  const std::streamsize r = std::filebuf::xsputn(s, n);
  if (r < n) Keep();
  return r;
}

int AtomicFile::Buffer::sync() {
  errno = 0;
  const int r = std::filebuf::sync();
  if (r != 0) Keep();
  return r;
}

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), tmp_(path_ + ".tmp" + std::to_string(::getpid())), out_(&buffer_) {
  errno = 0;
  if (!buffer_.open(tmp_, std::ios::out | std::ios::binary | std::ios::trunc)) {
    const int e = errno;
    throw OutputError(path_ + ": cannot be written" + (e ? std::string(": ") + std::strerror(e) : std::string()) +
                      " (does the directory exist?)");
  }
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  buffer_.close();
  std::remove(tmp_.c_str());
}

void AtomicFile::Commit() {
  out_.flush();
  errno = 0;
  if (!buffer_.close()) out_.setstate(std::ios::failbit);
  if (!out_ || buffer_.error()) {
    const int e = buffer_.error() ? buffer_.error() : (errno ? errno : EIO);
    throw OutputError(path_ + ": write failed: " + std::strerror(e));
  }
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
