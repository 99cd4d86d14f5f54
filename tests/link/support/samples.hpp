#pragma once
// One message of every type, with fields that differ from their defaults, for round trips and
// for the decoders' fuzz loops.

#include <vector>

#include "tandem/link/message.hpp"

namespace tandem::link::testing {

inline std::vector<Message> samples() {
  using namespace tandem::command;
  const Value document = {{"name", "patrol"}, {"states", {{{"name", "go"}, {"class", "Wait"}}}}};
  const Value patch = Value::array({{{"op", "replace"}, {"path", "/states/0/class"}, {"value", "Log"}}});
  return {
      Hello{protocol_version, "0123456789abcdef0123", "tandem op", Encoding::json},
      Start{7, "patrol", "sha256:abcd", Patch{patch}, {{"speed", 0.5}}, {{"target", "checkpoint 2"}}, Autonomy::low},
      Start{8, "patrol", "", Document{document}, Value::object(), Value::object(), std::nullopt},
      Start{9, "patrol", "sha256:beef", std::monostate{}, Value::object(), Value::object(), Autonomy::full},
      SetAutonomy{10, {Autonomy::high}},
      Confirm{11, {"/patrol/go", "done"}},
      Force{12, {"failed", "/patrol/go"}},
      Lock{13, {"/patrol"}},
      Unlock{14, {"/patrol"}},
      Pause{15, {}},
      Resume{16, {}},
      Repeat{17, {"/patrol/go"}},
      Preempt{18, {}},
      SetBreakpoint{19, {"/patrol/go", false}},
      AnswerInput{20, {"/patrol/ask", {{"x", 1}, {"y", 2.5}}}},
      Attach{21},
      Sync{22},
      StructureRequest{23},
      UserdataRequest{24, "/patrol/go", "target"},
      Switch{25, 0xdeadbeefu, Patch{patch}, "sha256:cafe"},
      Switch{26, 3, Document{document}, ""},
      Welcome{protocol_version, Role::supervisor, "rescue-1", 42},
      Refusal{RefusalCode::token, "unknown token"},
      Status{StatusKind::failed, 5, "patrol", "/patrol/go: motor stalled", 7},
      Status{StatusKind::started, 5, "patrol", "", 7, Autonomy::low},
      Heartbeat{0xfedcba98u, 0x12345678u, Autonomy::high},
      Transition{0x89abcdefu, 2},
      Entered{state_id_of("/patrol/go")},
      OutcomeRequest{state_id_of("/patrol/go"), 1, Autonomy::full},
      RequestWithdrawn{state_id_of("/patrol/go")},
      OutcomeHeld{state_id_of("/patrol/go"), 0},
      CommandFeedback{12, false, "refused: no such outcome", FeedbackCode::rejected},
      CommandFeedback{7, false, "version mismatch: send the whole document", FeedbackCode::version},
      CommandFeedback::accept(13, "/patrol"),
      LogLine{Severity::warning, state_id_of("/patrol/go"), "path blocked"},
      InputRequest{state_id_of("/patrol/ask"), {{"prompt", "where to?"}}},
      Structure{23, 5, document},
      UserdataValue{24, "/patrol/go", "target", true, "checkpoint 2"},
      UserdataValue{27, "/patrol/go", "missing", false, nullptr},
      Locked{state_id_of("/patrol")},
      Unlocked{state_id_of("/patrol")},
      Paused{},
      Resumed{},
      AutonomyChanged{Autonomy::low},
      Snapshot{21, 5, "patrol", "sha256:abcd", Autonomy::high, true, {1, 2, 0xffffffffu}, {2}},
      Telemetry{"sim/robot", Value{{"time", 12.5}, {"x", 3.2}, {"at", nullptr}, {"path", {"n3", "n4"}}}},
  };
}

}  // namespace tandem::link::testing
