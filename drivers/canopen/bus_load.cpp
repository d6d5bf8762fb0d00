#include <legbench/drivers/canopen/bus_load.h>

#include <algorithm>
#include <array>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <span>
#include <stdexcept>
#include <utility>

#include <legbench/drivers/can/bit_timing.h>
#include <legbench/drivers/canopen/emcy.h>

namespace legbench::canopen {

namespace {

using std::chrono::nanoseconds;

constexpr double kNanosecondsPerSecond = 1e9;
constexpr std::uint64_t kNanosecondsPerSecondInt = 1'000'000'000;
constexpr unsigned kMaxPdoFunctionNumber = 4;  // PDOs of the pre-defined connection set
constexpr std::size_t kHeartbeatBytes = 1;
constexpr std::size_t kEmcyBytes = kEmcyLength;
constexpr std::size_t kSdoBytes = 8;  // CiA 301: every SDO frame has 8 data bytes
constexpr std::uint8_t kMaxSyncStart = 240;

[[gnu::format(printf, 1, 2)]] std::string format(const char* pattern, ...) {
  std::array<char, 256> buffer{};
  va_list args;
  va_start(args, pattern);
  const int written = std::vsnprintf(buffer.data(), buffer.size(), pattern, args);
  va_end(args);
  if (written < 0) return {};
  return {buffer.data(), std::min(static_cast<std::size_t>(written), buffer.size() - 1)};
}

std::string percent(double fraction) { return format("%.2f %%", fraction * 100.0); }

[[noreturn]] void refuse(const std::string& what) { throw std::invalid_argument("calculate_bus_load: " + what); }

std::string node_name(NodeId node) { return "node " + std::to_string(node.value()); }

std::string id_text(std::uint32_t id, bool extended) { return format(extended ? "%08Xh" : "%03Xh", id); }

// A frame source with what the schedule needs besides its row.
struct Source {
  BusLoadRow row;
  std::uint32_t key = 0;                // arbitration key (bit_timing.h): smaller wins
  unsigned every_n = 0;                 // synchronous: every Nth SYNC (the SYNC itself: 1)
  std::optional<unsigned> sync_start;   // synchronous with a fixed phase
  nanoseconds min_interval{0};          // asynchronous, bounded by an interval
  std::uint32_t per_second = 0;         // asynchronous, given as a rate (SDO)
};

Source make_source(std::string frame, std::string kind, LoadSource source, std::optional<NodeId> node,
                   std::uint32_t can_id, bool extended, std::size_t data_bytes) {
  if (data_bytes > can::kClassicMaxLength) {
    refuse(frame + ": " + std::to_string(data_bytes) + " data bytes, a classic frame carries at most 8");
  }
  const std::uint32_t id_mask = extended ? can::kExtendedIdMask : can::kStandardIdMask;
  if (can_id > id_mask) {
    refuse(frame + ": identifier " + format("%Xh", can_id) + " does not fit " + (extended ? "29" : "11") + " bits");
  }
  const std::array<std::uint8_t, can::kClassicMaxLength> zeros{};
  const can::CanFrame representative = can::CanFrame::data(
      can_id, extended ? IdFormat::extended : IdFormat::standard, std::span(zeros.data(), data_bytes));
  Source out;
  out.row.frame = std::move(frame);
  out.row.kind = std::move(kind);
  out.row.source = source;
  out.row.node = node;
  out.row.can_id = can_id;
  out.row.extended = extended;
  out.row.data_bytes = data_bytes;
  out.row.bits_per_frame = can::worst_case_frame_bits(representative).total();
  out.key = can::arbitration_key(representative);
  return out;
}

void check_period(const std::string& what, nanoseconds period) {
  if (period.count() < 0) refuse(what + " is negative (" + std::to_string(period.count()) + " ns)");
}

PdoCobId default_pdo_cob_id(const PdoLoad& pdo, NodeId node, const std::string& name) {
  if (pdo.number > kMaxPdoFunctionNumber) {
    refuse(name + ": PDOs above 4 have no pre-defined COB-ID; give one");
  }
  const CobFunction function =
      pdo.direction == PdoDirection::transmit ? tpdo_function(pdo.number) : rpdo_function(pdo.number);
  return PdoCobId{.can_id = cob_id(function, node)};
}

// Adds a node's PDO; nothing for a PDO that is switched off.
void add_pdo(std::vector<Source>& sources, const BusLoadConfig& config, NodeId node, const PdoLoad& pdo) {
  const bool transmit = pdo.direction == PdoDirection::transmit;
  const std::string kind = !pdo.name.empty() ? pdo.name : (transmit ? "TPDO" : "RPDO") + std::to_string(pdo.number);
  const std::string name = kind + " " + node_name(node);
  if (pdo.number < kMinPdoNumber || pdo.number > kMaxPdoNumber) {
    refuse(name + ": PDO numbers run 1..512");
  }
  const PdoCobId cob = pdo.cob_id ? *pdo.cob_id : default_pdo_cob_id(pdo, node, name);
  if (!cob.valid) return;
  Source source = make_source(name, kind, transmit ? LoadSource::tpdo : LoadSource::rpdo, node, cob.can_id,
                              cob.extended, pdo.data_bytes);
  source.row.pdo_number = pdo.number;
  if (const auto* sync = std::get_if<SyncEvery>(&pdo.transmission)) {
    if (sync->every_n < kPdoSynchronousCyclicMin || sync->every_n > kPdoSynchronousCyclicMax) {
      refuse(name + ": synchronous every " + std::to_string(sync->every_n) + "th SYNC, N runs 1..240");
    }
    if (config.sync_period.count() == 0) refuse(name + ": synchronous, but there is no SYNC (sync_period 0)");
    source.row.synchronous = true;
    source.every_n = sync->every_n;
    if (sync->sync_start) {
      const unsigned start = *sync->sync_start;
      if (start < kSyncCounterMin || start > kMaxSyncStart) {
        refuse(name + ": SYNC start value " + std::to_string(start) + ", it runs 1..240");
      }
      const unsigned overflow = config.sync_counter_overflow;
      if (overflow != kSyncNoCounter && start > overflow) {
        refuse(name + ": SYNC start value " + std::to_string(start) + " above the counter overflow value " +
               std::to_string(overflow) + ": the PDO would never be sent");
      }
      // The phase is fixed only if the counter's wrap keeps it: N divides the overflow value.
      if (overflow != kSyncNoCounter && overflow % sync->every_n == 0) source.sync_start = start;
    }
  } else {
    const auto& event = std::get<EventDriven>(pdo.transmission);
    check_period(name + " inhibit time", event.inhibit_time);
    check_period(name + " event timer", event.event_timer);
    source.min_interval = event.inhibit_time.count() > 0 ? event.inhibit_time : event.event_timer;
    if (source.min_interval.count() == 0) {
      refuse(name + ": event-driven with neither inhibit time nor event timer: its rate has no bound");
    }
  }
  sources.push_back(std::move(source));
}

// Frames of an asynchronous source that can fall into one window of length `window`.
std::uint32_t frames_in_window(const Source& source, nanoseconds window) {
  if (source.min_interval.count() > 0) {
    return static_cast<std::uint32_t>((window.count() + source.min_interval.count() - 1) / source.min_interval.count());
  }
  // ceil(per_second * window / 1 s) without overflow.
  const auto ns = static_cast<std::uint64_t>(window.count());
  const std::uint64_t whole = ns / kNanosecondsPerSecondInt * source.per_second;
  const std::uint64_t part = (ns % kNanosecondsPerSecondInt * source.per_second + kNanosecondsPerSecondInt - 1) /
                             kNanosecondsPerSecondInt;
  return static_cast<std::uint32_t>(whole + part);
}

bool due_in_cycle(const Source& source, unsigned counter, unsigned overflow) {
  if (!source.sync_start) return true;  // phase unknown: assume the worst, every such PDO in the cycle
  return (counter + overflow - *source.sync_start) % source.every_n == 0;
}

struct CycleFigures {
  std::uint64_t burst = 0;
  std::uint64_t interference = 0;
  std::uint64_t blocking = 0;
  std::uint64_t completion() const { return burst + interference + blocking; }
};

CycleFigures cycle_figures(const std::vector<Source>& sources, unsigned counter, unsigned overflow,
                           nanoseconds period) {
  CycleFigures figures;
  std::uint32_t last_key = 0;
  for (const Source& source : sources) {
    if (!source.row.synchronous || !due_in_cycle(source, counter, overflow)) continue;
    figures.burst += source.row.bits_per_frame;
    last_key = std::max(last_key, source.key);
  }
  for (const Source& source : sources) {
    if (source.row.synchronous) continue;
    if (source.key < last_key) {
      figures.interference += std::uint64_t{frames_in_window(source, period)} * source.row.bits_per_frame;
    } else {
      figures.blocking = std::max<std::uint64_t>(figures.blocking, source.row.bits_per_frame);
    }
  }
  return figures;
}

// Marks every row with its part in the cycle `counter`.
void mark_cycle(std::vector<Source>& sources, unsigned counter, unsigned overflow, nanoseconds period) {
  std::uint32_t last_key = 0;
  for (Source& source : sources) {
    if (!source.row.synchronous) continue;
    const bool due = due_in_cycle(source, counter, overflow);
    source.row.cycle_role = due ? CycleRole::burst : CycleRole::idle;
    source.row.frames_in_worst_cycle = due ? 1 : 0;
    if (due) last_key = std::max(last_key, source.key);
  }
  for (Source& source : sources) {
    if (source.row.synchronous) continue;
    const bool interferes = source.key < last_key;
    source.row.cycle_role = interferes ? CycleRole::interference : CycleRole::blocking;
    source.row.frames_in_worst_cycle = interferes ? frames_in_window(source, period) : 0;
  }
}

void check_unique_identifiers(const std::vector<Source>& sources) {
  std::map<std::pair<bool, std::uint32_t>, const std::string*> seen;
  for (const Source& source : sources) {
    if (source.row.source == LoadSource::sdo) continue;  // an allowance over several channels
    const auto [where, fresh] = seen.emplace(std::pair{source.row.extended, source.row.can_id}, &source.row.frame);
    if (!fresh) {
      refuse("identifier " + id_text(source.row.can_id, source.row.extended) + " is used by both " + *where->second +
             " and " + source.row.frame);
    }
  }
}

// ---- explain() ---------------------------------------------------------------------------------

struct Group {
  std::string kind;
  std::size_t count = 0;
  double bits_per_s = 0;
  std::uint64_t cycle_bits = 0;
};

std::string group_name(const Group& group) {
  return group.count > 1 ? group.kind + " x" + std::to_string(group.count) : group.kind;
}

// Rows by kind, costliest first (first appearance breaks ties).
std::vector<Group> groups_by_cost(const std::vector<BusLoadRow>& rows) {
  std::vector<Group> groups;
  for (const BusLoadRow& row : rows) {
    auto found = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return g.kind == row.kind; });
    if (found == groups.end()) {
      groups.push_back({row.kind});
      found = groups.end() - 1;
    }
    ++found->count;
    found->bits_per_s += row.bits_per_s;
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const Group& a, const Group& b) { return a.bits_per_s > b.bits_per_s; });
  return groups;
}

// Frames of one role in the worst cycle, by kind: "SYNC 55, RPDO1 x3 405".
std::string cycle_breakdown(const std::vector<BusLoadRow>& rows, CycleRole role) {
  std::vector<Group> groups;
  for (const BusLoadRow& row : rows) {
    if (row.cycle_role != role || row.frames_in_worst_cycle == 0) continue;
    auto found = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return g.kind == row.kind; });
    if (found == groups.end()) {
      groups.push_back({row.kind});
      found = groups.end() - 1;
    }
    found->count += row.frames_in_worst_cycle;
    found->cycle_bits += std::uint64_t{row.frames_in_worst_cycle} * row.bits_per_frame;
  }
  std::string text;
  for (const Group& group : groups) {
    if (!text.empty()) text += ", ";
    text += group_name(group) + " " + std::to_string(group.cycle_bits);
  }
  return text;
}

std::string costliest(const std::vector<BusLoadRow>& rows, double bitrate, std::size_t limit) {
  std::string text;
  std::size_t listed = 0;
  for (const Group& group : groups_by_cost(rows)) {
    if (listed++ == limit) break;
    if (!text.empty()) text += ", ";
    text += group_name(group) + format(" %.0f bits/s (", group.bits_per_s) + percent(group.bits_per_s / bitrate) + ")";
  }
  return text;
}

std::string role_text(const BusLoadRow& row) {
  switch (row.cycle_role) {
    case CycleRole::burst: return "burst";
    case CycleRole::idle: return "not due";
    case CycleRole::interference: return "interferes x" + std::to_string(row.frames_in_worst_cycle);
    case CycleRole::blocking: return "may block";
  }
  return {};
}

std::string duration_text(nanoseconds period) {
  if (period.count() % 1'000'000 == 0) return std::to_string(period.count() / 1'000'000) + " ms";
  if (period.count() % 1'000 == 0) return std::to_string(period.count() / 1'000) + " us";
  return std::to_string(period.count()) + " ns";
}

}  // namespace

std::optional<PdoTransmission> worst_case_transmission(const PdoCommunication& communication) {
  const std::uint8_t type = communication.transmission_type;
  if (type == kPdoSynchronousAcyclic) return SyncEvery{1};
  if (type >= kPdoSynchronousCyclicMin && type <= kPdoSynchronousCyclicMax) return SyncEvery{type};
  if (!is_event_driven(type)) return std::nullopt;
  constexpr auto kInhibitUnit = std::chrono::microseconds(100);
  EventDriven event;
  if (communication.inhibit_time_100us) event.inhibit_time = *communication.inhibit_time_100us * kInhibitUnit;
  if (communication.event_timer_ms) event.event_timer = std::chrono::milliseconds(*communication.event_timer_ms);
  return event;
}

BusLoadReport calculate_bus_load(const BusLoadConfig& config) {
  if (config.bitrate_bps == 0) refuse("bit rate 0");
  check_period("SYNC period", config.sync_period);
  check_period("master heartbeat period", config.master_heartbeat_period);
  if (!is_valid_sync_overflow(config.sync_counter_overflow)) {
    refuse("SYNC counter overflow value " + std::to_string(config.sync_counter_overflow) + ", it is 0 or 2..240");
  }
  const bool counter = config.sync_counter_overflow != kSyncNoCounter;

  std::vector<Source> sources;
  if (config.sync_period.count() > 0) {
    Source sync = make_source(counter ? "SYNC (counter)" : "SYNC", "SYNC", LoadSource::sync, std::nullopt,
                              config.sync_cob_id, false, counter ? kSyncCounterLength : 0);
    sync.row.synchronous = true;
    sync.every_n = 1;
    sources.push_back(std::move(sync));
  }
  std::vector<std::uint8_t> node_ids;
  for (const NodeLoad& node : config.nodes) {
    if (std::find(node_ids.begin(), node_ids.end(), node.node.value()) != node_ids.end()) {
      refuse(node_name(node.node) + " is configured twice");
    }
    node_ids.push_back(node.node.value());
    for (const PdoLoad& pdo : node.pdos) add_pdo(sources, config, node.node, pdo);
    check_period(node_name(node.node) + " heartbeat period", node.heartbeat_period);
    if (node.heartbeat_period.count() > 0) {
      Source heartbeat = make_source("heartbeat " + node_name(node.node), "heartbeat", LoadSource::heartbeat, node.node,
                                     cob_id(CobFunction::nmt_error_control, node.node), false, kHeartbeatBytes);
      heartbeat.min_interval = node.heartbeat_period;
      sources.push_back(std::move(heartbeat));
    }
    check_period(node_name(node.node) + " EMCY interval", node.emcy_min_interval);
    if (node.emcy_min_interval.count() > 0) {
      Source emcy = make_source("EMCY " + node_name(node.node), "EMCY", LoadSource::emcy, node.node,
                                cob_id(CobFunction::emcy, node.node), false, kEmcyBytes);
      emcy.min_interval = node.emcy_min_interval;
      sources.push_back(std::move(emcy));
    }
  }
  if (config.master_heartbeat_period.count() > 0) {
    Source heartbeat = make_source("heartbeat master", "heartbeat", LoadSource::heartbeat, config.master_node,
                                   cob_id(CobFunction::nmt_error_control, config.master_node), false, kHeartbeatBytes);
    heartbeat.min_interval = config.master_heartbeat_period;
    sources.push_back(std::move(heartbeat));
  }
  if (config.sdo_frames_per_s > 0) {
    // The highest-priority identifier the allowance can use: 580h + the smallest node-id.
    const std::uint8_t lowest = node_ids.empty() ? 1 : *std::min_element(node_ids.begin(), node_ids.end());
    Source sdo = make_source("SDO allowance", "SDO", LoadSource::sdo, std::nullopt, kCobIdSdoTxBase + lowest, false,
                             kSdoBytes);
    sdo.per_second = config.sdo_frames_per_s;
    sources.push_back(std::move(sdo));
  }
  check_unique_identifiers(sources);

  BusLoadReport report;
  report.bitrate_bps = config.bitrate_bps;
  report.sync_period = config.sync_period;
  const double bitrate = config.bitrate_bps;
  for (Source& source : sources) {
    BusLoadRow& row = source.row;
    if (row.synchronous) {
      row.frames_per_s = kNanosecondsPerSecond / static_cast<double>(config.sync_period.count()) / source.every_n;
    } else if (source.min_interval.count() > 0) {
      row.frames_per_s = kNanosecondsPerSecond / static_cast<double>(source.min_interval.count());
    } else {
      row.frames_per_s = source.per_second;
    }
    row.bits_per_s = row.frames_per_s * row.bits_per_frame;
    row.bus_share = row.bits_per_s / bitrate;
    report.total_frames_per_s += row.frames_per_s;
    report.total_bits_per_s += row.bits_per_s;
  }
  report.load_fraction = report.total_bits_per_s / bitrate;

  if (config.sync_period.count() > 0) {
    const unsigned overflow = config.sync_counter_overflow;
    const bool phased = std::any_of(sources.begin(), sources.end(), [](const Source& s) { return s.sync_start; });
    // With fixed phases, every counter value; otherwise one cycle stands for all (counter 0).
    const unsigned first = phased ? kSyncCounterMin : 0;
    const unsigned last = phased ? overflow : 0;
    unsigned worst_counter = first;
    CycleFigures worst = cycle_figures(sources, first, overflow, config.sync_period);
    for (unsigned c = first + 1; c <= last; ++c) {
      const CycleFigures figures = cycle_figures(sources, c, overflow, config.sync_period);
      if (figures.completion() > worst.completion() ||
          (figures.completion() == worst.completion() && figures.burst > worst.burst)) {
        worst = figures;
        worst_counter = c;
      }
    }
    mark_cycle(sources, worst_counter, overflow, config.sync_period);
    report.cycle_capacity_bits = bitrate * static_cast<double>(config.sync_period.count()) / kNanosecondsPerSecond;
    report.worst_cycle_bits = worst.burst;
    report.worst_cycle_fraction = static_cast<double>(worst.burst) / report.cycle_capacity_bits;
    report.cycle_interference_bits = worst.interference;
    report.cycle_blocking_bits = worst.blocking;
    report.worst_cycle_completion_bits = worst.completion();
    report.worst_cycle_completion_fraction =
        static_cast<double>(worst.completion()) / report.cycle_capacity_bits;
    report.worst_cycle_counter = static_cast<std::uint8_t>(worst_counter);
  }

  report.rows.reserve(sources.size());
  for (Source& source : sources) report.rows.push_back(std::move(source.row));
  return report;
}

bool BusLoadReport::within(double load_budget, double cycle_budget) const {
  return load_fraction <= load_budget && worst_cycle_completion_fraction <= cycle_budget;
}

std::string BusLoadReport::explain() const {
  const double bitrate = bitrate_bps;
  std::string text = format("CANopen bus load, worst case, at %.0f kbit/s", bitrate / 1000.0);
  text += sync_period.count() > 0 ? ", SYNC every " + duration_text(sync_period) : ", no SYNC";
  text += " (bits per frame: worst-case bit stuffing, 3-bit intermission included)\n";
  text += format("%-22s %9s %5s %10s %10s %10s %8s  %s\n", "frame", "COB-ID", "bytes", "bits/frame", "frames/s",
                 "bits/s", "bus", "in the worst SYNC cycle");
  std::vector<const BusLoadRow*> by_cost;
  for (const BusLoadRow& row : rows) by_cost.push_back(&row);
  std::stable_sort(by_cost.begin(), by_cost.end(),
                   [](const BusLoadRow* a, const BusLoadRow* b) { return a->bits_per_s > b->bits_per_s; });
  for (const BusLoadRow* row : by_cost) {
    text += format("%-22s %9s %5zu %10u %10.1f %10.0f %8s  %s\n", row->frame.c_str(),
                   id_text(row->can_id, row->extended).c_str(), row->data_bytes, row->bits_per_frame, row->frames_per_s,
                   row->bits_per_s, percent(row->bus_share).c_str(), role_text(*row).c_str());
  }
  text += format("%-22s %9s %5s %10s %10.1f %10.0f %8s\n", "total", "", "", "", total_frames_per_s, total_bits_per_s,
                 percent(load_fraction).c_str());
  text += "costliest: " + costliest(rows, bitrate, rows.size()) + "\n";
  if (sync_period.count() > 0) {
    text += "worst SYNC cycle";
    if (worst_cycle_counter != 0) text += " (counter " + std::to_string(worst_cycle_counter) + ")";
    text += format(": %.0f bit times; burst %llu bits (", cycle_capacity_bits,
                   static_cast<unsigned long long>(worst_cycle_bits)) +
            percent(worst_cycle_fraction) + ": " + cycle_breakdown(rows, CycleRole::burst) + ")";
    text += format(" + interference %llu", static_cast<unsigned long long>(cycle_interference_bits));
    const std::string interference = cycle_breakdown(rows, CycleRole::interference);
    if (!interference.empty()) text += " (" + interference + ")";
    text += format(" + blocking %llu", static_cast<unsigned long long>(cycle_blocking_bits));
    const BusLoadRow* blocker = nullptr;
    for (const BusLoadRow& row : rows) {
      if (row.cycle_role == CycleRole::blocking && (!blocker || row.bits_per_frame > blocker->bits_per_frame)) {
        blocker = &row;
      }
    }
    if (blocker) text += " (one " + blocker->kind + ")";
    text += format(" = %llu bits (", static_cast<unsigned long long>(worst_cycle_completion_bits)) +
            percent(worst_cycle_completion_fraction) + ")\n";
  }
  return text;
}

std::string BusLoadReport::explain(double budget_fraction) const { return explain(budget_fraction, budget_fraction); }

std::string BusLoadReport::explain(double load_budget, double cycle_budget) const {
  const std::string budget = load_budget == cycle_budget
                                 ? "the bus-load budget of " + percent(load_budget)
                                 : "the bus-load budget of " + percent(load_budget) + " (load) and " +
                                       percent(cycle_budget) + " (SYNC cycle)";
  std::string verdict;
  const bool load_over = load_fraction > load_budget;
  const bool cycle_over = worst_cycle_completion_fraction > cycle_budget;
  if (!load_over && !cycle_over) {
    verdict = "within " + budget + ": load " + percent(load_fraction);
    if (sync_period.count() > 0) verdict += ", worst SYNC cycle " + percent(worst_cycle_completion_fraction);
  } else {
    verdict = "refused: over " + budget + ":";
    if (load_over) verdict += " load " + percent(load_fraction) + " > " + percent(load_budget) + ";";
    if (cycle_over) {
      verdict += " worst SYNC cycle " + percent(worst_cycle_completion_fraction) + " of " +
                 duration_text(sync_period) + " > " + percent(cycle_budget) + " (burst " +
                 cycle_breakdown(rows, CycleRole::burst) + ");";
    }
    verdict += " costliest: " + costliest(rows, bitrate_bps, 3);
  }
  return verdict + "\n" + explain();
}

BusLoadConfig legbench_default_config(const std::vector<NodeId>& node_ids, nanoseconds sync_period,
                                      unsigned tpdo2_every_n) {
  if (tpdo2_every_n < kPdoSynchronousCyclicMin || tpdo2_every_n > kPdoSynchronousCyclicMax) {
    throw std::invalid_argument("legbench_default_config: TPDO2 every " + std::to_string(tpdo2_every_n) +
                                "th SYNC, N runs 1..240");
  }
  BusLoadConfig config;
  config.bitrate_bps = kDefaultBitrate;
  config.sync_period = sync_period;
  config.sync_counter_overflow = kSyncNoCounter;
  config.master_heartbeat_period = kDefaultHeartbeatPeriod;
  for (const NodeId node : node_ids) {
    config.nodes.push_back({
        .node = node,
        .pdos = {{.direction = PdoDirection::receive, .number = 1, .data_bytes = 8, .transmission = SyncEvery{1}},
                 {.direction = PdoDirection::transmit, .number = 1, .data_bytes = 8, .transmission = SyncEvery{1}},
                 {.direction = PdoDirection::transmit, .number = 2, .data_bytes = 8,
                  .transmission = SyncEvery{tpdo2_every_n}}},
        .heartbeat_period = kDefaultHeartbeatPeriod,
    });
  }
  return config;
}

}  // namespace legbench::canopen
