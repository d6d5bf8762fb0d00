#include <legbench/drivers/canopen/cob_id.h>

#include <array>
#include <ostream>
#include <string>

namespace legbench::canopen {

namespace {

struct FunctionCode {
  std::uint32_t base;
  CobFunction function;
};

// Node-addressed services of the pre-defined connection set, by function code (CiA 301 pre-defined connection set).
constexpr std::array<FunctionCode, 12> kNodeFunctions{{
    {kCobIdEmcyBase, CobFunction::emcy},
    {kCobIdTpdo1Base, CobFunction::tpdo1},
    {kCobIdRpdo1Base, CobFunction::rpdo1},
    {kCobIdTpdo2Base, CobFunction::tpdo2},
    {kCobIdRpdo2Base, CobFunction::rpdo2},
    {kCobIdTpdo3Base, CobFunction::tpdo3},
    {kCobIdRpdo3Base, CobFunction::rpdo3},
    {kCobIdTpdo4Base, CobFunction::tpdo4},
    {kCobIdRpdo4Base, CobFunction::rpdo4},
    {kCobIdSdoTxBase, CobFunction::sdo_tx},
    {kCobIdSdoRxBase, CobFunction::sdo_rx},
    {kCobIdNmtErrorControlBase, CobFunction::nmt_error_control},
}};

constexpr std::array<CobFunction, 4> kTpdoFunctions{CobFunction::tpdo1, CobFunction::tpdo2, CobFunction::tpdo3,
                                                    CobFunction::tpdo4};
constexpr std::array<CobFunction, 4> kRpdoFunctions{CobFunction::rpdo1, CobFunction::rpdo2, CobFunction::rpdo3,
                                                    CobFunction::rpdo4};

CobFunction pdo_function(const std::array<CobFunction, 4>& functions, unsigned pdo_number, const char* what) {
  if (pdo_number < 1 || pdo_number > functions.size()) {
    throw std::invalid_argument(std::string("the pre-defined connection set has ") + what + "1..4, not " + what +
                                std::to_string(pdo_number));
  }
  return functions[pdo_number - 1];
}

}  // namespace

std::ostream& operator<<(std::ostream& out, NodeId node) { return out << "node " << unsigned{node.value()}; }

std::string_view to_string(CobFunction function) {
  switch (function) {
    case CobFunction::nmt: return "NMT";
    case CobFunction::sync: return "SYNC";
    case CobFunction::time: return "TIME";
    case CobFunction::emcy: return "EMCY";
    case CobFunction::tpdo1: return "TPDO1";
    case CobFunction::tpdo2: return "TPDO2";
    case CobFunction::tpdo3: return "TPDO3";
    case CobFunction::tpdo4: return "TPDO4";
    case CobFunction::rpdo1: return "RPDO1";
    case CobFunction::rpdo2: return "RPDO2";
    case CobFunction::rpdo3: return "RPDO3";
    case CobFunction::rpdo4: return "RPDO4";
    case CobFunction::sdo_tx: return "SDO tx (server to client)";
    case CobFunction::sdo_rx: return "SDO rx (client to server)";
    case CobFunction::nmt_error_control: return "NMT error control";
    case CobFunction::unknown: return "unknown";
  }
  return "unknown";
}

std::uint32_t cob_id(CobFunction function, NodeId node) {
  switch (function) {
    case CobFunction::nmt: return kCobIdNmt;
    case CobFunction::sync: return kCobIdSync;
    case CobFunction::time: return kCobIdTime;
    case CobFunction::unknown: break;
    default:
      for (const FunctionCode& code : kNodeFunctions) {
        if (code.function == function) return code.base + node.value();
      }
  }
  throw std::invalid_argument("cob_id(): CobFunction::unknown has no COB-ID");
}

CobFunction tpdo_function(unsigned pdo_number) { return pdo_function(kTpdoFunctions, pdo_number, "TPDO"); }
CobFunction rpdo_function(unsigned pdo_number) { return pdo_function(kRpdoFunctions, pdo_number, "RPDO"); }

CobIdInfo classify(std::uint32_t standard_id) {
  if (standard_id > can::kStandardIdMask) return {};
  if (standard_id == kCobIdNmt) return {CobFunction::nmt, 0};
  if (standard_id == kCobIdSync) return {CobFunction::sync, 0};
  if (standard_id == kCobIdTime) return {CobFunction::time, 0};
  const std::uint32_t base = standard_id & ~kNodeIdMask;
  const auto node = static_cast<std::uint8_t>(standard_id & kNodeIdMask);
  if (!is_valid_node_id(node)) return {};
  for (const FunctionCode& code : kNodeFunctions) {
    if (code.base == base) return {code.function, node};
  }
  return {};
}

CobIdInfo classify(const CanFrame& frame) {
  const bool classic = frame.kind() == can::FrameKind::data || frame.kind() == can::FrameKind::remote;
  if (!classic || frame.is_extended()) return {};
  return classify(frame.id());
}

}  // namespace legbench::canopen
