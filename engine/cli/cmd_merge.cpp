// `twin merge DIR... --out DIR`: the outputs of `twin bench --shard` combined into
// exactly what one unsharded run writes (bench_output.h).
#include <iostream>
#include <memory>

#include "engine/bench/bench_output.h"
#include "engine/cli/cli.h"

namespace twin::cli {

Command AddMerge(CLI::App& app) {
  struct Args {
    std::vector<std::string> dirs;
    std::string out;
    bool no_plots = false, force = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("merge", "Combine the outputs of `twin bench --shard` into one result");
  cmd->add_option("shards", args->dirs, "Shard output directories")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_flag("--no-plots", args->no_plots, "Skip the PNG plots");
  cmd->add_flag("--force", args->force, "Use a non-empty --out: clear what twin merge writes there first");
  return {cmd, [args] {
            engine::MergeBenchDirectories(args->dirs, args->out, !args->no_plots, args->force);
            std::cout << "wrote " << args->out << "/results.json and report.md from " << args->dirs.size()
                      << " shards\n";
          }};
}

}  // namespace twin::cli
