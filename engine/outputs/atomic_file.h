// Output files appear whole or not at all: written to a temporary file in the same
// directory, then renamed over the target.
#pragma once

#include <stdexcept>
#include <string>

#include "engine/core/error.h"

namespace twin::engine {

// An output path that cannot be written: a user's mistake (exit code 2).
class OutputError : public core::UserError {
 public:
  explicit OutputError(const std::string& what) : core::UserError(what) {}
};

// Throws OutputError naming the path when it cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace twin::engine
