// BenchService: see bench_service.h. Two threads: this one (DDS requests and cancels, the status, the
// signal, systemd) and the bench thread, which alone touches the bus: the watch between runs, the runs.

#include <legbench/bench/service/bench_service.h>

#include <poll.h>

#include <condition_variable>
#include <algorithm>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <legbench/bench/commands/command.h>
#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/config/text_checks.h>
#include <legbench/bench/config/yaml_location.h>
#include <legbench/bench/engine/run_engine.h>
#include <legbench/bench/run/embedded_bench.h>
#include <legbench/bench/service/arm_socket.h>
#include <legbench/bench/service/drive_watch.h>
#include <legbench/bench/service/service_dds.h>
#include <legbench/drivers/can/bus_error.h>

namespace legbench::service {

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// How long the drives are watched after a run before the service says whether they recovered.
constexpr auto kRecoveryLook = DriveWatch::kReadPeriod + 500ms;

struct Pending {
  RunRequestMessage request;
  std::unique_ptr<engine::RunEngine> engine;
  bool needs_arm = false;
  std::optional<Clock::time_point> armed_at;
  std::string armed_by;
};

class Service {
 public:
  explicit Service(const ServiceOptions& options)
      : options_(options), dds_(Side::service, static_cast<std::uint32_t>(options.domain), options.security),
        event_run_id_("serve-" + options.bench.bench) {
    if (options_.bench.embedded()) {
      const std::string text = config::read_config_file(options_.idle_scenario, options_.idle_scenario);
      idle_scenario_ = config::parse_scenario(text, options_.idle_scenario, config::default_drive_data());
    }
    if (options_.require_arm) {
      arm_socket_ = std::make_unique<ArmSocket>(options_.arm_socket, options_.arm_group);
      spdlog::info("requested runs wait to be armed: legbench arm REQUEST_ID --socket {}", options_.arm_socket);
    }
  }

  int run(int stop_fd) {
    bench_thread_ = std::thread([this] { bench_thread(); });
    auto next_status = Clock::now();
    auto next_watchdog = Clock::now();
    std::uint64_t published_version = ~std::uint64_t{0};
    bool said_ready = false;
    for (;;) {
      pollfd fds[2] = {{stop_fd, POLLIN, 0}, {arm_socket_ ? arm_socket_->fd() : -1, POLLIN, 0}};
      if (::poll(fds, 2, 20) > 0) {
        if (fds[0].revents != 0) break;
        if (fds[1].revents != 0) {
          arm_socket_->serve_one([this](const std::string& id, const std::string& who) { return arm(id, who); });
        }
      }
      for (RunRequestMessage& r : dds_.take_requests()) take_request(std::move(r));
      for (const RunCancelMessage& c : dds_.take_cancels()) take_cancel(c);
      const auto now = Clock::now();
      std::uint64_t version;
      bool ready;
      {
        const std::lock_guard lock(mutex_);
        version = version_;
        ready = watch_ready_;
      }
      if (ready && !said_ready) {
        said_ready = true;
        notify("READY=1");
      }
      if (version != published_version || now >= next_status) {
        publish_status();
        published_version = version;
        next_status = now + options_.status_period;
      }
      if (options_.watchdog_interval.count() > 0 && now >= next_watchdog) {
        notify("WATCHDOG=1");
        next_watchdog = now + options_.watchdog_interval / 2;
      }
    }
    stop();
    return commands::kExitOk;
  }

 private:
  void notify(const std::string& message) {
    if (options_.notify) options_.notify(message);
  }

  void reply(RunReplyMessage message) {
    spdlog::info("request {}: {}{}", message.request_id, to_string(message.kind),
                 message.reason.empty() ? "" : ": " + message.reason);
    dds_.write(message);
  }

  void refuse(const std::string& request_id, const std::string& reason) {
    RunReplyMessage r;
    r.request_id = request_id;
    r.kind = ReplyKind::refused;
    r.reason = reason;
    reply(std::move(r));
    remember_finished(request_id);
  }

  // The last kRememberedRequests ended requests keep their replies for late readers.
  void remember_finished(const std::string& request_id) {
    const std::lock_guard lock(ids_mutex_);
    finished_.push_back(request_id);
    while (finished_.size() > kRememberedRequests) {
      dds_.forget(finished_.front());
      finished_.pop_front();
    }
  }

  std::optional<std::string> problem_with(const RunRequestMessage& r) const {
    if (r.scenario_yaml.size() > kMaxScenarioBytes) return fmt::format("the scenario is longer than {} bytes", kMaxScenarioBytes);
    if (r.plant_yaml.size() > kMaxPlantBytes) return fmt::format("the plant override is longer than {} bytes", kMaxPlantBytes);
    if (r.faults.size() > kMaxFaults) return fmt::format("more than {} faults", kMaxFaults);
    if (r.requester.size() > kMaxIdBytes) return "the requester's name is too long";
    if (r.scenario_name.empty() || r.scenario_name.size() > kMaxIdBytes) return "the scenario has no (or too long a) name";
    if (r.cycles > 100000) return "cycles: more than 100000";
    return std::nullopt;
  }

  void take_request(RunRequestMessage r) {
    if (r.request_id.empty() || r.request_id.size() > kMaxIdBytes) return;  // no id to answer to
    {
      const std::lock_guard lock(ids_mutex_);
      if (!known_.insert(r.request_id).second) return;  // seen already (a writer's history again)
      if (known_.size() > 100000) known_.clear();
    }
    spdlog::info("request {} from {}: {} ({} bytes){}{}", r.request_id, r.requester, r.scenario_name, r.scenario_yaml.size(),
                 r.lockstep ? ", lockstep" : "", r.faults.empty() ? "" : fmt::format(", {} faults", r.faults.size()));
    if (const auto problem = problem_with(r)) return refuse(r.request_id, *problem);
    {
      const std::lock_guard lock(mutex_);
      if (stopping_) return refuse(r.request_id, "service stopping");
      if (state_ == "fault") return refuse(r.request_id, "the bench needs a person: " + detail_);
    }
    engine::RunSpec spec;
    spec.scenario_text = r.scenario_yaml;
    spec.scenario_source = r.scenario_name;
    spec.bench = options_.bench;
    spec.lockstep = r.lockstep;
    spec.cycles = static_cast<int>(r.cycles);
    spec.out = options_.out;
    spec.domain = options_.domain;
    spec.progress = false;
    spec.security = options_.security;
    spec.faults = r.faults;
    spec.plant_text = r.plant_yaml;
    spec.plant_source = r.plant_yaml.empty() ? "" : "the request's plant override";
    std::unique_ptr<engine::RunEngine> engine;
    try {
      engine = std::make_unique<engine::RunEngine>(std::move(spec));
    } catch (const std::exception& error) {  // config::ConfigError: FILE:LINE:COL and the key
      return refuse(r.request_id, error.what());
    }
    RunReplyMessage accepted;
    accepted.request_id = r.request_id;
    accepted.kind = ReplyKind::accepted;
    if (options_.require_arm) {
      accepted.reason = fmt::format("waiting to be armed: `legbench arm {}` on the bench host (an arm lasts {} s)", r.request_id,
                                    options_.arm_lifetime.count());
    }
    {
      const std::lock_guard lock(mutex_);
      accepted.queue_position = static_cast<std::uint32_t>(queue_.size() + (running_request_.empty() ? 0 : 1));
      queue_.push_back({std::move(r), std::move(engine), options_.require_arm, std::nullopt, {}});
      ++version_;
    }
    reply(std::move(accepted));
    wake_.notify_all();
  }

  void take_cancel(const RunCancelMessage& c) {
    std::unique_lock lock(mutex_);
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
      if (it->request.request_id != c.request_id) continue;
      queue_.erase(it);
      ++version_;
      lock.unlock();
      refuse(c.request_id, "cancelled before it started" + (c.requester.empty() ? "" : " by " + c.requester));
      return;
    }
    if (running_request_ == c.request_id && running_control_ != nullptr) {
      spdlog::info("request {}: cancelled{} while running: safe stop", c.request_id,
                   c.requester.empty() ? "" : " by " + c.requester);
      running_control_->request_stop();
    }
  }

  // An operator's arm (the arm socket): "" when armed, else why not.
  std::string arm(const std::string& request_id, const std::string& who) {
    {
      const std::lock_guard lock(mutex_);
      auto it = std::find_if(queue_.begin(), queue_.end(), [&](const Pending& p) { return p.request.request_id == request_id; });
      if (it == queue_.end()) return "no request " + request_id + " is waiting";
      if (!it->needs_arm) return "request " + request_id + " needs no arm";
      it->armed_at = Clock::now();
      it->armed_by = who;
      ++version_;
    }
    spdlog::info("request {}: armed by {}", request_id, who);
    wake_.notify_all();
    return {};
  }

  static std::string queue_state(const Pending& p) {
    if (!p.needs_arm) return "waiting";
    return p.armed_at ? "armed" : "armed?";
  }

  void publish_status() {
    BenchStatusMessage s;
    {
      const std::lock_guard lock(mutex_);
      s.state = state_;
      s.run_id = running_run_id_;
      s.detail = detail_;
      s.drives = drives_;
      s.bus_state = bus_state_;
      s.bus_load = bus_load_;
      s.tx_error_count = tx_error_count_;
      s.rx_error_count = rx_error_count_;
      for (const Pending& p : queue_) {
        s.queue.push_back({p.request.request_id, p.request.requester, p.request.scenario_name, queue_state(p)});
      }
      s.runs_done = runs_done_;
    }
    s.bench = options_.bench.bench;
    s.insecure = options_.insecure;
    s.bus = options_.bench.embedded() ? "embedded" : options_.bench.bus;
    s.wall_time_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    dds_.write(s);
  }

  void set_state(const std::string& state, const std::string& detail) {
    {
      const std::lock_guard lock(mutex_);
      if (state_ == state && detail_ == detail) return;
      state_ = state;
      detail_ = detail;
      ++version_;
    }
    spdlog::info("bench {}{}", state, detail.empty() ? "" : ": " + detail);
    notify("STATUS=" + state + (detail.empty() ? "" : ": " + detail));
  }

  // ---- the bench thread ----

  void open_watch() {
    watch_.reset();
    idle_bench_.reset();
    try {
      std::string url = options_.bench.bus;
      if (options_.bench.embedded()) {
        // Between runs the emulated drives stand powered in the idle scenario's start pose.
        idle_bench_ = std::make_unique<bench::EmbeddedBench>(*idle_scenario_, idle_scenario_->parameters, options_.bench,
                                                             /*lockstep=*/false, std::vector<emulator::FaultSpec>{}, nullptr);
        url = idle_bench_->bus_url();
      }
      watch_ = std::make_unique<DriveWatch>(options_.bench, url);
    } catch (const std::exception& error) {
      set_state("fault", std::string("the bus cannot be watched: ") + error.what());
    }
  }

  void close_watch() {
    watch_.reset();
    if (idle_bench_) idle_bench_->stop();
    idle_bench_.reset();
  }

  void poll_watch() {
    if (!watch_) return;
    watch_->poll();
    for (const WatchEvent& e : watch_->take_events()) {
      if (e.fault) spdlog::warn("{}: {}", e.source, e.text); else spdlog::info("{}: {}", e.source, e.text);
      dds_.write_event(event_run_id_, e.fault, e.source, e.code, e.text);
    }
    const auto now = Clock::now();
    if (now < next_snapshot_) return;
    next_snapshot_ = now + 100ms;
    const std::lock_guard lock(mutex_);
    const auto drives = watch_->drives();
    for (std::size_t j = 0; j < drives.size(); ++j) {
      // A change of state is published at once; the ages and temperatures with the periodic status.
      if (drives[j].nmt_state != drives_[j].nmt_state || drives[j].cia402_state != drives_[j].cia402_state ||
          drives[j].seen != drives_[j].seen || drives[j].last_emcy != drives_[j].last_emcy) {
        ++version_;
      }
    }
    drives_ = drives;
    if (bus_state_ != watch_->bus_state() || tx_error_count_ != watch_->tx_error_count() ||
        rx_error_count_ != watch_->rx_error_count()) {
      ++version_;
    }
    bus_state_ = watch_->bus_state();
    bus_load_ = watch_->bus_load();
    tx_error_count_ = watch_->tx_error_count();
    rx_error_count_ = watch_->rx_error_count();
    if (!watch_ready_ && watch_->all_seen()) {
      watch_ready_ = true;
      ++version_;
    }
  }

  // Polls the watch for `how_long` (the bench thread's only way to wait while drives are watched).
  void watch_for(std::chrono::nanoseconds how_long) {
    const auto until = Clock::now() + how_long;
    while (Clock::now() < until) {
      poll_watch();
      std::this_thread::sleep_for(5ms);
    }
  }

  // At start and after each run: drives in Fault are reset where no person is needed; on a real bus
  // (SocketCAN) the service refuses requests until the drive is seen out of Fault.
  void recover() {
    open_watch();
    if (!watch_) return;
    watch_for(kRecoveryLook);
    std::string fault = watch_->fault();
    if (fault.empty()) return set_state("idle", "");
    if (options_.bench.bus.rfind("socketcan:", 0) == 0) {
      return set_state("fault", fault + ": clear it at the bench (legbench status shows when it is)");
    }
    spdlog::warn("{}: fault reset", fault);
    watch_->reset_faults();
    watch_for(kRecoveryLook);
    fault = watch_->fault();
    if (fault.empty()) return set_state("idle", "");
    set_state("fault", fault + ": a fault reset did not clear it");
  }

  void run_one(Pending pending) {
    const std::string id = pending.request.request_id;
    close_watch();  // the run's engine opens the bus (or hosts its own emulator) itself
    engine::RunControl control;
    control.on_started = [&](const std::string& run_id, const std::filesystem::path& run_dir) {
      {
        const std::lock_guard lock(mutex_);
        running_run_id_ = run_id;
        ++version_;
      }
      RunReplyMessage started;
      started.request_id = id;
      started.kind = ReplyKind::started;
      started.run_id = run_id;
      started.run_folder = std::filesystem::absolute(run_dir).string();
      reply(std::move(started));
      notify("STATUS=running " + run_id);
    };
    {
      const std::lock_guard lock(mutex_);
      running_request_ = id;
      running_control_ = &control;
      state_ = "running";
      detail_ = pending.request.scenario_name + " for " + pending.request.requester;
      ++version_;
      if (stopping_) control.request_stop();
    }
    engine::RunResult result;
    try {
      result = pending.engine->run(control);
    } catch (const std::exception& error) {  // the bus or the run folder could not be had
      result.exit_code = commands::kExitBadInput;
      result.error = error.what();
    }
    {
      const std::lock_guard lock(mutex_);
      running_control_ = nullptr;
      running_request_.clear();
      running_run_id_.clear();
      ++runs_done_;
      state_ = "recovering";
      detail_.clear();
      ++version_;
    }
    RunReplyMessage finished;
    finished.request_id = id;
    finished.kind = ReplyKind::finished;
    finished.run_id = result.run_id;
    finished.run_folder = result.run_dir.empty() ? "" : std::filesystem::absolute(result.run_dir).string();
    finished.verdict = result.verdict_text;
    finished.exit_code = result.exit_code;
    finished.reason = result.error;
    finished.summary_text = result.summary_text;
    reply(std::move(finished));
    remember_finished(id);
  }

  // The first request in the queue that may run now (with mutex_ held): on a bench that needs an arm,
  // the first armed one; arms older than their lifetime lapse here.
  std::optional<Pending> take_ready() {
    const auto now = Clock::now();
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
      if (it->armed_at && now - *it->armed_at > options_.arm_lifetime) {
        spdlog::warn("request {}: the arm by {} lapsed unused after {} s", it->request.request_id, it->armed_by,
                     options_.arm_lifetime.count());
        it->armed_at.reset();
        ++version_;
      }
      if (it->needs_arm && !it->armed_at) continue;
      Pending ready = std::move(*it);
      queue_.erase(it);
      ++version_;
      return ready;
    }
    return std::nullopt;
  }

  void bench_thread() {
    recover();  // a service started after one that died finds the drives as it left them
    for (;;) {
      std::optional<Pending> next;
      {
        std::unique_lock lock(mutex_);
        if (stopping_) break;
        if (state_ != "fault") next = take_ready();
      }
      if (next) {
        run_one(std::move(*next));
        recover();
        continue;
      }
      poll_watch();
      // A bench waiting for a person is ready again once the watch sees the drives out of Fault.
      bool faulted;
      {
        const std::lock_guard lock(mutex_);
        faulted = state_ == "fault";
      }
      if (faulted && watch_ && watch_->fault().empty() && watch_->all_seen()) set_state("idle", "");
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, 5ms);
    }
    close_watch();
  }

  void stop() {
    notify("STOPPING=1");
    std::deque<Pending> refused;
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
      state_ = "stopping";
      ++version_;
      refused.swap(queue_);
      if (running_control_ != nullptr) running_control_->request_stop();
    }
    for (const Pending& p : refused) refuse(p.request.request_id, "service stopping");
    publish_status();
    wake_.notify_all();
    bench_thread_.join();
    publish_status();
    spdlog::info("service stopped after {} runs", runs_done_);
  }

  const ServiceOptions& options_;
  ServiceDds dds_;
  std::string event_run_id_;
  std::optional<config::Scenario> idle_scenario_;
  std::unique_ptr<ArmSocket> arm_socket_;
  std::thread bench_thread_;

  // The bench thread's own.
  std::unique_ptr<bench::EmbeddedBench> idle_bench_;
  std::unique_ptr<DriveWatch> watch_;
  Clock::time_point next_snapshot_{};

  std::mutex ids_mutex_;
  std::set<std::string> known_;
  std::deque<std::string> finished_;

  std::mutex mutex_;  // everything below
  std::condition_variable wake_;
  std::deque<Pending> queue_;
  std::string running_request_;
  std::string running_run_id_;
  engine::RunControl* running_control_ = nullptr;
  std::string state_ = "starting";
  std::string detail_;
  std::array<DriveWatchState, 3> drives_{};
  std::string bus_state_;
  double bus_load_ = 0.0;
  int tx_error_count_ = -1;
  int rx_error_count_ = -1;
  bool watch_ready_ = false;
  bool stopping_ = false;
  std::uint64_t runs_done_ = 0;
  std::uint64_t version_ = 0;
};

}  // namespace

int run_bench_service(const ServiceOptions& options, int stop_fd) {
  Service service(options);
  return service.run(stop_fd);
}

}  // namespace legbench::service
