// `twin design SCENE [--json]`: the control design of a scene (design_report.h).
#include <iostream>
#include <memory>

#include "engine/cli/cli.h"
#include "engine/outputs/design_report.h"

namespace twin::cli {

Command AddDesign(CLI::App& app) {
  struct Args : SceneArgs {
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("design", "Compute the controller, the LQR baseline and Theorem 1's bounds");
  AddSceneArgs(cmd, args.get());
  cmd->add_flag("--json", args->json, "Print one JSON object instead of text");
  return {cmd, [args] {
            const engine::Scene scene = engine::LoadScene(args->file, args->overrides);
            const control::Design d = control::DesignController(scene.design);
            std::cout << (args->json ? engine::DesignToJson(scene, d).dump(2) + "\n" : engine::DesignToText(scene, d));
          }};
}

}  // namespace twin::cli
