#pragma once
// Names of the IDL enumerators, for printing (text and JSON use the same names).
#include "coilsim/msg/command.h"
#include "coilsim/msg/event.h"
#include "coilsim/msg/scene.h"

namespace coilsim::cli {

const char* CommandKindName(msg::CommandKind kind);  // e.g. "COMMAND_PUSH_SPEED"
const char* EventReasonName(msg::EventReason reason);  // e.g. "REASON_OUT_OF_RANGE"
const char* CoilShapeName(msg::CoilShape shape);  // e.g. "COIL_SHAPE_HELICAL"

}  // namespace coilsim::cli
