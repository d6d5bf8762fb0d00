#pragma once
// The service's messages (idl/legbench.idl: RunRequest, RunCancel, RunReply, BenchStatus) as plain C++
// values: what `legbench serve`, `submit` and `status` exchange, without Cyclone in the headers.

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace legbench::service {

struct RunRequestMessage {
  std::string request_id;
  std::string requester;
  std::string scenario_name;
  std::string scenario_yaml;
  std::uint32_t cycles = 0;
  bool lockstep = false;
  std::vector<std::string> faults;
  std::string plant_yaml;
};

struct RunCancelMessage {
  std::string request_id;
  std::string requester;
};

enum class ReplyKind : std::uint8_t { accepted, refused, started, finished };
const char* to_string(ReplyKind kind);

struct RunReplyMessage {
  std::string request_id;
  ReplyKind kind = ReplyKind::accepted;
  std::uint32_t queue_position = 0;
  std::string reason;
  std::string run_id;
  std::string run_folder;
  std::string verdict;
  std::int32_t exit_code = 0;
  std::string summary_text;
};

struct DriveWatchState {
  std::string joint;
  std::uint16_t node = 0;
  bool seen = false;
  std::string nmt_state;
  std::string cia402_state;
  std::uint16_t last_emcy_code = 0;
  std::string last_emcy;
  double temperature_C = std::nan("");
  double heartbeat_age_s = std::nan("");
};

struct QueuedRequestState {
  std::string request_id;
  std::string requester;
  std::string scenario;
  std::string state;  // waiting, armed?, armed
};

struct BenchStatusMessage {
  std::string bench;
  std::string state;  // starting, idle, running, fault, stopping
  std::string run_id;
  std::string detail;
  bool insecure = false;
  std::string bus;
  std::string bus_state;
  double bus_load = 0.0;
  std::int32_t tx_error_count = -1;  // -1: no error frame has said
  std::int32_t rx_error_count = -1;
  std::array<DriveWatchState, 3> drives{};
  std::vector<QueuedRequestState> queue;
  std::int64_t wall_time_ns = 0;
  std::uint64_t runs_done = 0;
};

// Bounds of what a request may carry (a service reads requests from anyone the domain lets in).
inline constexpr std::size_t kMaxScenarioBytes = 1 << 20;
inline constexpr std::size_t kMaxPlantBytes = 64 << 10;
inline constexpr std::size_t kMaxFaults = 16;
inline constexpr std::size_t kMaxIdBytes = 200;

}  // namespace legbench::service
