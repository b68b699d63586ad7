// The one kind of error a user can act on: a bad scene, option, file or parameter.
// Every layer's own error (scene, network, design, output) derives from it, and the
// command line maps it to exit code 2; anything else is an internal failure (exit 1).
#pragma once

#include <stdexcept>
#include <string>

namespace twin::core {

class UserError : public std::runtime_error {
 public:
  explicit UserError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace twin::core
