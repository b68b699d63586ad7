#include "vision/render/render_process.h"

#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>


#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <new>
#include <string>
#include <type_traits>
#include <vector>


namespace twin::vision {

// the shared memory's head: a ring of requests and their replies, the counts each side
// has written (only the caller writes `posted`, only the copy `served`), and each side's
// flag that it sleeps on the socket
struct RenderChannel {
  static constexpr std::uint32_t kRing = 4;  // requests in flight; a frame starts two
  struct Request {
    std::uint32_t count = 0, first_slot = 0;
    RenderProcess::Job jobs[RenderProcess::kMaxJobs];
  };
  struct Reply {
    std::uint8_t failed = 0;
    char message[255] = {};
  };
  std::atomic<std::uint32_t> posted{0}, served{0};
  std::atomic<std::uint32_t> copy_asleep{0}, caller_asleep{0};
  Request requests[kRing];
  Reply replies[kRing];
};

namespace {

static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "atomics shared between processes");
static_assert(std::is_trivially_copyable_v<RenderChannel::Request> &&
              std::is_trivially_copyable_v<RenderChannel::Reply>);

// one wake-up byte; false when the other end has closed
bool SendByte(int fd) {
  const char byte = 1;
  for (;;) {
    const ssize_t k = ::send(fd, &byte, 1, MSG_NOSIGNAL);  // an end that closed is an error, not SIGPIPE
    if (k == 1) return true;
    if (k < 0 && errno == EINTR) continue;
    return false;
  }
}
bool ReceiveByte(int fd) {
  char byte;
  for (;;) {
    const ssize_t k = ::recv(fd, &byte, 1, 0);
    if (k == 1) return true;
    if (k < 0 && errno == EINTR) continue;
    return false;
  }
}

// until `ready()` (which the other side makes true, then takes `asleep` with an
// exchange and, when it was set, sends a byte): sleeps on the socket. False when the
// socket's other end closed first
template <class Ready>
bool Await(std::atomic<std::uint32_t>& asleep, int fd, Ready ready) {
  if (ready()) return true;
  for (;;) {
    asleep.store(1);
    if (ready()) {
      // the flag taken back, or taken by the other side, whose byte is then on its way
      return asleep.exchange(0) == 1 || ReceiveByte(fd);
    }
    if (!ReceiveByte(fd)) return false;  // the other side took the flag
    if (ready()) return true;
  }
}

// count ≥ target, for counts that wrap past 2³² (the two within 2³¹ of each other)
bool Reached(std::uint32_t count, std::uint32_t target) { return count - target < 0x80000000u; }

// after making the other side's `ready()` true
bool Wake(std::atomic<std::uint32_t>& asleep, int fd) { return asleep.exchange(0) == 0 || SendByte(fd); }

// the callers' ends of the live copies' sockets: a copy made later closes them, or the
// earlier copies would never read their ends close
std::mutex open_ends_mutex;
std::vector<int> open_ends;

std::string SystemError(const char* what) {
  return std::string("render process: ") + what + ": " + std::strerror(errno);
}

// the copy: serves requests until the caller's end closes; never returns
[[noreturn]] void Serve(Renderer& renderer, int fd, RenderChannel& channel, float* shared, size_t slot_floats,
                        pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) std::_Exit(0);  // the caller ended before the line above
  for (std::uint32_t next = 0;; ++next) {
    if (!Await(channel.copy_asleep, fd, [&] { return channel.posted.load() != next; })) std::_Exit(0);
    const RenderChannel::Request& request = channel.requests[next % RenderChannel::kRing];
    RenderChannel::Reply& reply = channel.replies[next % RenderChannel::kRing];
    reply = RenderChannel::Reply{};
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
    channel.served.store(next + 1);
    if (!Wake(channel.caller_asleep, fd)) std::_Exit(0);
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
  constexpr size_t kHead = (sizeof(RenderChannel) + 63) / 64 * 64;
  shared_bytes_ = kHead + max_jobs_ * slot_floats_ * sizeof(float);
  void* shared = ::mmap(nullptr, shared_bytes_, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) throw RenderError(SystemError("mmap"));
  channel_ = new (shared) RenderChannel;
  shared_ = reinterpret_cast<float*>(static_cast<char*>(shared) + kHead);
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
    const std::string error = SystemError("socketpair");
    ::munmap(channel_, shared_bytes_);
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
    ::munmap(channel_, shared_bytes_);
    throw RenderError(error);
  }
  if (pid_ == 0) {
    ::close(fds[0]);
    for (int fd : others) ::close(fd);
    Serve(renderer, fds[1], *channel_, shared_, slot_floats_, parent);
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
  ::munmap(channel_, shared_bytes_);
}

RenderProcess::Ticket RenderProcess::Start(const std::vector<Job>& jobs, size_t first_slot) {
  if (first_slot + jobs.size() > max_jobs_)
    throw RenderError("render process: jobs for slots " + std::to_string(first_slot) + " to " +
                      std::to_string(first_slot + jobs.size()) + ", made for " + std::to_string(max_jobs_));
  for (const Job& job : jobs) {
    if (static_cast<size_t>(job.box.col1 - job.box.col0 + 1) * static_cast<size_t>(job.box.row1 - job.box.row0 + 1) >
        slot_floats_)
      throw RenderError("render process: a box larger than the view");
  }
  auto ended = [&] { return RenderError("the render process (pid " + std::to_string(pid_) + ") has ended"); };
  if (ended_) throw ended();
  if (posted_ - read_ == RenderChannel::kRing) Collect(read_ + 1);  // the ring's oldest reply read
  RenderChannel::Request& request = channel_->requests[posted_ % RenderChannel::kRing];
  request.count = static_cast<std::uint32_t>(jobs.size());
  request.first_slot = static_cast<std::uint32_t>(first_slot);
  std::copy(jobs.begin(), jobs.end(), request.jobs);
  channel_->posted.store(++posted_);
  if (!Wake(channel_->copy_asleep, socket_)) {
    ended_ = true;
    throw ended();
  }
  return posted_;
}

void RenderProcess::Collect(std::uint32_t count) {
  if (read_ == count) return;
  auto answered = [&] { return Reached(channel_->served.load(), count); };
  if (ended_ || !Await(channel_->caller_asleep, socket_, answered)) {
    ended_ = true;
    read_ = posted_;
    throw RenderError("the render process (pid " + std::to_string(pid_) + ") ended before its frame was drawn");
  }
  for (; read_ != count; ++read_) {
    const RenderChannel::Reply& reply = channel_->replies[read_ % RenderChannel::kRing];
    if (reply.failed && failure_.empty()) failure_ = reply.message;
  }
}

void RenderProcess::Wait() { Wait(posted_); }

void RenderProcess::Wait(Ticket ticket) {
  if (!Reached(posted_, ticket)) throw RenderError("render process: a ticket no request was given");
  if (!Reached(read_, ticket)) Collect(ticket);
  if (failure_.empty()) return;
  const std::string failure = std::move(failure_);
  failure_.clear();
  throw RenderError("the render process: " + failure);
}

}  // namespace twin::vision
