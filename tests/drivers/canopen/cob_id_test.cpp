// COB-IDs of the pre-defined connection set: every function code and node-id maps to its
// identifier and back, and everything outside the set is "unknown".

#include <legbench/drivers/canopen/cob_id.h>

#include <gtest/gtest.h>

#include <array>

namespace legbench::canopen {
namespace {

static_assert(NodeId{1}.value() == 1);
static_assert(NodeId{127}.value() == 127);
static_assert(!NodeId::from(0).has_value());
static_assert(!NodeId::from(128).has_value());

TEST(NodeId, OnlyOneTo127AreNodeIds) {
  for (unsigned value = 0; value < 256; ++value) {
    EXPECT_EQ(NodeId::from(value).has_value(), value >= 1 && value <= 127) << value;
    EXPECT_EQ(is_valid_node_id(value), value >= 1 && value <= 127) << value;
  }
  EXPECT_EQ(NodeId::from(42)->value(), 42);
}

TEST(CobId, FunctionCodesAreThoseOfCia301) {
  const NodeId node = 5;
  EXPECT_EQ(cob_id(CobFunction::nmt, node), 0x000u);
  EXPECT_EQ(cob_id(CobFunction::sync, node), 0x080u);
  EXPECT_EQ(cob_id(CobFunction::time, node), 0x100u);
  EXPECT_EQ(cob_id(CobFunction::emcy, node), 0x085u);
  EXPECT_EQ(cob_id(CobFunction::tpdo1, node), 0x185u);
  EXPECT_EQ(cob_id(CobFunction::rpdo1, node), 0x205u);
  EXPECT_EQ(cob_id(CobFunction::tpdo2, node), 0x285u);
  EXPECT_EQ(cob_id(CobFunction::rpdo2, node), 0x305u);
  EXPECT_EQ(cob_id(CobFunction::tpdo3, node), 0x385u);
  EXPECT_EQ(cob_id(CobFunction::rpdo3, node), 0x405u);
  EXPECT_EQ(cob_id(CobFunction::tpdo4, node), 0x485u);
  EXPECT_EQ(cob_id(CobFunction::rpdo4, node), 0x505u);
  EXPECT_EQ(cob_id(CobFunction::sdo_tx, node), 0x585u);
  EXPECT_EQ(cob_id(CobFunction::sdo_rx, node), 0x605u);
  EXPECT_EQ(cob_id(CobFunction::nmt_error_control, node), 0x705u);
  EXPECT_THROW((void)cob_id(CobFunction::unknown, node), std::invalid_argument);
}

TEST(CobId, EveryNodeFunctionRoundTripsThroughClassify) {
  constexpr std::array kNodeFunctions{CobFunction::emcy,   CobFunction::tpdo1,  CobFunction::tpdo2,
                                      CobFunction::tpdo3,  CobFunction::tpdo4,  CobFunction::rpdo1,
                                      CobFunction::rpdo2,  CobFunction::rpdo3,  CobFunction::rpdo4,
                                      CobFunction::sdo_tx, CobFunction::sdo_rx, CobFunction::nmt_error_control};
  for (unsigned n = 1; n <= 127; ++n) {
    const NodeId node = *NodeId::from(n);
    for (const CobFunction function : kNodeFunctions) {
      const std::uint32_t id = cob_id(function, node);
      EXPECT_EQ(classify(id), (CobIdInfo{function, node.value()})) << to_string(function) << " node " << n;
      EXPECT_EQ(classify(CanFrame::data(id, IdFormat::standard, {})), (CobIdInfo{function, node.value()}));
    }
  }
}

TEST(CobId, BroadcastObjectsCarryNoNode) {
  EXPECT_EQ(classify(0x000), (CobIdInfo{CobFunction::nmt, 0}));
  EXPECT_EQ(classify(0x080), (CobIdInfo{CobFunction::sync, 0}));
  EXPECT_EQ(classify(0x100), (CobIdInfo{CobFunction::time, 0}));
  EXPECT_TRUE(is_broadcast(CobFunction::sync));
  EXPECT_FALSE(is_broadcast(CobFunction::emcy));
}

TEST(CobId, IdentifiersOutsideThePredefinedSetAreUnknown) {
  // node-id 0 of a node service, the gaps after NMT and TIME, LSS (7E4h/7E5h), beyond 7FFh
  for (const std::uint32_t id : {0x001u, 0x07Fu, 0x101u, 0x17Fu, 0x180u, 0x200u, 0x580u, 0x600u, 0x700u, 0x780u, 0x7E4u,
                                 0x7E5u, 0x7FFu, 0x800u, 0x1FFFFFFFu}) {
    EXPECT_EQ(classify(id).function, CobFunction::unknown) << std::hex << id;
  }
  // Every 11-bit identifier classifies to something, and node services always name a valid node.
  for (std::uint32_t id = 0; id <= 0x7FF; ++id) {
    const CobIdInfo info = classify(id);
    if (info.function == CobFunction::unknown || is_broadcast(info.function)) {
      EXPECT_EQ(info.node, 0) << id;
    } else {
      EXPECT_TRUE(is_valid_node_id(info.node)) << id;
      EXPECT_EQ(cob_id(info.function, *NodeId::from(info.node)), id);
    }
  }
}

TEST(CobId, OnlyClassicElevenBitFramesAreClassified) {
  EXPECT_EQ(classify(CanFrame::remote(0x705, IdFormat::standard, 1)),
            (CobIdInfo{CobFunction::nmt_error_control, 5}));  // node guarding request
  EXPECT_EQ(classify(CanFrame::data(0x181, IdFormat::extended, {1})).function, CobFunction::unknown);
  EXPECT_EQ(classify(CanFrame::fd(0x181, IdFormat::standard, {1})).function, CobFunction::unknown);
  EXPECT_EQ(classify(CanFrame::error(can::ErrorClass::bus_off)).function, CobFunction::unknown);
}

TEST(CobId, PdoFunctionsByNumber) {
  EXPECT_EQ(tpdo_function(1), CobFunction::tpdo1);
  EXPECT_EQ(tpdo_function(4), CobFunction::tpdo4);
  EXPECT_EQ(rpdo_function(2), CobFunction::rpdo2);
  EXPECT_THROW((void)tpdo_function(0), std::invalid_argument);
  EXPECT_THROW((void)rpdo_function(5), std::invalid_argument);
}

}  // namespace
}  // namespace legbench::canopen
