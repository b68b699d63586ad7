// `twin`: the subcommands of cli.h. Exit codes: 0 done, 2 a user's mistake (bad
// scene, option or path; core::UserError), with no output files written; 1 an
// internal failure; 130 or 143 when stopped by SIGINT or SIGTERM (nothing left behind).
#include <iostream>
#include <opencv2/core/utility.hpp>
#include <utility>
#include <vector>

#include "engine/cli/cli.h"
#include "engine/core/error.h"
#include "engine/core/interrupt.h"
#include "vision/camera/camera_sensor.h"

int main(int argc, char** argv) {
  CLI::App app{"twin: digital twin of a networked visual-servo inverted pendulum"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "twin " TWIN_VERSION);
  const std::vector<twin::cli::Command> commands = {
      twin::cli::AddValidate(app),  twin::cli::AddDesign(app),     twin::cli::AddNetwork(app), twin::cli::AddRun(app),
      twin::cli::AddFrame(app),     twin::cli::AddBench(app),      twin::cli::AddMerge(app),   twin::cli::AddKeys(app),
      twin::cli::AddCalibrate(app), twin::cli::AddVisionCheck(app), twin::cli::AddServe(app),
      twin::cli::AddControl(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  // OpenCV works on the calling thread: twin shares the CPUs out itself (the second
  // renderer, a bench's workers, the writers' threads), and OpenCV's pool woke a worker
  // for each frame that then spun waiting for more (the edges are the same either way)
  cv::setNumThreads(1);
  twin::core::InstallStopHandlers();
  try {
    for (const twin::cli::Command& c : commands)
      if (*c.cmd) c.run();
    // its outputs are written: what the camera holds goes with the process
    twin::vision::CameraSensor::LeaveRigsToProcessEnd();
  } catch (const twin::core::Interrupted& e) {
    std::cerr << "twin: " << e.what() << "\n";
    return 128 + e.signal();
  } catch (const twin::core::UserError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
