// `twin network SCENE --samples K [--out trace.csv] [--json]`: both channels
// exercised for K packets (network_report.h).
#include <iostream>
#include <memory>
#include <optional>

#include "engine/cli/cli.h"
#include "engine/outputs/atomic_file.h"
#include "engine/outputs/network_report.h"

namespace twin::cli {

Command AddNetwork(CLI::App& app) {
  struct Args : SceneArgs {
    long long samples = 1000;
    std::string out;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("network", "Exercise both network channels and summarize their delays");
  AddSceneArgs(cmd, args.get());
  cmd->add_option("--samples", args->samples, "Packets per channel, sent at s_k = kΔ")
      ->check(CLI::Range(1LL, 100000000LL))
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Write the realized trace (CSV, replayable)");
  cmd->add_flag("--json", args->json, "Print one JSON object instead of a table");
  return {cmd, [args] {
            const engine::Scene scene = engine::LoadScene(args->file, args->overrides, args->samples);
            std::optional<engine::AtomicFile> trace;
            if (!args->out.empty()) trace.emplace(args->out);
            const engine::NetworkReport r =
                engine::ExerciseNetwork(scene, args->samples, trace ? &trace->stream() : nullptr);
            if (trace) trace->Commit();
            std::cout << (args->json ? engine::NetworkReportToJson(r).dump(2) + "\n" : engine::NetworkReportToText(r));
          }};
}

}  // namespace twin::cli
