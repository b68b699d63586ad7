// A copy of a Renderer in a process of its own, for a share of each frame's drawing.
// llvmpipe rasterizes one scene at a time in a process (under its screen's lock, and
// OSMesa makes one screen a process), so a second renderer on a thread of the same
// process mostly waits for the first; a copy made by fork() has a screen of its own and
// draws alongside. The copy is the renderer as it stands at the fork (its GL context,
// compiled shaders and static layers), and what a renderer draws depends on its inputs
// alone (renderer.h), so the copy's boxes are the caller's bits.
//
// The copy reads its jobs from memory shared with the caller and composes each job's
// box (Renderer::ComposeMoving) into that memory, one slot a job; requests queue and the
// copy serves them in order. Each side waits for the other by sleeping on a Unix
// socket that carries only wake-ups: the sleeper sets its flag before it looks again,
// and the other side, once it has written, takes the flag with an exchange and sends a
// byte only when the flag was set. The copy ends when the caller's end of the socket
// closes, or when the thread that made it ends (PR_SET_PDEATHSIG); the caller learns
// that the copy ended when its sleep reads the socket's end.
//
// Fork copies only the calling thread: no other thread may be drawing with OSMesa at
// the time, and llvmpipe must rasterize in the calling thread (LP_NUM_THREADS = 0, as
// renderer_gl.cpp sets unless the user did), since its own threads would not be copied.
// The copy shares the caller's memory until either writes it.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/rig/pose.h"
#include "vision/render/renderer.h"

namespace twin::vision {

struct RenderChannel;  // the memory shared with the copy (render_process.cpp)

class RenderProcess {
 public:
  struct Job {
    rig::Pose pose;
    double jitter_u_px = 0, jitter_v_px = 0;
    Renderer::PixelBox box;
  };
  static constexpr size_t kMaxJobs = 64;  // two exposures of CameraConfig's 32 sub-frames
  using Ticket = std::uint32_t;           // a request's, for Wait

  // Forks a copy of `renderer`, for up to `max_jobs` boxes at once, each as large as the
  // renderer's view at most. Throws RenderError when it cannot (LP_NUM_THREADS set to
  // other than 0, more than kMaxJobs, or the system refuses the socket, memory or fork).
  RenderProcess(Renderer& renderer, size_t max_jobs);
  // why no copy can be made in this process, or "" when one can: LP_NUM_THREADS set to
  // other than 0 (checked before anything is drawn, so that a run fails at its start)
  static std::string Obstacle();
  ~RenderProcess();  // ends the copy and waits for it
  RenderProcess(const RenderProcess&) = delete;
  RenderProcess& operator=(const RenderProcess&) = delete;

  // the copy composes job j's box into Output(first_slot + j), rows box width apart,
  // after the jobs started before (whose slots these must not be, until waited for);
  // throws RenderError when the copy is known to have ended
  Ticket Start(const std::vector<Job>& jobs, size_t first_slot = 0);
  // until the copy has composed every job started; throws RenderError with what the
  // copy threw, or when it ended
  void Wait();
  // the same for the jobs of the request `ticket` and those started before it (the
  // later ones go on)
  void Wait(Ticket ticket);
  const float* Output(size_t j) const { return shared_ + j * slot_floats_; }
  pid_t pid() const { return pid_; }

 private:
  // until the copy has answered the first `count` requests, their replies read
  void Collect(std::uint32_t count);

  size_t max_jobs_, slot_floats_;
  RenderChannel* channel_ = nullptr;  // at the start of the shared memory, the slots after it
  float* shared_ = nullptr;
  size_t shared_bytes_ = 0;
  int socket_ = -1;  // the caller's end
  pid_t pid_ = -1;
  std::uint32_t posted_ = 0, read_ = 0;  // requests written, replies read
  std::string failure_;                  // the first failed reply's message since the last Wait
  bool ended_ = false;
};

}  // namespace twin::vision
