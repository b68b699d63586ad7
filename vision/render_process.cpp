#include "vision/render_process.h"

#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

namespace twin::vision {
namespace {

struct Request {
  std::uint32_t count = 0, first_slot = 0;
  RenderProcess::Job jobs[RenderProcess::kMaxJobs];
};
struct Reply {
  std::uint8_t failed = 0;
  char message[255] = {};
};
static_assert(std::is_trivially_copyable_v<Request> && std::is_trivially_copyable_v<Reply>);

bool SendAll(int fd, const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);  // a copy that ended is an error, not SIGPIPE
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k, n -= static_cast<size_t>(k);
  }
  return true;
}

bool ReceiveAll(int fd, void* data, size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t k = ::recv(fd, p, n, 0);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k, n -= static_cast<size_t>(k);
  }
  return true;
}

// the callers' ends of the live copies' sockets: a copy made later closes them, or the
// earlier copies would never read their ends close
std::mutex open_ends_mutex;
std::vector<int> open_ends;

std::string SystemError(const char* what) {
  return std::string("render process: ") + what + ": " + std::strerror(errno);
}

// the copy: serves jobs until the caller's end closes; never returns
[[noreturn]] void Serve(Renderer& renderer, int fd, float* shared, size_t slot_floats, pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) std::_Exit(0);  // the caller ended before the line above
  for (;;) {
    Request request;
    if (!ReceiveAll(fd, &request, sizeof request)) std::_Exit(0);
    Reply reply;
    try {
      for (std::uint32_t j = 0; j < request.count; ++j) {
        const RenderProcess::Job& job = request.jobs[j];
        renderer.ComposeMoving(job.pose, job.jitter_u_px, job.jitter_v_px, job.box,
                               shared + (request.first_slot + j) * slot_floats,
                               static_cast<size_t>(job.box.col1 - job.box.col0 + 1));
      }
    } catch (const std::exception& e) {
      reply.failed = 1;
      std::strncpy(reply.message, e.what(), sizeof reply.message - 1);
    } catch (...) {
      reply.failed = 1;
      std::strncpy(reply.message, "an unknown error", sizeof reply.message - 1);
    }
    if (!SendAll(fd, &reply, sizeof reply)) std::_Exit(0);
  }
}

}  // namespace

std::string RenderProcess::Obstacle() {
  const char* lp = std::getenv("LP_NUM_THREADS");
  if (!lp || std::string(lp) == "0") return "";
  return std::string(
             "a second renderer runs in a process of its own, which needs llvmpipe to rasterize in the "
             "calling thread: LP_NUM_THREADS is ") +
         lp + ", not 0";
}

RenderProcess::RenderProcess(Renderer& renderer, size_t max_jobs)
    : max_jobs_(max_jobs),
      slot_floats_(static_cast<size_t>(renderer.view().width_px) * static_cast<size_t>(renderer.view().height_px)) {
  if (max_jobs_ < 1 || max_jobs_ > kMaxJobs)
    throw RenderError("render process: 1 to " + std::to_string(kMaxJobs) + " jobs at once");
  if (const std::string why = Obstacle(); !why.empty()) throw RenderError(why);
  shared_bytes_ = max_jobs_ * slot_floats_ * sizeof(float);
  void* shared = ::mmap(nullptr, shared_bytes_, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) throw RenderError(SystemError("mmap"));
  shared_ = static_cast<float*>(shared);
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
    const std::string error = SystemError("socketpair");
    ::munmap(shared_, shared_bytes_);
    throw RenderError(error);
  }
  const pid_t parent = ::getpid();
  std::vector<int> others;
  {
    std::lock_guard<std::mutex> lock(open_ends_mutex);
    others = open_ends;
  }
  pid_ = ::fork();
  if (pid_ < 0) {
    const std::string error = SystemError("fork");
    ::close(fds[0]), ::close(fds[1]);
    ::munmap(shared_, shared_bytes_);
    throw RenderError(error);
  }
  if (pid_ == 0) {
    ::close(fds[0]);
    for (int fd : others) ::close(fd);
    Serve(renderer, fds[1], shared_, slot_floats_, parent);
  }
  ::close(fds[1]);
  socket_ = fds[0];
  std::lock_guard<std::mutex> lock(open_ends_mutex);
  open_ends.push_back(socket_);
}

RenderProcess::~RenderProcess() {
  {
    std::lock_guard<std::mutex> lock(open_ends_mutex);
    open_ends.erase(std::find(open_ends.begin(), open_ends.end(), socket_));
  }
  ::close(socket_);
  ::kill(pid_, SIGKILL);  // the copy holds nothing to save
  while (::waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
  }
  ::munmap(shared_, shared_bytes_);
}

void RenderProcess::Start(const std::vector<Job>& jobs, size_t first_slot) {
  if (first_slot + jobs.size() > max_jobs_)
    throw RenderError("render process: jobs for slots " + std::to_string(first_slot) + " to " +
                      std::to_string(first_slot + jobs.size()) + ", made for " + std::to_string(max_jobs_));
  for (const Job& job : jobs) {
    if (static_cast<size_t>(job.box.col1 - job.box.col0 + 1) * static_cast<size_t>(job.box.row1 - job.box.row0 + 1) >
        slot_floats_)
      throw RenderError("render process: a box larger than the view");
  }
  Request request;
  request.count = static_cast<std::uint32_t>(jobs.size());
  request.first_slot = static_cast<std::uint32_t>(first_slot);
  std::copy(jobs.begin(), jobs.end(), request.jobs);
  if (!SendAll(socket_, &request, sizeof request))
    throw RenderError("the render process (pid " + std::to_string(pid_) + ") has ended");
  ++requests_;
}

void RenderProcess::Wait() {
  std::string failure;
  for (; requests_ > 0; --requests_) {
    Reply reply;
    if (!ReceiveAll(socket_, &reply, sizeof reply)) {
      requests_ = 0;
      throw RenderError("the render process (pid " + std::to_string(pid_) + ") ended before its frame was drawn");
    }
    if (reply.failed && failure.empty()) failure = reply.message;
  }
  if (!failure.empty()) throw RenderError("the render process: " + failure);
}

}  // namespace twin::vision
