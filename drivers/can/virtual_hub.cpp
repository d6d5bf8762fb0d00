#include <legbench/drivers/can/virtual_hub.h>

#include <pthread.h>
#include <sched.h>

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <variant>
#include <vector>

#include <legbench/drivers/can/bus_error.h>
#include <legbench/drivers/can/file_descriptor.h>
#include <legbench/drivers/can/fixed_ring.h>
#include <legbench/drivers/can/hub_command.h>
#include <legbench/drivers/can/hub_control.h>
#include <legbench/drivers/can/hub_faults.h>
#include <legbench/drivers/can/unix_seqpacket.h>

namespace legbench::can {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kBatch = 64;                 // packets per recvmmsg / sendmmsg
constexpr std::size_t kMaxControlConnections = 8;  // concurrent PATH.ctl clients
constexpr std::size_t kMaxCommandSize = 1024;
constexpr std::uint32_t kHubSender = 0;            // sender id of the hub's own error frames
// Receivers get a larger kernel buffer than the default, so that short bursts wait there rather
// than in the backlog (the kernel caps it at net.core.wmem_max).
constexpr int kClientSendBufferBytes = 1 << 20;
// Pacing wakes the thread at the end of each frame; the default 50 us timer slack would blur that.
constexpr unsigned long kTimerSlackNanoseconds = 1'000;

constexpr std::size_t kPollWake = 0;
constexpr std::size_t kPollListen = 1;
constexpr std::size_t kPollControlListen = 2;
constexpr std::size_t kPollFirstClient = 3;

struct QueuedFrame {
  CanFrame frame;
  Clock::time_point arrival;
  std::uint64_t arrival_order = 0;
};

struct Client {
  Client(FileDescriptor connection, std::uint32_t client_id, std::size_t queue_frames, std::uint64_t log_head)
      : socket(std::move(connection)), id(client_id), queue(queue_frames), next_delivery(log_head) {}

  FileDescriptor socket;          // invalid once the client has gone (its queue may still drain)
  std::uint32_t id;
  FixedRing<QueuedFrame> queue;   // waiting for the bus
  std::uint64_t next_delivery;    // log sequence number of the next frame to send it
  bool send_blocked = false;      // its socket buffer is full: wait for POLLOUT
  bool overflow_pending = false;  // it lost frames: send it an RX-overflow error frame first
};

// One frame as it went on the bus, already in wire form.
struct LogEntry {
  alignas(canfd_frame) std::array<std::byte, kFdWireSize> packet{};
  std::uint8_t size = 0;
  std::uint32_t sender = kHubSender;
};

struct InFlight {
  CanFrame frame;
  std::uint32_t sender;
  std::chrono::nanoseconds duration;
  Clock::time_point end;
};

template <typename... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <typename... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

void check_options(const VirtualHubOptions& options) {
  const std::string owner = "virtual:" + options.socket_path;
  if (options.bit_rates.nominal_bps == 0 || options.bit_rates.data_bps == 0) {
    throw BusError(owner + ": bit rates must be above 0");
  }
  if (options.max_clients == 0 || options.client_queue_frames == 0 || options.backlog_frames < kBatch) {
    throw BusError(owner + ": max_clients and client_queue_frames must be at least 1, backlog_frames at least " +
                   std::to_string(kBatch));
  }
}

}  // namespace

// Everything the hub thread owns. Only that thread touches it between start() and stop().
class VirtualHub::Engine {
 public:
  Engine(VirtualHubOptions options, const std::string& control_path)
      : options_(std::move(options)),
        owner_("virtual:" + options_.socket_path),
        listen_(listen_seqpacket(options_.socket_path, owner_)),
        control_listen_(listen_seqpacket(control_path, owner_)),
        wake_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)),
        log_(options_.backlog_frames) {
    if (!wake_) throw BusError(owner_ + ": " + system_error_text("eventfd", errno));
    clients_.reserve(options_.max_clients);
    controls_.reserve(kMaxControlConnections);
    poll_fds_.reserve(kPollFirstClient + options_.max_clients + kMaxControlConnections);
    const CanFrame overflow = CanFrame::error(ErrorClass::controller,
                                              ErrorDetails{.controller_status = CAN_ERR_CRTL_RX_OVERFLOW});
    overflow_packet_size_ = overflow.encode(overflow_packet_);
    epoch_ = Clock::now();
  }

  void run();
  void request_stop() {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t ignored = ::write(wake_.get(), &one, sizeof one);
  }
  HubStats snapshot(Clock::time_point now) const;
  void close_all() {
    clients_.clear();
    controls_.clear();
    listen_.reset();
    control_listen_.reset();
  }

 private:
  // The bus
  void advance_bus(Clock::time_point now);
  Client* pick_winner();
  void publish(const CanFrame& frame, std::uint32_t sender);
  void enter_bus_off(Clock::time_point now, std::optional<std::chrono::milliseconds> duration);
  void leave_bus_off(Clock::time_point now);
  std::optional<Clock::time_point> next_deadline() const;

  // Clients
  void accept_clients();
  void read_client(Client& client, Clock::time_point now);
  void admit(Client& client, CanFrame frame, Clock::time_point now);
  void flush(Client& client);
  void depart(Client& client) { client.socket.reset(); }
  void remove_finished_clients();

  // Control
  void accept_controls();
  struct ControlConnection {
    FileDescriptor socket;
    bool listener = false;  // `listen`: receives the `emulator` lines
  };
  void serve_control(ControlConnection& control, Clock::time_point now);
  std::string execute(std::string_view text, Clock::time_point now, ControlConnection& from);
  std::size_t relay_to_listeners(std::string_view text);

  VirtualHubOptions options_;
  std::string owner_;
  FileDescriptor listen_;
  FileDescriptor control_listen_;
  FileDescriptor wake_;

  std::vector<std::unique_ptr<Client>> clients_;
  std::vector<ControlConnection> controls_;
  std::vector<pollfd> poll_fds_;
  std::uint32_t next_client_id_ = kHubSender + 1;
  std::uint64_t arrival_counter_ = 0;

  std::vector<LogEntry> log_;
  std::uint64_t log_head_ = 0;  // sequence number of the next entry

  FaultRules faults_;
  std::optional<InFlight> in_flight_;
  Clock::time_point bus_free_at_{};
  bool paused_ = false;
  bool bus_off_ = false;
  std::optional<Clock::time_point> bus_off_until_;

  HubStats totals_;  // the counters; elapsed, clients, pending are filled in by snapshot()
  Clock::time_point epoch_;

  // Batch buffers for recvmmsg / sendmmsg, made once.
  std::array<std::array<std::byte, kFdWireSize>, kBatch> receive_packets_{};
  std::array<iovec, kBatch> iovecs_{};
  std::array<mmsghdr, kBatch> messages_{};
  std::array<std::uint64_t, kBatch> batch_sequences_{};
  alignas(canfd_frame) std::array<std::byte, kFdWireSize> overflow_packet_{};
  std::size_t overflow_packet_size_ = 0;
};

void VirtualHub::Engine::run() {
  ::prctl(PR_SET_TIMERSLACK, kTimerSlackNanoseconds, 0, 0, 0);
  for (;;) {
    Clock::time_point now = Clock::now();
    if (bus_off_ && bus_off_until_ && now >= *bus_off_until_) leave_bus_off(now);
    advance_bus(now);
    for (auto& client : clients_) flush(*client);
    remove_finished_clients();

    poll_fds_.clear();
    poll_fds_.push_back({wake_.get(), POLLIN, 0});
    poll_fds_.push_back({listen_.get(), POLLIN, 0});
    poll_fds_.push_back({control_listen_.get(), POLLIN, 0});
    for (const auto& client : clients_) {
      short events = 0;
      if (client->socket && !client->queue.full()) events |= POLLIN;
      if (client->socket && client->send_blocked) events |= POLLOUT;
      // A gone client stays in the set as -1 (ignored by poll) to keep indices aligned.
      poll_fds_.push_back({client->socket ? client->socket.get() : -1, events, 0});
    }
    for (const auto& control : controls_) poll_fds_.push_back({control.socket.get(), POLLIN, 0});

    timespec timeout{};
    timespec* timeout_pointer = nullptr;
    if (const auto deadline = next_deadline()) {
      const auto left = std::max<Clock::duration>(*deadline - now, Clock::duration::zero());
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      timeout.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
      timeout.tv_nsec = static_cast<long>(ns % 1'000'000'000);
      timeout_pointer = &timeout;
    }
    const int ready = ::ppoll(poll_fds_.data(), poll_fds_.size(), timeout_pointer, nullptr);
    if (ready < 0 && errno != EINTR) return;  // cannot happen with valid descriptors; stop serving
    if (ready <= 0) continue;
    if ((poll_fds_[kPollWake].revents & POLLIN) != 0) return;

    now = Clock::now();
    // Clients first (indices are only valid until clients_ changes), then new connections.
    const std::size_t client_count = clients_.size();
    for (std::size_t i = 0; i < client_count; ++i) {
      const short revents = poll_fds_[kPollFirstClient + i].revents;
      Client& client = *clients_[i];
      if (revents == 0 || !client.socket) continue;
      if ((revents & POLLOUT) != 0) client.send_blocked = false;
      if ((revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
        if (!client.queue.full()) read_client(client, now);
        // Hung up with a full queue: what is still in its socket leaves with it.
        if (client.socket && (revents & (POLLHUP | POLLERR)) != 0 && client.queue.full()) depart(client);
      }
    }
    const std::size_t control_count = controls_.size();
    for (std::size_t i = 0; i < control_count; ++i) {
      if (poll_fds_[kPollFirstClient + client_count + i].revents != 0) serve_control(controls_[i], now);
    }
    std::erase_if(controls_, [](const ControlConnection& control) { return !control.socket; });
    if ((poll_fds_[kPollListen].revents & POLLIN) != 0) accept_clients();
    if ((poll_fds_[kPollControlListen].revents & POLLIN) != 0) accept_controls();
  }
}

// ---------------------------------------------------------------------------------------- bus

void VirtualHub::Engine::advance_bus(Clock::time_point now) {
  for (;;) {
    if (in_flight_) {
      if (options_.pacing && in_flight_->end > now) return;  // still on the wire
      const InFlight done = *in_flight_;
      in_flight_.reset();
      publish(done.frame, done.sender);
      const FrameBits bits = worst_case_frame_bits(done.frame);
      ++totals_.frames;
      totals_.bits += bits.total();
      totals_.busy += done.duration;
      bus_free_at_ = done.end;
    }
    if (paused_ || bus_off_) return;
    Client* winner = pick_winner();
    if (winner == nullptr) return;
    const QueuedFrame next = winner->queue.front();
    winner->queue.pop();
    const auto duration = frame_duration(next.frame, options_.bit_rates);
    const Clock::time_point start = std::max(bus_free_at_, next.arrival);
    in_flight_ = InFlight{next.frame, winner->id, duration, start + duration};
  }
}

Client* VirtualHub::Engine::pick_winner() {
  // With pacing, only frames that were waiting when the bus became free take part: the bus frees
  // at bus_free_at_, or, if it has been idle, when the first of the waiting frames arrived.
  Clock::time_point horizon = Clock::time_point::max();
  if (options_.pacing) {
    Clock::time_point first_arrival = Clock::time_point::max();
    for (const auto& client : clients_) {
      if (!client->queue.empty()) first_arrival = std::min(first_arrival, client->queue.front().arrival);
    }
    horizon = std::max(bus_free_at_, first_arrival);
  }
  Client* winner = nullptr;
  std::uint32_t winner_key = 0;
  std::uint64_t winner_order = 0;
  for (const auto& client : clients_) {
    if (client->queue.empty()) continue;
    const QueuedFrame& head = client->queue.front();
    if (head.arrival > horizon) continue;
    const std::uint32_t key = arbitration_key(head.frame);
    if (winner == nullptr || key < winner_key || (key == winner_key && head.arrival_order < winner_order)) {
      winner = client.get();
      winner_key = key;
      winner_order = head.arrival_order;
    }
  }
  return winner;
}

void VirtualHub::Engine::publish(const CanFrame& frame, std::uint32_t sender) {
  LogEntry& entry = log_[log_head_ % log_.size()];
  entry.size = static_cast<std::uint8_t>(frame.encode(entry.packet));
  entry.sender = sender;
  ++log_head_;
  if (frame.is_error()) ++totals_.error_frames;
}

void VirtualHub::Engine::enter_bus_off(Clock::time_point now, std::optional<std::chrono::milliseconds> duration) {
  if (!bus_off_) {
    if (in_flight_) {
      ++totals_.dropped_bus_off;
      in_flight_.reset();
    }
    for (auto& client : clients_) {
      totals_.dropped_bus_off += client->queue.size();
      client->queue.clear();
    }
    publish(CanFrame::error(ErrorClass::bus_off), kHubSender);
    bus_off_ = true;
  }
  bus_off_until_ = duration ? std::optional(now + *duration) : std::nullopt;
}

void VirtualHub::Engine::leave_bus_off(Clock::time_point now) {
  bus_off_ = false;
  bus_off_until_.reset();
  bus_free_at_ = now;
  publish(CanFrame::error(ErrorClass::restarted), kHubSender);
}

std::optional<Clock::time_point> VirtualHub::Engine::next_deadline() const {
  std::optional<Clock::time_point> deadline;
  if (in_flight_ && options_.pacing) deadline = in_flight_->end;
  if (bus_off_ && bus_off_until_) deadline = deadline ? std::min(*deadline, *bus_off_until_) : *bus_off_until_;
  return deadline;
}

// ------------------------------------------------------------------------------------ clients

void VirtualHub::Engine::accept_clients() {
  for (;;) {
    FileDescriptor connection(::accept4(listen_.get(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC));
    if (!connection) return;  // EAGAIN: no more waiting (or a transient error: next round)
    if (clients_.size() >= options_.max_clients) continue;  // closed at once: the client sees EOF
    ::setsockopt(connection.get(), SOL_SOCKET, SO_SNDBUF, &kClientSendBufferBytes, sizeof kClientSendBufferBytes);
    clients_.push_back(
        std::make_unique<Client>(std::move(connection), next_client_id_++, options_.client_queue_frames, log_head_));
  }
}

void VirtualHub::Engine::read_client(Client& client, Clock::time_point now) {
  while (client.socket && !client.queue.full()) {
    const std::size_t room = std::min(kBatch, client.queue.capacity() - client.queue.size());
    for (std::size_t i = 0; i < room; ++i) {
      iovecs_[i] = {receive_packets_[i].data(), receive_packets_[i].size()};
      messages_[i] = {};
      messages_[i].msg_hdr.msg_iov = &iovecs_[i];
      messages_[i].msg_hdr.msg_iovlen = 1;
    }
    const int received = ::recvmmsg(client.socket.get(), messages_.data(), static_cast<unsigned>(room), MSG_DONTWAIT,
                                    nullptr);
    if (received < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) depart(client);
      return;
    }
    for (int i = 0; i < received; ++i) {
      const mmsghdr& message = messages_[static_cast<std::size_t>(i)];
      if (message.msg_len == 0) {  // end of file: the client closed its end
        depart(client);
        return;
      }
      std::optional<CanFrame> frame;
      if ((message.msg_hdr.msg_flags & MSG_TRUNC) == 0) {
        frame = CanFrame::try_decode(std::span<const std::byte>(receive_packets_[static_cast<std::size_t>(i)].data(),
                                                                message.msg_len));
      }
      if (!frame || frame->is_error()) {  // error frames come from the hub only
        ++totals_.rejected;
        continue;
      }
      admit(client, *frame, now);
    }
    if (static_cast<std::size_t>(received) < room) return;  // drained
  }
}

void VirtualHub::Engine::admit(Client& client, CanFrame frame, Clock::time_point now) {
  if (bus_off_) {
    ++totals_.dropped_bus_off;
    return;
  }
  switch (faults_.apply(frame)) {
    case FaultVerdict::drop: ++totals_.dropped_by_rule; return;
    case FaultVerdict::corrupted: ++totals_.corrupted; break;
    case FaultVerdict::deliver: break;
  }
  client.queue.push({frame, now, arrival_counter_++});
}

void VirtualHub::Engine::flush(Client& client) {
  while (client.socket && !client.send_blocked) {
    const std::uint64_t backlog = log_.size();
    if (log_head_ - client.next_delivery > backlog) {
      const std::uint64_t lost = log_head_ - backlog - client.next_delivery;
      totals_.dropped_slow_receiver += lost;
      client.next_delivery = log_head_ - backlog;
      client.overflow_pending = true;
    }
    if (client.overflow_pending) {
      const ssize_t sent = ::send(client.socket.get(), overflow_packet_.data(), overflow_packet_size_,
                                  MSG_DONTWAIT | MSG_NOSIGNAL);
      if (sent < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK) client.send_blocked = true;
        else if (errno != EINTR) depart(client);
        continue;
      }
      client.overflow_pending = false;
    }
    // Gather the next frames from other senders.
    std::size_t count = 0;
    std::uint64_t sequence = client.next_delivery;
    for (; sequence < log_head_ && count < kBatch; ++sequence) {
      LogEntry& entry = log_[sequence % backlog];
      if (entry.sender == client.id) continue;
      iovecs_[count] = {entry.packet.data(), entry.size};
      messages_[count] = {};
      messages_[count].msg_hdr.msg_iov = &iovecs_[count];
      messages_[count].msg_hdr.msg_iovlen = 1;
      batch_sequences_[count] = sequence;
      ++count;
    }
    if (count == 0) {
      client.next_delivery = sequence;
      if (sequence == log_head_) return;
      continue;
    }
    const int sent = ::sendmmsg(client.socket.get(), messages_.data(), static_cast<unsigned>(count),
                                MSG_DONTWAIT | MSG_NOSIGNAL);
    if (sent < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) client.send_blocked = true;
      else if (errno != EINTR) depart(client);
      continue;
    }
    if (static_cast<std::size_t>(sent) == count) {
      client.next_delivery = sequence;
    } else {
      client.next_delivery = batch_sequences_[static_cast<std::size_t>(sent)];
      client.send_blocked = true;  // the socket buffer is full; POLLOUT says when to go on
    }
  }
}

void VirtualHub::Engine::remove_finished_clients() {
  std::erase_if(clients_, [](const std::unique_ptr<Client>& client) {
    return !client->socket && client->queue.empty();
  });
}

// ------------------------------------------------------------------------------------ control

void VirtualHub::Engine::accept_controls() {
  for (;;) {
    FileDescriptor connection(::accept4(control_listen_.get(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC));
    if (!connection) return;
    if (controls_.size() >= kMaxControlConnections) {
      constexpr std::string_view kBusy = "error: too many control connections";
      ::send(connection.get(), kBusy.data(), kBusy.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
      continue;
    }
    controls_.push_back(ControlConnection{std::move(connection), false});
  }
}

void VirtualHub::Engine::serve_control(ControlConnection& control, Clock::time_point now) {
  std::array<char, kMaxCommandSize> text;
  for (;;) {
    if (!control.socket) return;
    const ssize_t size = ::recv(control.socket.get(), text.data(), text.size(), MSG_DONTWAIT);
    if (size == 0 || (size < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      control.socket.reset();  // closed; removed after the loop
      return;
    }
    if (size < 0) return;
    const std::string reply = execute(std::string_view(text.data(), static_cast<std::size_t>(size)), now, control);
    ::send(control.socket.get(), reply.data(), reply.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  }
}

std::size_t VirtualHub::Engine::relay_to_listeners(std::string_view text) {
  std::size_t relayed = 0;
  for (ControlConnection& control : controls_) {
    if (!control.listener || !control.socket) continue;
    // Non-blocking: a listener that does not read loses the line rather than stalling the bus.
    if (::send(control.socket.get(), text.data(), text.size(), MSG_DONTWAIT | MSG_NOSIGNAL) ==
        static_cast<ssize_t>(text.size())) {
      ++relayed;
    }
  }
  return relayed;
}

std::string VirtualHub::Engine::execute(std::string_view text, Clock::time_point now, ControlConnection& from) {
  try {
    const HubCommand command = parse_hub_command(text);
    return std::visit(
        Overloaded{
            [&](const DropCommand& drop) -> std::string {
              faults_.add(drop);
              return "ok";
            },
            [&](const CorruptCommand& corrupt) -> std::string {
              faults_.add(corrupt);
              return "ok";
            },
            [&](const ErrorFrameCommand& error_frame) -> std::string {
              publish(error_frame.frame, kHubSender);
              return "ok";
            },
            [&](const BusOffCommand& bus_off) -> std::string {
              enter_bus_off(now, bus_off.duration);
              return "ok";
            },
            [&](const RestartCommand&) -> std::string {
              if (!bus_off_) return "ok (the bus was not off)";
              leave_bus_off(now);
              return "ok";
            },
            [&](const PauseCommand&) -> std::string {
              paused_ = true;
              return "ok";
            },
            [&](const ResumeCommand&) -> std::string {
              paused_ = false;
              // Frames waited in their queues meanwhile; they compete as the bus frees now.
              bus_free_at_ = std::max(bus_free_at_, now);
              return "ok";
            },
            [&](const ClearCommand&) -> std::string {
              faults_.clear();
              return "ok";
            },
            [&](const StatsCommand& stats) -> std::string {
              std::string reply = "ok " + format_hub_stats(snapshot(now));
              if (stats.reset) {
                totals_ = HubStats{};
                epoch_ = now;
              }
              return reply;
            },
            [&](const HelpCommand&) -> std::string { return "ok\n" + std::string(hub_command_help()); },
            [&](const ListenCommand&) -> std::string {
              from.listener = true;
              return "ok listening";
            },
            [&](const EmulatorCommand& emulator) -> std::string {
              return "ok relayed=" + std::to_string(relay_to_listeners(emulator.text));
            },
        },
        command);
  } catch (const HubCommandError& error) {
    return std::string("error: ") + error.what();
  } catch (const FrameError& error) {
    return std::string("error: ") + error.what();
  }
}

HubStats VirtualHub::Engine::snapshot(Clock::time_point now) const {
  HubStats stats = totals_;
  stats.elapsed = std::chrono::duration_cast<std::chrono::nanoseconds>(now - epoch_);
  stats.clients = static_cast<std::uint64_t>(
      std::ranges::count_if(clients_, [](const std::unique_ptr<Client>& client) { return bool(client->socket); }));
  stats.pending = in_flight_ ? 1 : 0;
  for (const auto& client : clients_) stats.pending += client->queue.size();
  stats.bus_off = bus_off_;
  stats.paused = paused_;
  return stats;
}

// ------------------------------------------------------------------------------------ VirtualHub

VirtualHub::VirtualHub(VirtualHubOptions options)
    : socket_path_(options.socket_path),
      control_path_(control_socket_path(options.socket_path)),
      on_stop_(std::move(options.on_stop)),
      realtime_priority_(options.realtime_priority) {
  check_options(options);
  engine_ = std::make_unique<Engine>(std::move(options), control_path_);
}

VirtualHub::~VirtualHub() { stop(); }

void VirtualHub::start() {
  if (thread_.joinable() || final_stats_) return;
  thread_ = std::thread([engine = engine_.get()] { engine->run(); });
  if (realtime_priority_) {
    // The hub stands for the wire: under a loaded host it must not lag behind the nodes it carries.
    sched_param param{};
    param.sched_priority = *realtime_priority_;
    realtime_error_ = pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &param);
  }
}

HubStats VirtualHub::stop() {
  if (final_stats_) return *final_stats_;
  if (thread_.joinable()) {
    engine_->request_stop();
    thread_.join();
  }
  final_stats_ = engine_->snapshot(Clock::now());
  engine_->close_all();
  ::unlink(socket_path_.c_str());
  ::unlink(control_path_.c_str());
  if (on_stop_) on_stop_(*final_stats_);
  return *final_stats_;
}

std::string VirtualHub::command(std::string_view text) const {
  HubControl control(control_path_);
  return control.command(text);
}

HubStats VirtualHub::stats() const {
  const std::string reply = command("stats");
  if (!reply.starts_with("ok ")) throw BusError("virtual:" + socket_path_ + ": stats failed: " + reply);
  return parse_hub_stats(reply);
}

}  // namespace legbench::can
