// The bench's workers: threads of this process, or forked processes that take jobs
// from a counter in shared memory and send their runs back through pipes (bench.h).
#include <poll.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <numeric>
#include <thread>

#include "engine/bench/bench.h"
#include "engine/bench/bench_json.h"
#include "engine/core/interrupt.h"

namespace twin::engine {
namespace {

// The jobs on `workers` threads of this process.
void RunInThreads(const Scene& scene, const std::vector<BenchJob>& jobs, int workers, bool want_csv,
                  const std::function<void(size_t, BenchRun, const std::string*)>& finished) {
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::exception_ptr failure;
  auto worker = [&]() {
    for (size_t i = next++; i < jobs.size(); i = next++) {
      if (core::StopFlag().load()) break;  // SIGINT/SIGTERM: no new runs
      try {
        std::string csv;
        const bool keep = want_csv && KeepsSamples(scene, jobs[i]);
        BenchRun run = RunJob(scene, jobs[i], keep ? &csv : nullptr);
        std::lock_guard<std::mutex> lock(mutex);
        finished(i, std::move(run), keep ? &csv : nullptr);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = jobs.size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

// Whether this process may fork workers: with one thread only (a fork copies just the
// calling thread, and any other's locks with it)
bool SingleThreaded() {
  std::error_code ec;
  int threads = 0;
  for (auto it = std::filesystem::directory_iterator("/proc/self/task", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    ++threads;
  return !ec && threads == 1;
}

// a message on a worker's pipe: its length, then JSON
bool WriteAll(int fd, const char* data, size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, data, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    data += k, n -= static_cast<size_t>(k);
  }
  return true;
}

void Send(int fd, const nlohmann::json& message) {
  const std::string text = message.dump();
  const std::uint64_t n = text.size();
  WriteAll(fd, reinterpret_cast<const char*>(&n), sizeof n);
  WriteAll(fd, text.data(), text.size());
}

// What a worker process does: take the next job from the shared counter until none is
// left, and send each run back; an error is sent as the last message. It never returns.
[[noreturn]] void WorkerProcess(const Scene& scene, const std::vector<BenchJob>& jobs, bool want_csv,
                                std::atomic<size_t>* next, int fd) {
  int code = 0;
  try {
    for (size_t i = (*next)++; i < jobs.size(); i = (*next)++) {
      if (core::StopFlag().load()) break;
      std::string csv;
      const bool keep = want_csv && KeepsSamples(scene, jobs[i]);
      const BenchRun run = RunJob(scene, jobs[i], keep ? &csv : nullptr);
      nlohmann::json m = {{"i", i}, {"run", run}};
      if (keep) m["csv"] = csv;
      Send(fd, m);
    }
  } catch (const core::Interrupted&) {
    code = 0;  // the parent, stopped too, reports it
  } catch (const core::UserError& e) {
    Send(fd, {{"error", e.what()}, {"user", true}});
    code = 1;
  } catch (const std::exception& e) {
    Send(fd, {{"error", e.what()}, {"user", false}});
    code = 1;
  }
  ::close(fd);
  std::_Exit(code);  // no atexit handlers: they belong to the parent
}

// The jobs in `workers` forked processes, each with its own renderer and llvmpipe
// screen (llvmpipe rasterizes a screen's scenes one at a time, under its lock, so
// threads of one process take turns drawing); they take jobs from a counter in shared
// memory, as the threads would, and send their runs back through pipes.
using Finished = std::function<void(size_t, BenchRun, const std::string*)>;

// The forked workers, their pipes and the job counter they share; whatever happens,
// no worker outlives this and the shared page goes.
struct Workers {
  struct Child {
    pid_t pid = -1;
    int fd = -1;  // the read end of its pipe, -1 once it is closed
    std::string buffer;
  };
  std::atomic<size_t>* next = nullptr;
  std::vector<Child> children;
  bool reaped = false;
  std::string error;  // the first error a worker sent
  bool user_error = false;

  Workers(const Scene& scene, const std::vector<BenchJob>& jobs, int workers, bool want_csv) {
    static_assert(std::atomic<size_t>::is_always_lock_free, "the job counter is shared between processes");
    void* shared =
        ::mmap(nullptr, sizeof(std::atomic<size_t>), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (shared == MAP_FAILED) throw std::runtime_error(std::string("bench: mmap: ") + std::strerror(errno));
    next = new (shared) std::atomic<size_t>(0);
    for (int i = 0; i < workers; ++i) {
      int fds[2];
      if (::pipe(fds) != 0) throw std::runtime_error(std::string("bench: pipe: ") + std::strerror(errno));
      std::cout.flush(), std::cerr.flush();
      const pid_t pid = ::fork();
      if (pid < 0) {
        ::close(fds[0]), ::close(fds[1]);
        throw std::runtime_error(std::string("bench: fork: ") + std::strerror(errno));
      }
      if (pid == 0) {
        ::close(fds[0]);
        for (const Child& c : children) ::close(c.fd);
        WorkerProcess(scene, jobs, want_csv, next, fds[1]);
      }
      ::close(fds[1]);
      children.push_back({pid, fds[0], {}});
    }
  }
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;
  ~Workers() {
    if (!reaped)
      for (const Child& c : children) ::kill(c.pid, SIGTERM);
    for (const Child& c : children) {
      if (c.fd >= 0) ::close(c.fd);
      if (!reaped)
        while (::waitpid(c.pid, nullptr, 0) < 0 && errno == EINTR) {
        }
    }
    if (next) ::munmap(next, sizeof(std::atomic<size_t>));
  }

  // the whole messages in c's buffer (a length, then that many bytes of JSON): a run to
  // `finished`, or an error kept (the others then take no new job)
  void Drain(Child& c, size_t job_count, const Finished& finished) {
    std::uint64_t n = 0;
    while (c.buffer.size() >= sizeof n && (std::memcpy(&n, c.buffer.data(), sizeof n), c.buffer.size() >= sizeof n + n)) {
      const nlohmann::json m = nlohmann::json::parse(c.buffer.substr(sizeof n, n));
      c.buffer.erase(0, sizeof n + n);
      if (m.contains("error")) {
        if (error.empty()) error = m["error"].get<std::string>(), user_error = m["user"].get<bool>();
        next->store(job_count);
        continue;
      }
      const std::string csv = m.contains("csv") ? m["csv"].get<std::string>() : std::string();
      finished(m["i"].get<size_t>(), m["run"].get<BenchRun>(), m.contains("csv") ? &csv : nullptr);
    }
  }

  // reads the pipes until every worker has closed its end; a stop request is passed on
  void Pump(size_t job_count, const Finished& finished) {
    bool forwarded = false;
    for (;;) {
      if (core::StopFlag().load() && !forwarded) {
        // SIGTERM reaches this process alone; SIGINT from a terminal reaches them all
        for (const Child& c : children) ::kill(c.pid, SIGTERM);
        forwarded = true;
      }
      std::vector<pollfd> polls;
      std::vector<Child*> polled;
      for (Child& c : children) {
        if (c.fd < 0) continue;
        polls.push_back({c.fd, POLLIN, 0});
        polled.push_back(&c);
      }
      if (polls.empty()) return;
      if (::poll(polls.data(), polls.size(), 100) < 0 && errno != EINTR)
        throw std::runtime_error(std::string("bench: poll: ") + std::strerror(errno));
      for (size_t p = 0; p < polls.size(); ++p) {
        if (!(polls[p].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        Child& c = *polled[p];
        char chunk[1 << 16];
        const ssize_t k = ::read(c.fd, chunk, sizeof chunk);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) {
          ::close(c.fd);
          c.fd = -1;
          continue;
        }
        c.buffer.append(chunk, static_cast<size_t>(k));
        Drain(c, job_count, finished);
      }
    }
  }

  // waits for every worker; throws the first error a worker sent, or names a worker
  // that a signal ended (the OOM killer's SIGKILL) unless this command was stopped
  void Reap() {
    std::string ended;
    for (const Child& c : children) {
      int status = 0;
      while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
      }
      if (WIFSIGNALED(status) && ended.empty() && !core::StopFlag().load())
        ended = "bench: a worker process ended by signal " + std::to_string(WTERMSIG(status));
    }
    reaped = true;
    if (!error.empty()) {
      if (user_error) throw core::UserError(error);
      throw std::runtime_error(error);
    }
    if (!ended.empty()) throw std::runtime_error(ended);
  }
};

void RunInProcesses(const Scene& scene, const std::vector<BenchJob>& jobs, int workers, bool want_csv,
                    const Finished& finished) {
  Workers w(scene, jobs, workers, want_csv);
  w.Pump(jobs.size(), finished);
  w.Reap();
}

}  // namespace

std::string BenchPool::Describe() const {
  return std::to_string(workers) + " worker " + (processes ? "process" : "thread") +
         (workers == 1 ? "" : (processes ? "es" : "s"));
}

std::vector<BenchRun> RunBench(const Scene& scene, const Shard& shard, int workers,
                               const std::function<void(int, int)>& progress,
                               const std::function<void(const BenchJob&, const std::string&)>& samples_of,
                               BenchPool* pool) {
  std::vector<BenchJob> mine;
  for (const BenchJob& j : BenchJobs(scene.bench))
    if (j.index % shard.count == shard.index) mine.push_back(j);
  // handed out seed by seed, so that a worker's runs of one seed follow one another and
  // share the camera's noise table (VisionPipeline); each run's result is its job's alone
  std::vector<size_t> order(mine.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return mine[a].seed < mine[b].seed; });
  std::vector<BenchJob> queue;
  for (size_t i : order) queue.push_back(mine[i]);
  std::vector<BenchRun> runs(mine.size());
  std::vector<bool> have(mine.size(), false);
  int done = 0;
  auto finished = [&](size_t q, BenchRun run, const std::string* csv) {
    const size_t i = order[q];
    runs[i] = std::move(run);
    have[i] = true;
    if (csv && samples_of) samples_of(mine[i], *csv);
    if (progress) progress(++done, static_cast<int>(mine.size()));
  };
  BenchPool used;
  used.workers = std::max(1, std::min<int>(workers, static_cast<int>(mine.size())));
  used.processes = used.workers > 1 && SingleThreaded();
  if (pool) *pool = used;
  if (used.processes)
    RunInProcesses(scene, queue, used.workers, static_cast<bool>(samples_of), finished);
  else
    RunInThreads(scene, queue, used.workers, static_cast<bool>(samples_of), finished);
  core::ThrowIfStopped();
  if (std::find(have.begin(), have.end(), false) != have.end())
    throw std::runtime_error("bench: a worker ended before its runs were done");
  return runs;
}

}  // namespace twin::engine
