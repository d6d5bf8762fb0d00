#include <legbench/drivers/emulator/emulator_runner.h>

#include <pthread.h>
#include <sched.h>

#include <functional>

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <string>

#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/fixed_ring.h>
#include <legbench/drivers/can/hub_control.h>
#include <legbench/drivers/can/unix_seqpacket.h>
#include <legbench/drivers/emulator/fault_spec.h>

namespace legbench::emulator {

using std::chrono::nanoseconds;

namespace {

constexpr std::string_view kVirtualScheme = "virtual:";
constexpr std::string_view kListenCommand = "listen";
constexpr std::string_view kFaultVerb = "fault ";
constexpr int kListenReplyTimeoutMs = 2000;
constexpr std::size_t kPendingFrames = 1024;
constexpr std::size_t kMaxControlLine = 4096;
constexpr std::size_t kPollWake = 0, kPollBus = 1, kPollControl = 2;

nanoseconds steady_now() {
  return std::chrono::duration_cast<nanoseconds>(std::chrono::steady_clock::now().time_since_epoch());
}

}  // namespace

EmulatorRunner::EmulatorRunner(DriveEmulator& emulator, can::Bus& bus, RunnerOptions options)
    : emulator_(emulator), bus_(bus), options_(std::move(options)), wake_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (!wake_) throw std::runtime_error(can::system_error_text("eventfd", errno));
  const std::string name(bus_.name());
  if (options_.use_control_channel && name.starts_with(kVirtualScheme)) connect_control(name);
  thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
}

EmulatorRunner::~EmulatorRunner() { stop(); }

void EmulatorRunner::stop() {
  if (!thread_.joinable()) return;
  thread_.request_stop();
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t ignored = ::write(wake_.get(), &one, sizeof one);
  thread_.join();
}

std::string EmulatorRunner::end_reason() const { return finished_.load() ? end_reason_ : std::string(); }

void EmulatorRunner::message(std::string_view text) const {
  if (options_.on_message) options_.on_message(text);
}

void EmulatorRunner::connect_control(const std::string& bus_name) {
  const std::string path = can::control_socket_path(bus_name.substr(kVirtualScheme.size()));
  int error = 0;
  try {
    can::FileDescriptor socket = can::connect_seqpacket(can::unix_socket_address(path, bus_name), error);
    if (!socket) {
      message("control channel " + path + ": " + can::system_error_text("connect", error) + "; runtime faults off");
      return;
    }
    ::send(socket.get(), kListenCommand.data(), kListenCommand.size(), MSG_NOSIGNAL);
    pollfd fd{socket.get(), POLLIN, 0};
    std::array<char, kMaxControlLine> reply{};
    if (::poll(&fd, 1, kListenReplyTimeoutMs) == 1) {
      const ssize_t size = ::recv(socket.get(), reply.data(), reply.size(), MSG_DONTWAIT);
      const std::string_view text(reply.data(), size > 0 ? static_cast<std::size_t>(size) : 0);
      if (text.starts_with("ok")) {
        control_ = std::move(socket);
        return;
      }
      message("control channel " + path + ": the hub answered '" + std::string(text) +
              "' to 'listen'; runtime faults off");
      return;
    }
    message("control channel " + path + ": no answer to 'listen'; runtime faults off");
  } catch (const std::exception& error_text) {
    message(std::string("control channel: ") + error_text.what() + "; runtime faults off");
  }
}

void EmulatorRunner::serve_control() {
  std::array<char, kMaxControlLine> line{};
  for (;;) {
    const ssize_t size = ::recv(control_.get(), line.data(), line.size(), MSG_DONTWAIT);
    if (size == 0 || (size < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      message("control channel closed by the hub; runtime faults off");
      control_.reset();
      return;
    }
    if (size < 0) return;
    ++control_lines_;
    std::string_view text(line.data(), static_cast<std::size_t>(size));
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.remove_suffix(1);
    if (!text.starts_with(kFaultVerb)) {
      message("control: ignored '" + std::string(text) + "' (the emulator takes 'fault SPEC')");
      continue;
    }
    std::string_view spec_text = text.substr(kFaultVerb.size());
    while (!spec_text.empty() && spec_text.front() == ' ') spec_text.remove_prefix(1);
    try {
      const FaultSpec spec = parse_fault_spec(spec_text);
      emulator_.inject(spec);
      message("control: fault " + spec.text + " accepted");
    } catch (const FaultSpecError& error) {
      message(std::string("control: ") + error.what());
    }
  }
}

namespace {

// The runner's sink: frames collect in a list, and flush() sends them on the spot.
class SendingSink final : public FrameSink {
 public:
  SendingSink(FrameList& list, const std::function<void()>& flush) : list_(list), flush_(flush) {}
  void send(const can::CanFrame& frame) override { list_.send(frame); }
  void flush() override { flush_(); }

 private:
  FrameList& list_;
  const std::function<void()>& flush_;
};

}  // namespace

bool EmulatorRunner::answers_syncs(int axis) const noexcept {
  return axis >= 0 && axis < kAxisCount && answering_[static_cast<std::size_t>(axis)].load(std::memory_order_relaxed);
}

void EmulatorRunner::publish_answering() {
  for (int i = 0; i < kAxisCount; ++i) {
    const EmulatedDrive& drive = emulator_.drive(i);
    const bool answering = !drive.silent() && !drive.bus_off() && drive.nmt_state() == canopen::NmtState::operational;
    answering_[static_cast<std::size_t>(i)].store(answering, std::memory_order_relaxed);
  }
}

void EmulatorRunner::run(std::stop_token stop) {
  if (options_.realtime_priority) {
    sched_param param{};
    param.sched_priority = *options_.realtime_priority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (error != 0) message("the emulator thread runs without real-time priority: SCHED_FIFO " +
                            std::to_string(*options_.realtime_priority) + " refused (" + can::system_error_text("pthread_setschedparam", error) + ")");
  }
  FrameList out;
  can::FixedRing<can::CanFrame> pending(kPendingFrames);
  const bool lockstep = emulator_.lockstep();
  const auto report = [this](const EmulatorEvent& event) {
    if (options_.on_event) options_.on_event(event);
  };
  bool bus_gone = false;
  // Sends what waits, in order; stops at the first frame the bus cannot take now.
  const std::function<void()> flush = [&] {
    for (const can::CanFrame& frame : out.frames()) {
      if (pending.full()) {
        ++frames_refused_;  // beyond the ring: lost, counted
        continue;
      }
      pending.push(frame);
    }
    out.clear();
    while (!pending.empty()) {
      const can::SendResult result = bus_.send(pending.front());
      if (result.status == can::SendStatus::would_block) return;
      if (result.status == can::SendStatus::link_down) {
        bus_gone = true;
        return;
      }
      if (result.ok()) {
        ++frames_sent_;
      } else {
        ++frames_refused_;
      }
      pending.pop();
    }
  };

  SendingSink sink(out, flush);
  emulator_.start(lockstep ? nanoseconds::zero() : steady_now(), out);
  flush();
  emulator_.drain_events(report);
  publish_answering();

  std::array<pollfd, 3> fds{};
  while (!stop.stop_requested() && !bus_gone) {
    fds[kPollWake] = {wake_.get(), POLLIN, 0};
    fds[kPollBus] = {bus_.poll_fd(), static_cast<short>(POLLIN | (pending.empty() ? 0 : POLLOUT)), 0};
    fds[kPollControl] = {control_ ? control_.get() : -1, POLLIN, 0};
    int timeout_ms = -1;
    if (!lockstep) {
      if (const auto deadline = emulator_.next_deadline()) {
        const nanoseconds left = *deadline - steady_now();
        // Rounded up: waking early would only poll again.
        timeout_ms = left <= nanoseconds::zero() ? 0 : static_cast<int>((left.count() + 999'999) / 1'000'000);
      }
    }
    const int ready = ::poll(fds.data(), fds.size(), timeout_ms);
    if (ready < 0 && errno != EINTR) {
      end_reason_ = can::system_error_text("poll", errno);
      break;
    }
    if (ready > 0 && (fds[kPollWake].revents & POLLIN) != 0) break;
    if (ready > 0 && (fds[kPollBus].revents & POLLOUT) != 0) flush();
    if (ready > 0 && (fds[kPollBus].revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
      can::CanFrame frame;
      for (;;) {
        const can::ReceiveResult result = bus_.receive(frame, nanoseconds::zero());
        if (result.status == can::ReceiveStatus::timed_out) break;
        if (!result.ok()) {
          bus_gone = true;
          end_reason_ = std::string("the bus ") + std::string(bus_.name()) + " went away (" +
                        std::string(can::to_string(result.status)) + ")";
          break;
        }
        ++frames_received_;
        emulator_.on_frame(frame, lockstep ? nanoseconds::zero() : steady_now(), sink);
        // Lockstep: virtual time moves with each SYNC, so what is due (heartbeats, the consumers'
        // checks, timed faults) is looked at after every frame. Only after a drained batch, a fast
        // master's next SYNCs (sent as soon as this SYNC's TPDOs are out) would be taken first, and the
        // heartbeats would slip by as many periods as the thread happened to read: run-dependent.
        if (lockstep) emulator_.on_time(nanoseconds::zero(), sink);
        if (out.size() > FrameList::kCapacity / 2) flush();
      }
    }
    if (ready > 0 && control_ && (fds[kPollControl].revents & (POLLIN | POLLHUP | POLLERR)) != 0) serve_control();
    emulator_.on_time(lockstep ? nanoseconds::zero() : steady_now(), sink);
    flush();
    emulator_.drain_events(report);
    publish_answering();
    if (const auto stall = emulator_.take_stall()) {
      // A rehearsed starved host: the thread does not run, but a stop still ends the wait.
      pollfd wake{wake_.get(), POLLIN, 0};
      (void)::poll(&wake, 1, static_cast<int>(stall->count()));
    }
  }
  for (auto& answering : answering_) answering.store(false, std::memory_order_relaxed);
  if (bus_gone && end_reason_.empty()) end_reason_ = std::string("the bus ") + std::string(bus_.name()) + " went away";
  if (!end_reason_.empty()) message(end_reason_);
  finished_.store(true);
}

}  // namespace legbench::emulator
