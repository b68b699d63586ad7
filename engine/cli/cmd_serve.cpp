// `twin serve SCENE --listen HOST:PORT [--out DIR ...]`: the twin as the plant behind a
// UDP socket, its controller a peer process (engine/serve/serve_session.h); and
// `twin control SCENE --connect HOST:PORT`: a built-in controller as that peer
// (engine/serve/control_peer.h). The protocol: network/wire.h and docs/udp.md.

#include <algorithm>
#include <iostream>
#include <memory>

#include "control/controller.h"
#include "engine/cli/cli.h"
#include "engine/cli/run_outputs.h"
#include "engine/core/error.h"
#include "engine/core/interrupt.h"
#include "engine/serve/control_peer.h"
#include "engine/serve/serve_session.h"

namespace twin::cli {
namespace {

// a bad address is the user's mistake (exit 2)
network::Endpoint Address(const std::string& option, const std::string& text) {
  try {
    return network::ParseEndpoint(text);
  } catch (const network::UdpError& e) {
    throw core::UserError(option + ": " + e.what());
  }
}

// real time on one host: the measurements' real path from the twin to here
void PrintPath(std::vector<double> path_s) {
  if (path_s.empty()) return;
  std::sort(path_s.begin(), path_s.end());
  auto at = [&path_s](double q) { return 1e6 * path_s[static_cast<size_t>(q * static_cast<double>(path_s.size() - 1))]; };
  std::cout << "twin control: the measurements' path from the twin, µs: median " << at(0.5) << ", p99 " << at(0.99)
            << ", max " << at(1.0) << " (" << path_s.size() << " measurements)\n";
}

void Serve(const engine::Scene& scene, const RunOutputArgs& args, engine::ServeOptions options) {
  std::unique_ptr<engine::ServeSession> session;
  try {
    session = std::make_unique<engine::ServeSession>(scene, options);
  } catch (const network::UdpError& e) {
    throw core::UserError(std::string("--listen: ") + e.what());
  }
  const bool realtime = options.pace == network::wire::Pace::kRealtime;
  std::cout << "twin serve: listening on " << session->local().ToString() << " (" << (realtime ? "real time" : "lockstep")
            << "); waiting for a controller (twin control, or docs/udp.md)" << std::endl;
  session->AwaitPeer(&core::StopFlag());
  std::cout << "twin serve: controller " << session->peer().ToString() << " connected" << std::endl;
  RunHooks hooks;
  hooks.connect = [&session](engine::RunOptions& o) {
    o.controller = "peer";
    session->Connect(o);
  };
  hooks.finish = [&session](const engine::RunResult&, nlohmann::json& summary) { summary["serve"] = session->Summary(); };
  try {
    RunAndWrite(scene, args, hooks);
  } catch (...) {
    session->Bye(engine::RunStatus::kInterrupted);
    throw;
  }
  session->Bye(engine::RunStatus::kOk);
  const nlohmann::json s = session->Summary();
  std::cout << "twin serve: " << s["commands"] << " commands from " << s["peer"].get<std::string>() << ", "
            << s["dropped"]["total"] << " datagrams dropped";
  if (realtime && !s["lateness_s"].is_null()) {
    std::cout << "; lateness p50 " << s["lateness_s"]["median"].get<double>() * 1e6 << " µs, p99 "
              << s["lateness_s"]["p99"].get<double>() * 1e6 << " µs, max " << s["lateness_s"]["max"].get<double>() * 1e6
              << " µs, " << s["overruns"] << " overruns in " << s["overrun_bursts"] << " bursts";
    if (s.contains("scheduler") && s["scheduler"].contains("refused"))
      std::cout << " (warning: " << s["scheduler"]["refused"].get<std::string>() << ")";
  }
  if (!s["lost"].is_null()) {
    std::cout << "; the controller " << s["lost"].get<std::string>() << ", last heard at k = " << s["last_command_k"];
  }
  std::cout << "\n";
}

}  // namespace

Command AddServe(CLI::App& app) {
  struct Args : RunOutputArgs {
    std::string listen = "127.0.0.1:5555";
    std::string pace = "lockstep";
    engine::ServeOptions serve;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "serve", "Serve the twin as a plant over UDP to a controller in another process (docs/udp.md)");
  AddRunOutputArgs(cmd, args.get());
  cmd->add_option("--listen", args->listen, "Address and port to listen on (port 0: any free one, printed)")
      ->capture_default_str();
  cmd->add_option("--pace", args->pace,
                  "lockstep: the twin waits for each command (deterministic); realtime: wall-clock pace, commands "
                  "applied when they come")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  cmd->add_option("--overrun-s", args->serve.overrun_s, "Real time: an event later than this counts as an overrun")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--spin-s", args->serve.spin_s,
                  "Real time: the last stretch before each event, polled without sleeping (0: sleep to the instant)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--rt-priority", args->serve.rt_priority,
                  "Real time: the pacing thread's SCHED_FIFO priority, so that it preempts the camera and the peer "
                  "when its wait ends (0: the default scheduler)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  cmd->add_flag("--allow-remote", args->serve.allow_remote, "Allow --listen on an address other than loopback");
  cmd->add_option("--connect-timeout-s", args->serve.connect_timeout_s, "How long to wait for the controller's hello")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--timeout-s", args->serve.silence_timeout_s,
                  "A controller silent this long ends the run with status controller_lost")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return {cmd, [args] {
            const engine::Scene scene = engine::LoadScene(args->file, args->overrides);
            args->serve.listen = Address("--listen", args->listen);
            args->serve.pace = args->pace == "realtime" ? network::wire::Pace::kRealtime : network::wire::Pace::kLockstep;
            // in real time one renderer: the peer needs a CPU, and a second renderer's
            // hand-off adds to the events' lateness
            if (args->pace == "realtime" && args->flags.render_threads == "auto") args->flags.render_threads = "1";
            Serve(scene, *args, args->serve);
          }};
}

Command AddControl(CLI::App& app) {
  struct Args : SceneArgs {
    std::string connect = "127.0.0.1:5555";
    std::string controller;
    double timeout_s = 10;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("control", "Run a built-in controller as the peer of a twin serve");
  AddSceneArgs(cmd, args.get());
  cmd->add_option("--connect", args->connect, "The serving twin's address and port")->capture_default_str();
  std::vector<std::string> names;
  for (const control::ControllerInfo& c : control::Controllers()) names.emplace_back(c.name);
  cmd->add_option("--controller", args->controller, "Controller (default: the scene's): " + control::ControllerNames())
      ->check(CLI::IsMember(names));
  cmd->add_option("--timeout-s", args->timeout_s, "Give up when the twin is silent this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return {cmd, [args] {
            const engine::Scene scene = engine::LoadScene(args->file, args->overrides);
            engine::PeerOptions o;
            o.twin = Address("--connect", args->connect);
            o.controller = args->controller.empty() ? scene.simulation.controller : args->controller;
            o.timeout_s = args->timeout_s;
            try {
              const engine::PeerResult r = engine::RunControlPeer(scene, o, &core::StopFlag());
              std::cout << "twin control: " << r.commands << " commands (" << o.controller << "), "
                        << r.measurements << " measurements";
              if (r.too_old_measurements > 0) std::cout << " (" << r.too_old_measurements << " too old to use)";
              std::cout << "; the twin's run ended at k = " << r.last_k << " ("
                        << engine::ToString(static_cast<engine::RunStatus>(r.status)) << ")\n";
              PrintPath(r.measurement_path_s);
            } catch (const engine::PeerError& e) {
              throw std::runtime_error(std::string("twin control: ") + e.what());
            }
          }};
}

}  // namespace twin::cli
