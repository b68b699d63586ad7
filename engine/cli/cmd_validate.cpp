// `twin validate SCENE`: the scene checked strictly, the resolved configuration
// printed as JSON (which loads back as the same scene).
#include <iostream>
#include <memory>

#include "engine/cli/cli.h"

namespace twin::cli {

Command AddValidate(CLI::App& app) {
  auto args = std::make_shared<SceneArgs>();
  CLI::App* cmd = app.add_subcommand("validate", "Check a scene and print the resolved configuration");
  AddSceneArgs(cmd, args.get());
  return {cmd, [args] {
            const engine::Scene scene = engine::LoadScene(args->file, args->overrides);
            std::cout << engine::SceneToJson(scene).dump(2) << "\n";
            std::cerr << args->file << ": valid\n";
          }};
}

}  // namespace twin::cli
