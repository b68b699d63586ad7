// `twin`: the subcommands of cli.h. Exit codes: 0 done, 2 a user's mistake (bad
// scene, option or path; core::UserError), with no output files written; 1 an
// internal failure; 130 or 143 when stopped by SIGINT or SIGTERM (nothing left behind).
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <utility>
#include <vector>

#include "engine/cli/cli.h"
#include "engine/core/error.h"
#include "engine/core/heap.h"
#include "engine/core/interrupt.h"
#include "vision/camera_sensor.h"

int main(int argc, char** argv) {
  CLI::App app{"twin: digital twin of a networked visual-servo inverted pendulum"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "twin 0.1.0");
  const std::vector<twin::cli::Command> commands = {
      twin::cli::AddValidate(app),  twin::cli::AddDesign(app),     twin::cli::AddNetwork(app), twin::cli::AddRun(app),
      twin::cli::AddFrame(app),     twin::cli::AddBench(app),      twin::cli::AddMerge(app),   twin::cli::AddKeys(app),
      twin::cli::AddCalibrate(app), twin::cli::AddVisionCheck(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  // the commands that film the bench (their buffers are large; validate stays quick).
  // OpenCV works on the calling thread: twin shares the CPUs out itself (the second
  // renderer, a bench's rollouts side by side, the writers' threads), and OpenCV's pool,
  // across which Canny splits its region of interest, woke a worker for each frame that
  // then spun waiting for more (a 30 s vision run takes 0.85 of its CPU time without it,
  // at the same wall time; the edges are the same).
  for (const char* name : {"run", "frame", "bench", "calibrate", "vision-check"})
    if (app.got_subcommand(name)) twin::core::HeapOnHugePages(), cv::setNumThreads(1);
  twin::core::InstallStopHandlers();
  try {
    for (const twin::cli::Command& c : commands)
      if (*c.cmd) c.run();
    // its outputs are written: what the camera holds goes with the process
    twin::vision::CameraSensor::LeaveRigsToProcessEnd();
  } catch (const twin::core::Interrupted& e) {
    std::cerr << "twin: " << e.what() << "\n";
    return 128 + e.signal();
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "error: a bench output file is malformed: " << e.what() << "\n";
    return 2;
  } catch (const twin::core::UserError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
