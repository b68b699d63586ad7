// `twin keys`: the key reference of every scene section (markdown), generated from
// the sections' field lists; docs/scene-keys.md holds the same reference.
#include <iostream>

#include "engine/cli/cli.h"

namespace twin::cli {

Command AddKeys(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("keys", "Print the reference of every scene key (markdown)");
  return {cmd, [] { std::cout << engine::SceneKeyReference(); }};
}

}  // namespace twin::cli
