// `twin validate SCENE`: the scene checked strictly, the resolved configuration
// printed as JSON (which loads back as the same scene), and the warnings its runs
// would give (delays beyond the paper's bounds, a bench out of view).
#include <iostream>
#include <memory>

#include "engine/cli/cli.h"
#include "engine/loop/run_warnings.h"

namespace twin::cli {

Command AddValidate(CLI::App& app) {
  auto args = std::make_shared<SceneArgs>();
  CLI::App* cmd = app.add_subcommand("validate", "Check a scene and print the resolved configuration");
  AddSceneArgs(cmd, args.get());
  return {cmd, [args] {
            const engine::Scene scene = engine::LoadScene(args->file, args->overrides);
            std::cout << engine::SceneToJson(scene).dump(2) << "\n";
            for (const std::string& w : engine::RunWarnings(scene)) std::cerr << "warning: " << w << "\n";
            std::cerr << args->file << ": valid\n";
          }};
}

}  // namespace twin::cli
