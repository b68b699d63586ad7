// The `twin` command line, one file per subcommand (cmd_*.cpp). Each registers its
// options on the app and returns what main() runs when it is chosen. Every
// subcommand but merge takes a scene and `--set key.path=value` overrides.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "engine/scene/scene.h"

namespace twin::cli {

struct SceneArgs {
  std::string file;
  std::vector<std::string> overrides;
};

void AddSceneArgs(CLI::App* cmd, SceneArgs* args);

// progress on a terminal only, so logs and pipes stay clean
bool StderrIsTerminal();
void ShowProgress(double fraction);

// Throws engine::SceneError when the scene's plant is not the cart-pendulum a
// camera or video films; `what` names the command or option.
void RequireCartPendulum(const engine::Scene& scene, const std::string& what);

struct Command {
  CLI::App* cmd = nullptr;
  std::function<void()> run;  // called when `cmd` was chosen
};
Command AddValidate(CLI::App& app);
Command AddDesign(CLI::App& app);
Command AddNetwork(CLI::App& app);
Command AddRun(CLI::App& app);
Command AddFrame(CLI::App& app);
Command AddBench(CLI::App& app);
Command AddMerge(CLI::App& app);
Command AddKeys(CLI::App& app);
Command AddCalibrate(CLI::App& app);
Command AddVisionCheck(CLI::App& app);
Command AddServe(CLI::App& app);
Command AddControl(CLI::App& app);

}  // namespace twin::cli
