#include "names.h"

namespace coilsim::cli {

const char* CommandKindName(msg::CommandKind kind) {
  switch (kind) {
    case msg::COMMAND_PUSH_SPEED: return "COMMAND_PUSH_SPEED";
    case msg::COMMAND_TARGET_LENGTH: return "COMMAND_TARGET_LENGTH";
    case msg::COMMAND_ROTATION_RATE: return "COMMAND_ROTATION_RATE";
    case msg::COMMAND_TIP_POSE: return "COMMAND_TIP_POSE";
    case msg::COMMAND_PAUSE: return "COMMAND_PAUSE";
    case msg::COMMAND_RESUME: return "COMMAND_RESUME";
    case msg::COMMAND_RESET: return "COMMAND_RESET";
    case msg::COMMAND_NEXT_COIL: return "COMMAND_NEXT_COIL";
    case msg::COMMAND_DETACH: return "COMMAND_DETACH";
    case msg::COMMAND_REQUEST_CONTROL: return "COMMAND_REQUEST_CONTROL";
    case msg::COMMAND_RELEASE_CONTROL: return "COMMAND_RELEASE_CONTROL";
  }
  return "COMMAND_UNKNOWN";
}

const char* EventReasonName(msg::EventReason reason) {
  switch (reason) {
    case msg::REASON_NONE: return "REASON_NONE";
    case msg::REASON_NON_FINITE: return "REASON_NON_FINITE";
    case msg::REASON_OUT_OF_RANGE: return "REASON_OUT_OF_RANGE";
    case msg::REASON_STALE_SEQUENCE: return "REASON_STALE_SEQUENCE";
    case msg::REASON_UNKNOWN_KIND: return "REASON_UNKNOWN_KIND";
    case msg::REASON_NOT_IN_CONTROL: return "REASON_NOT_IN_CONTROL";
    case msg::REASON_WRONG_SESSION: return "REASON_WRONG_SESSION";
    case msg::REASON_INVALID_STATE: return "REASON_INVALID_STATE";
    case msg::REASON_DEADMAN: return "REASON_DEADMAN";
    case msg::REASON_SIMULATION_RECOVERED: return "REASON_SIMULATION_RECOVERED";
  }
  return "REASON_UNKNOWN";
}

const char* CoilShapeName(msg::CoilShape shape) {
  switch (shape) {
    case msg::COIL_SHAPE_STRAIGHT: return "COIL_SHAPE_STRAIGHT";
    case msg::COIL_SHAPE_HELICAL: return "COIL_SHAPE_HELICAL";
    case msg::COIL_SHAPE_THREE_D: return "COIL_SHAPE_THREE_D";
  }
  return "COIL_SHAPE_UNKNOWN";
}

}  // namespace coilsim::cli
