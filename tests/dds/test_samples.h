#pragma once
// Deterministic samples for the DDS tests, and exact field-by-field comparison.
// Both ends of a test build the expected sample from the same few numbers, so a
// receiver can check every field that crossed the wire bit for bit.
#include <cstddef>
#include <cstdint>
#include <string>

#include "coilsim/msg/coil_state.h"
#include "coilsim/msg/command.h"
#include "coilsim/msg/scene.h"

namespace coilsim::test {

// A helical coil of `node_count` nodes; every field depends on `step`.
msg::CoilState MakeTestState(const std::string& session, size_t node_count, uint64_t step);

// A closed-ended cylinder-like wall mesh with 2 * around * (rings - 1)
// triangles (25 x 21 -> 1000 triangles, 525 vertices), plus two coils.
msg::Scene MakeTestScene(const std::string& session, int around = 25, int rings = 21);

// The command the DDS peer sends back for a received state: sequence number =
// state step, value = deployed length, tip pose = last node's pose. `state_ok`
// says whether the peer found the state identical to MakeTestState's.
msg::Command MakeEchoCommand(const msg::CoilState& state, bool state_ok);
inline constexpr const char* kPeerClientIdStateOk = "dds-peer:state-ok";
inline constexpr const char* kPeerClientIdStateBad = "dds-peer:state-mismatch";

// The differences between two samples (empty when every field is identical;
// doubles compared with ==). At most a few differences are listed.
std::string DiffStates(const msg::CoilState& expected, const msg::CoilState& actual);
std::string DiffScenes(const msg::Scene& expected, const msg::Scene& actual);
std::string DiffCommands(const msg::Command& expected, const msg::Command& actual);

}  // namespace coilsim::test
