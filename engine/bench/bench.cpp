#include "engine/bench/bench.h"

#include <poll.h>
#include <sys/mman.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <numeric>
#include <opencv2/core/version.hpp>
#include <sstream>
#include <thread>

#include "engine/core/interrupt.h"
#include "engine/loop/compute_time.h"
#include "engine/outputs/json_types.h"
#include "engine/outputs/run_files.h"
#include "engine/plant/bullet_plant.h"
#include "network/channel.h"

namespace twin::engine {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Setting, key, value)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(BenchJob, index, kind, point, settings, controller, seed)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MarginTrial, value, survived)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(BenchRun, job, status, end_time_s, wall_s, tau_sc_bound_s, N1, metrics, trials,
                                   margin, margin_end)

double BenchJob::scale() const {
  for (const Setting& s : settings)
    if (s.key == kDelayScaleKey) return std::stod(s.value);
  return 1.0;
}

namespace {

const char* kMetricNames[] = {
    "MCP_m", "SCP_m", "MPA_rad", "SPA_rad", "rms_theta_rad", "max_abs_theta_rad", "rms_alpha_m", "control_effort_rms"};

std::vector<double> MetricValues(const RunMetrics& m) {
  return {m.MCP_m,         m.SCP_m,
          m.MPA_rad,       m.SPA_rad,
          m.rms_theta_rad, m.max_abs_theta_rad,
          m.rms_alpha_m,   m.control_effort_rms};
}

// the bound of τsc at scale 1: network delay plus what the sender adds
double TauScBound(const Scene& scene) {
  const network::DelayBounds net =
      network::Channel(scene.network.sensor_to_controller.channel, 1, network::SensorLinkConfig::kName).Bounds();
  double extra = network::MakeDelayModel(scene.sensing.processing_delay)->Bounds().max_s;
  if (scene.vision_sensing()) {
    const ComputeTimeConfig& c = scene.vision.compute_time;
    // the strategy's own bound; a measured time has none beyond its offset: add 2 ms
    const double margin_s = std::holds_alternative<MeasuredCompute>(c) ? 0.002 : 0.0;
    extra = scene.camera.latency_s() + MakeComputeTime(c, scene.simulation.seed)->Bound_s() + margin_s;
  }
  return net.max_s / scene.network.sensor_to_controller.channel.scale + extra;
}

}  // namespace

Interval MeanInterval(const std::vector<double>& v) {
  Interval out;
  out.n = static_cast<int>(v.size());
  if (v.empty()) return out;
  double sum = 0;
  for (double x : v) sum += x;
  out.mean = sum / out.n;
  if (out.n < 2) return out;
  double ss = 0;
  for (double x : v) ss += (x - out.mean) * (x - out.mean);
  const double sd = std::sqrt(ss / (out.n - 1));
  // the two-sided 95% quantile of Student's t with n - 1 degrees of freedom
  const boost::math::students_t t_law(out.n - 1);
  const double t = boost::math::quantile(boost::math::complement(t_law, 0.025));
  out.half_width = t * sd / std::sqrt(static_cast<double>(out.n));
  return out;
}

std::vector<std::vector<Setting>> SweepPoints(const SweepConfig& sweep) {
  std::vector<std::vector<Setting>> points;
  if (sweep.mode == SweepMode::kOneAtATime) {
    for (const SweepAxis& a : sweep.axes)
      for (const std::string& v : a.Values()) points.push_back({{a.key, v}});
    return points;
  }
  points.push_back({});
  for (const SweepAxis& a : sweep.axes) {
    std::vector<std::vector<Setting>> next;
    for (const std::vector<Setting>& p : points)
      for (const std::string& v : a.Values()) {
        next.push_back(p);
        next.back().push_back({a.key, v});
      }
    points = std::move(next);
  }
  return points;
}

std::vector<BenchJob> BenchJobs(const Scene& scene) {
  std::vector<BenchJob> jobs;
  const BenchConfig& b = scene.bench;
  auto add = [&](const std::string& kind, int point, const std::vector<Setting>& settings) {
    for (const std::string& c : b.controllers)
      for (int i = 0; i < b.seeds; ++i) {
        jobs.push_back({static_cast<std::int64_t>(jobs.size()), kind, point, settings, c,
                        b.first_seed + static_cast<std::uint64_t>(i)});
      }
  };
  add("nominal", -1, {});
  const std::vector<std::vector<Setting>> points =
      b.sweep ? SweepPoints(*b.sweep) : std::vector<std::vector<Setting>>{};
  for (size_t p = 0; p < points.size(); ++p) add("sweep", static_cast<int>(p), points[p]);
  if (b.margin) {
    add("margin", -1, {});
    if (b.margin->at_sweep_points)
      for (size_t p = 0; p < points.size(); ++p) add("margin", static_cast<int>(p), points[p]);
  }
  return jobs;
}

void RandomizeCamera(Scene& s, const CameraRandomization& r, std::uint64_t seed) {
  core::Rng rng(seed, "bench/randomize");
  // the draws come in a fixed order, each whether or not its range is zero
  const double irradiance = rng.Uniform(-1, 1), phase = rng.Uniform(0, 2 * M_PI);
  const double dx = rng.Uniform(-1, 1), dy = rng.Uniform(-1, 1), dz = rng.Uniform(-1, 1);
  const double focal = rng.Uniform(-1, 1), wall = rng.Uniform(0, 1), shift = rng.Uniform(0, 1);
  s.light.irradiance_w_m2 *= 1 + r.irradiance_rel * irradiance;
  if (r.flicker_phase && s.light.flicker) s.light.flicker->phase_rad = phase;
  s.camera.position_m[0] += r.position_mm * 1e-3 * dx;
  s.camera.position_m[1] += r.position_mm * 1e-3 * dy;
  s.camera.position_m[2] += r.position_mm * 1e-3 * dz;
  s.camera.focal_length_mm *= 1 + r.focal_length_pct / 100 * focal;
  rig::WallBody& w = s.vision.geometry.wall;
  if (!r.wall_reflectance.empty())
    w.reflectance = r.wall_reflectance[0] + (r.wall_reflectance[1] - r.wall_reflectance[0]) * wall;
  if (r.wall_texture_shift && w.texture) w.texture->offset_m += w.texture->width_m * shift;
}

namespace {

// τsc (and with `actuator`, τca) × f, and the predictor redesigned for the scaled bound
void ScaleDelays(Scene& s, double f, bool actuator, double* tau_sc_bound_s, int* N1) {
  const double bound = TauScBound(s) * f;
  if (f != 1.0) {
    s.network.sensor_to_controller.channel.scale *= f;
    if (actuator) s.network.controller_to_actuator.channel.scale *= f;
    control::DesignSpec& d = s.design;
    const int needed = std::max(d.sampling.N1, static_cast<int>(std::ceil(bound / d.sampling.period_s - 1e-9)));
    const int added = needed - d.sampling.N1;
    if (added > 0 && d.controller.method != control::GainMethod::kGain) {
      d.sampling.N1 = needed;
      const int m = static_cast<int>(d.plant.B.cols());
      if (d.controller.method == control::GainMethod::kPoles)
        d.controller.poles.resize(d.controller.poles.size() + added * m, 0.0);
      if (d.controller.method == control::GainMethod::kDlqr) {
        const Eigen::Index dim = d.controller.Q.rows() + added * m;
        control::Matrix Q = control::Matrix::Zero(dim, dim);
        Q.topLeftCorner(d.controller.Q.rows(), d.controller.Q.cols()) = d.controller.Q;
        d.controller.Q = Q;
      }
    }
  }
  if (tau_sc_bound_s) *tau_sc_bound_s = bound;
  if (N1) *N1 = s.design.sampling.N1;
}

// the scene with `settings` applied for seed `seed`
Scene SceneWith(const Scene& scene, const std::vector<Setting>& settings, bool scale_actuator, const BenchJob& job,
                double duration_s, double* tau_sc_bound_s, int* N1) {
  std::vector<std::string> overrides = scene.overrides;
  double f = 1.0;
  for (const Setting& st : settings) {
    if (st.key == kDelayScaleKey) {
      f = std::stod(st.value);
    } else {
      overrides.push_back(st.key + "=" + st.value);
    }
  }
  Scene s = overrides.size() == scene.overrides.size() ? scene : LoadScenePoint(scene.file, overrides);
  s.simulation.seed = job.seed;
  if (scene.bench.randomize_camera) RandomizeCamera(s, *scene.bench.randomize_camera, job.seed);
  s.simulation.controller = job.controller;
  s.simulation.duration_s = duration_s;
  ScaleDelays(s, f, scale_actuator, tau_sc_bound_s, N1);
  return s;
}

}  // namespace

Scene SceneForJob(const Scene& scene, const BenchJob& job, double* tau_sc_bound_s, int* N1) {
  double duration_s = scene.simulation.duration_s;
  bool scale_actuator = false;
  if (job.kind == "sweep") {
    duration_s = scene.bench.sweep->duration_s;
    for (const SweepAxis& a : scene.bench.sweep->axes)
      if (a.key == kDelayScaleKey) scale_actuator = a.actuator;
  }
  if (job.kind == "margin") duration_s = scene.bench.margin->duration_s;
  return SceneWith(scene, job.settings, scale_actuator, job, duration_s, tau_sc_bound_s, N1);
}

void SearchMargin(const MarginConfig& m, const std::function<bool(double)>& survives, BenchRun& out) {
  auto trial = [&](double v) {
    const bool ok = survives(v);
    out.trials.push_back({v, ok});
    return ok;
  };
  if (!trial(m.lo)) {
    out.margin = m.lo;
    out.margin_end = "below_lo";
    return;
  }
  if (trial(m.hi)) {
    out.margin = m.hi;
    out.margin_end = "censored";
    return;
  }
  double lo = m.lo, hi = m.hi;
  while (hi - lo > m.tolerance) {
    const double mid = 0.5 * (lo + hi);
    (trial(mid) ? lo : hi) = mid;
  }
  out.margin = lo;
  out.margin_end = "found";
}

namespace {

// One job's run(s). `csv`, when not null, receives the nominal run's samples.csv.
BenchRun RunJob(const Scene& scene, const BenchJob& job, std::string* csv) {
  BenchRun out;
  out.job = job;
  RunOptions o;
  o.controller = job.controller;
  o.stop = &core::StopFlag();
  o.keep_samples = csv != nullptr;
  if (job.kind == "margin") {
    const MarginConfig& m = *scene.bench.margin;
    SearchMargin(
        m,
        [&](double v) {
          BenchJob trial = job;
          trial.settings.push_back({m.key, OverrideNumber(v)});
          bool scale_actuator = m.key == kDelayScaleKey && m.actuator;
          if (scene.bench.sweep)
            for (const SweepAxis& a : scene.bench.sweep->axes)
              if (a.key == kDelayScaleKey && trial.point >= 0) scale_actuator = a.actuator;
          const Scene s = SceneWith(scene, trial.settings, scale_actuator, trial, m.duration_s, nullptr, nullptr);
          const RunResult r = RunClosedLoop(s, o);
          out.wall_s += r.wall_s;
          core::ThrowIfStopped();
          return r.status == RunStatus::kOk;
        },
        out);
    out.status = "ok";
    return out;
  }
  const Scene s = SceneForJob(scene, job, &out.tau_sc_bound_s, &out.N1);
  const RunResult r = RunClosedLoop(s, o);
  out.status = ToString(r.status);
  out.end_time_s = r.end_time_s;
  out.wall_s = r.wall_s;
  out.metrics = r.metrics;
  if (csv) *csv = SamplesCsv(s, r);
  return out;
}

// only the first seed's nominal runs give their samples (for the time-series plot)
bool KeepsSamples(const Scene& scene, const BenchJob& job) {
  return job.kind == "nominal" && job.seed == scene.bench.first_seed;
}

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
void RunInProcesses(const Scene& scene, const std::vector<BenchJob>& jobs, int workers, bool want_csv,
                    const std::function<void(size_t, BenchRun, const std::string*)>& finished) {
  static_assert(std::atomic<size_t>::is_always_lock_free, "the job counter is shared between processes");
  struct Child {
    pid_t pid = -1;
    int fd = -1;  // the read end of its pipe, -1 once it is closed
    std::string buffer;
  };
  // whatever happens here, no worker outlives this call and the shared page goes
  struct Workers {
    std::atomic<size_t>* next = nullptr;
    std::vector<Child> children;
    bool reaped = false;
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
  } w;
  void* shared =
      ::mmap(nullptr, sizeof(std::atomic<size_t>), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) throw std::runtime_error(std::string("bench: mmap: ") + std::strerror(errno));
  w.next = new (shared) std::atomic<size_t>(0);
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
      for (const Child& c : w.children) ::close(c.fd);
      WorkerProcess(scene, jobs, want_csv, w.next, fds[1]);
    }
    ::close(fds[1]);
    w.children.push_back({pid, fds[0], {}});
  }
  std::string error;
  bool user_error = false, forwarded = false;
  for (;;) {
    if (core::StopFlag().load() && !forwarded) {
      // SIGTERM reaches this process alone; SIGINT from a terminal reaches them all
      for (const Child& c : w.children) ::kill(c.pid, SIGTERM);
      forwarded = true;
    }
    std::vector<pollfd> polls;
    std::vector<Child*> polled;
    for (Child& c : w.children) {
      if (c.fd < 0) continue;
      polls.push_back({c.fd, POLLIN, 0});
      polled.push_back(&c);
    }
    if (polls.empty()) break;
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
      // whole messages: a length, then that many bytes of JSON
      std::uint64_t n = 0;
      while (c.buffer.size() >= sizeof n &&
             (std::memcpy(&n, c.buffer.data(), sizeof n), c.buffer.size() >= sizeof n + n)) {
        const nlohmann::json m = nlohmann::json::parse(c.buffer.substr(sizeof n, n));
        c.buffer.erase(0, sizeof n + n);
        if (m.contains("error")) {
          if (error.empty()) error = m["error"].get<std::string>(), user_error = m["user"].get<bool>();
          w.next->store(jobs.size());  // the others take no new job
          continue;
        }
        const std::string csv = m.contains("csv") ? m["csv"].get<std::string>() : std::string();
        finished(m["i"].get<size_t>(), m["run"].get<BenchRun>(), m.contains("csv") ? &csv : nullptr);
      }
    }
  }
  std::string ended;
  for (const Child& c : w.children) {
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFSIGNALED(status) && ended.empty() && !core::StopFlag().load())
      ended = "bench: a worker process ended by signal " + std::to_string(WTERMSIG(status));
  }
  w.reaped = true;
  if (!error.empty()) {
    if (user_error) throw core::UserError(error);
    throw std::runtime_error(error);
  }
  if (!ended.empty()) throw std::runtime_error(ended);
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
  for (const BenchJob& j : BenchJobs(scene))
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

nlohmann::json RunsToJson(const std::vector<BenchRun>& runs) { return runs; }

std::vector<BenchRun> RunsFromJson(const nlohmann::json& j) { return j.get<std::vector<BenchRun>>(); }

namespace {

// runs sorted by job, checked to be exactly this scene's jobs
std::vector<BenchRun> MatchedRuns(const Scene& scene, const std::vector<BenchRun>& runs_in) {
  const std::vector<BenchJob> jobs = BenchJobs(scene);
  std::vector<BenchRun> runs = runs_in;
  std::sort(runs.begin(), runs.end(), [](const BenchRun& a, const BenchRun& b) { return a.job.index < b.job.index; });
  if (runs.size() != jobs.size()) {
    throw std::runtime_error("the bench has " + std::to_string(jobs.size()) + " jobs but " +
                             std::to_string(runs.size()) + " runs were given (a missing or repeated shard?)");
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].job.index != jobs[i].index || runs[i].job.seed != jobs[i].seed ||
        runs[i].job.controller != jobs[i].controller || runs[i].job.kind != jobs[i].kind ||
        runs[i].job.point != jobs[i].point) {
      throw std::runtime_error("run " + std::to_string(i) + " does not match job " + std::to_string(jobs[i].index) +
                               " of this scene (shards of another scene or seed count?)");
    }
  }
  return runs;
}

nlohmann::json MetricsJson(const std::vector<const BenchRun*>& runs, std::vector<double>* means) {
  nlohmann::json out;
  std::vector<std::vector<double>> values(std::size(kMetricNames));
  for (const BenchRun* r : runs) {
    const std::vector<double> v = MetricValues(r->metrics);
    for (size_t i = 0; i < v.size(); ++i) values[i].push_back(v[i]);
  }
  for (size_t i = 0; i < values.size(); ++i) {
    const Interval iv = MeanInterval(values[i]);
    out[kMetricNames[i]] = {{"mean", iv.mean}, {"ci95", iv.half_width}};
    if (means) means->push_back(iv.mean);
  }
  return out;
}

nlohmann::json SurvivalJson(const std::vector<const BenchRun*>& runs) {
  std::vector<double> survival;
  for (const BenchRun* r : runs) survival.push_back(r->survived() ? 1.0 : 0.0);
  const Interval s = MeanInterval(survival);
  return {{"mean", s.mean}, {"ci95", s.half_width}};
}

// the sweep of one controller: metrics and survival per point; the delay margin is
// the last scale of the delay_scale axis (alone) that every seed survives
void SweepResults(const Scene& scene, const std::vector<BenchRun>& runs, const std::string& c, nlohmann::json& jc,
                  std::vector<std::vector<double>>& point_means) {
  if (!scene.bench.sweep) return;
  const std::vector<std::vector<Setting>> points = SweepPoints(*scene.bench.sweep);
  nlohmann::json sweep = nlohmann::json::array();
  std::vector<std::pair<double, size_t>> delay_points;  // (scale, point) of delay_scale alone
  for (size_t p = 0; p < points.size(); ++p) {
    std::vector<const BenchRun*> mine;
    for (const BenchRun& r : runs)
      if (r.job.kind == "sweep" && r.job.controller == c && r.job.point == static_cast<int>(p)) mine.push_back(&r);
    nlohmann::ordered_json settings;
    for (const Setting& st : points[p]) settings[st.key] = st.value;
    int ok = 0;
    for (const BenchRun* r : mine) ok += r->survived();
    nlohmann::json e = {{"point", p},
                        {"settings", settings},
                        {"tau_sc_bound_s", mine.empty() ? 0.0 : mine[0]->tau_sc_bound_s},
                        {"N1", mine.empty() ? 0 : mine[0]->N1},
                        {"survival", mine.empty() ? 0.0 : static_cast<double>(ok) / mine.size()}};
    point_means.emplace_back();
    e["metrics"] = MetricsJson(mine, &point_means.back());
    sweep.push_back(e);
    if (points[p].size() == 1 && points[p][0].key == kDelayScaleKey)
      delay_points.emplace_back(std::stod(points[p][0].value), p);
  }
  jc["sweep"] = sweep;
  if (delay_points.empty()) return;
  std::sort(delay_points.begin(), delay_points.end());
  double margin_s = 0, margin_scale = 0;
  for (const auto& [f, p] : delay_points) {
    if (sweep[p]["survival"].get<double>() < 1.0) break;
    margin_s = sweep[p]["tau_sc_bound_s"].get<double>();
    margin_scale = f;
  }
  jc["delay_margin_s"] = margin_scale > 0 ? nlohmann::json(margin_s) : nlohmann::json(nullptr);
  jc["delay_margin_scale"] = margin_scale > 0 ? nlohmann::json(margin_scale) : nlohmann::json(nullptr);
}

// the margins of one controller over seeds: median and minimum (a censored seed
// counts as hi, a seed below lo as lo) and the survival curve: at each seed's margin,
// the fraction of seeds whose margin reaches it
nlohmann::json MarginResults(const Scene& scene, const std::vector<BenchRun>& runs, const std::string& c, int point) {
  std::vector<double> margins;
  int censored = 0, below = 0;
  nlohmann::json per_seed = nlohmann::json::array();
  for (const BenchRun& r : runs) {
    if (r.job.kind != "margin" || r.job.controller != c || r.job.point != point) continue;
    margins.push_back(r.margin);
    censored += r.margin_end == "censored";
    below += r.margin_end == "below_lo";
    per_seed.push_back(
        {{"seed", r.job.seed}, {"margin", r.margin}, {"end", r.margin_end}, {"trials", r.trials.size()}});
  }
  std::vector<double> sorted = margins;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  const double median = n == 0 ? 0.0 : n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  nlohmann::json survival = nlohmann::json::array();
  for (size_t i = 0; i < n; ++i)
    if (i == 0 || sorted[i] != sorted[i - 1])
      survival.push_back({{"value", sorted[i]}, {"fraction", static_cast<double>(n - i) / n}});
  return {{"key", scene.bench.margin->key},
          {"median", median},
          {"median_censored", 2 * censored > static_cast<int>(n)},
          {"min", n ? sorted.front() : 0.0},
          {"censored", censored},
          {"below_lo", below},
          {"survival", survival},
          {"per_seed", per_seed}};
}

// results.json's key of the indices normalized to the controller `base`
std::string NormalizedKey(const std::string& base) { return "normalized_to_" + base; }

nlohmann::json Normalized(const std::vector<double>& m, const std::vector<double>& to) {
  nlohmann::json norm;
  for (size_t i = 0; i < 4; ++i) {
    const double base = std::abs(to[i]);
    norm[kMetricNames[i]] = base > 0 ? nlohmann::json(std::abs(m[i]) / base) : nlohmann::json(nullptr);
  }
  return norm;
}

}  // namespace

nlohmann::json BenchResults(const Scene& scene, const std::vector<BenchRun>& runs_in) {
  const std::vector<BenchRun> runs = MatchedRuns(scene, runs_in);
  nlohmann::json out;
  out["scene"] = std::filesystem::absolute(scene.file).string();
  out["seeds"] = scene.bench.seeds;
  out["first_seed"] = scene.bench.first_seed;
  out["duration_s"] = scene.simulation.duration_s;
  std::map<std::string, std::vector<double>> means;                     // controller → metric means
  std::map<std::string, std::vector<std::vector<double>>> point_means;  // controller → point → means
  for (const std::string& name : scene.bench.controllers) {
    std::vector<const BenchRun*> mine;
    for (const BenchRun& r : runs)
      if (r.job.kind == "nominal" && r.job.controller == name) mine.push_back(&r);
    nlohmann::json& jc = out["controllers"][name];
    jc["metrics"] = MetricsJson(mine, &means[name]);
    jc["survival"] = SurvivalJson(mine);
    SweepResults(scene, runs, name, jc, point_means[name]);
    if (const auto& m = scene.bench.margin) {
      jc["margin"] = MarginResults(scene, runs, name, -1);
      if (m->at_sweep_points)
        for (size_t p = 0; p < jc["sweep"].size(); ++p)
          jc["sweep"][p]["margin"] = MarginResults(scene, runs, name, static_cast<int>(p));
    }
  }
  // Fig. 8: the four indices relative to bench.normalize_to's (absolute values of the means)
  const std::string& base = scene.bench.normalize_to;
  if (means.count(base)) {
    const std::string key = NormalizedKey(base);
    for (auto& [name, m] : means) {
      out["controllers"][name][key] = Normalized(m, means[base]);
      for (size_t p = 0; p < point_means[name].size(); ++p)
        out["controllers"][name]["sweep"][p][key] = Normalized(point_means[name][p], point_means[base][p]);
    }
  }
  return out;
}

std::string BenchReport(const Scene& scene, const nlohmann::json& results, const std::vector<BenchRun>& runs) {
  std::ostringstream o;
  o.precision(4);
  o << "# twin bench: " << scene.file << "\n\n"
    << results["seeds"] << " seeds from " << results["first_seed"] << ", " << scene.simulation.duration_s
    << " s each; common random numbers (one seed fixes every delay, loss and noise draw for all controllers).\n\n"
    << "## Metrics (mean ± 95% CI over seeds)\n\n| controller | survival |";
  for (const char* m : kMetricNames) o << " " << m << " |";
  o << "\n|---|---|";
  for (size_t i = 0; i < std::size(kMetricNames); ++i) o << "---|";
  o << "\n";
  for (const auto& [name, c] : results["controllers"].items()) {
    o << "| " << name << " | " << c["survival"]["mean"].get<double>() << " |";
    for (const char* m : kMetricNames)
      o << " " << c["metrics"][m]["mean"].get<double>() << " ± " << c["metrics"][m]["ci95"].get<double>() << " |";
    o << "\n";
  }
  const std::string& base = scene.bench.normalize_to;
  const std::string key = NormalizedKey(base);
  if (results["controllers"].contains(base)) {
    o << "\n## Normalized to " << base << " (Fig. 8; smaller is better)\n\n| controller | MCP | SCP | MPA | SPA "
         "|\n|---|---|---|---|---|\n";
    for (const auto& [name, c] : results["controllers"].items()) {
      o << "| " << name << " |";
      for (const char* m : {"MCP_m", "SCP_m", "MPA_rad", "SPA_rad"}) {
        const auto& v = c[key][m];
        o << " " << (v.is_null() ? std::string("–") : std::to_string(v.get<double>()).substr(0, 6)) << " |";
      }
      o << "\n";
    }
    // where each controller does better than the one normalized to (a ratio below 1)
    o << "\n";
    for (const auto& [name, c] : results["controllers"].items()) {
      if (name == base) continue;
      std::string better;
      for (const char* m : {"MCP_m", "SCP_m", "MPA_rad", "SPA_rad"})
        if (!c[key][m].is_null() && c[key][m].get<double>() < 1) better += (better.empty() ? "" : ", ") + std::string(m);
      o << "- " << name << " does better than " << base << " on: " << (better.empty() ? "nothing" : better) << "\n";
    }
  }
  if (scene.bench.sweep) {
    o << "\n## Sweep (" << (scene.bench.sweep->mode == SweepMode::kGrid ? "grid" : "one key at a time") << ", "
      << scene.bench.sweep->duration_s
      << " s runs; mean over seeds; normalized to " << base << " at the same point)\n\n| point | controller | "
      << "survival | SCP_m | SPA_rad | MCP/" << base << " | SCP/" << base << " | MPA/" << base << " | SPA/" << base
      << " | margin median (min) |\n|---|---|---|---|---|---|---|---|---|---|\n";
    const auto& controllers = results["controllers"];
    const size_t n_points = controllers.begin()->at("sweep").size();
    for (size_t p = 0; p < n_points; ++p) {
      for (const auto& [name, c] : controllers.items()) {
        const auto& e = c["sweep"][p];
        std::string label;
        for (const auto& [k, v] : e["settings"].items())
          label += (label.empty() ? "" : ", ") + k + " = " + v.get<std::string>();
        o << "| " << label << " | " << name << " | " << e["survival"].get<double>() << " | "
          << e["metrics"]["SCP_m"]["mean"].get<double>() << " | " << e["metrics"]["SPA_rad"]["mean"].get<double>()
          << " |";
        for (const char* m : {"MCP_m", "SCP_m", "MPA_rad", "SPA_rad"}) {
          const nlohmann::json v = e.contains(key) ? e[key][m] : nlohmann::json();
          o << " " << (v.is_null() ? std::string("–") : std::to_string(v.get<double>()).substr(0, 6)) << " |";
        }
        if (e.contains("margin")) {
          const auto& g = e["margin"];
          o << " " << (g["median_censored"].get<bool>() ? "≥ " : "") << g["median"].get<double>() << " ("
            << g["min"].get<double>() << ") |";
        } else {
          o << " – |";
        }
        o << "\n";
      }
    }
    if (controllers.begin()->contains("delay_margin_s")) {
      o << "\n| controller | delay margin: τsc bound every seed survives (s) | delay scale |\n|---|---|---|\n";
      for (const auto& [name, c] : controllers.items())
        o << "| " << name << " | " << c["delay_margin_s"] << " | " << c["delay_margin_scale"] << " |\n";
    }
  }
  if (const auto& m = scene.bench.margin) {
    o << "\n## Margin of " << m->key << " (bisection in [" << m->lo << ", " << m->hi << "] to " << m->tolerance << ", "
      << m->duration_s
      << " s runs)\n\n| controller | median | min | censored at hi | below lo |\n|---|---|---|---|---|\n";
    for (const auto& [name, c] : results["controllers"].items()) {
      const auto& g = c["margin"];
      o << "| " << name << " | " << (g["median_censored"].get<bool>() ? "≥ " : "") << g["median"].get<double>() << " | "
        << g["min"].get<double>() << " | " << g["censored"] << " | " << g["below_lo"] << " |\n";
    }
  }
  double wall = 0;
  for (const BenchRun& r : runs) wall += r.wall_s;
  utsname u{};
  uname(&u);
  o << "\n## Machine and versions\n\n- " << std::thread::hardware_concurrency() << " hardware threads, " << u.sysname
    << " " << u.release << " " << u.machine << "\n- twin " TWIN_VERSION ", Bullet " << BulletVersion() << " (double), OpenCV "
    << CV_VERSION << ", Eigen " << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "." << EIGEN_MINOR_VERSION
    << "\n- " << runs.size() << " runs, " << wall << " s of run wall time in all\n"
    << "\n## Scene (resolved)\n\n```json\n"
    << SceneToJson(scene).dump(2) << "\n```\n";
  return o.str();
}

}  // namespace twin::engine
