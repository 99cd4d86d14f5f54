// Events (DESIGN.md section 2): everything that happens in a behavior is reported to its observers
// — entered, exited, outcome taken, outcome requested/withdrawn, held, pause, lock, autonomy,
// command feedback, log lines with severity — with the state's path, id, outcome and time.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;
using namespace std::chrono_literals;

namespace {

using Lines = std::vector<std::string>;

Hooks chatty() {
  return {.execute =
              [](Context& ctx) {
                ctx.log(Severity::warning, "battery at 20%");
                return ctx.outcome("done");
              },
          .on_enter = [](Context& ctx) { ctx.log(Severity::debug, "starting"); }};
}

}  // namespace

TEST(Events, AWholeRunIsReportedInOrderWithPathsIdsOutcomesAndTimes) {
  Harness h;
  h.start(StateMachineBuilder()
              .outcomes({"finished", "failed"})
              .add("a", h.probe("A", Scripted::spec_with({"fail", "done"}), chatty()), {},
                   {.transitions = {{"done", "finished"}, {"fail", "failed"}}, .autonomy = {{"done", Autonomy::full}}})
              .build(),
          {.name = "patrol"});
  h.tick();
  h.send(command::Confirm{});
  h.tick();
  EXPECT_EQ(h.rec.lines(), (Lines{"started", "entered /", "log debug /a: starting", "entered /a",
                                  "log warning /a: battery at 20%", "requested /a done", "feedback confirm #1 accepted",
                                  "exited /a done", "exited / finished", "finished finished"}));
  const auto& e = h.rec.events;
  EXPECT_EQ(e[0].message, "patrol");  // behavior_started names the behavior
  EXPECT_EQ(e[0].time, 0ms);
  EXPECT_EQ(e[3].state, state_id_of("/a"));
  EXPECT_EQ(e[5].outcome, 1);
  EXPECT_EQ(e[5].outcome_name, "done");
  EXPECT_EQ(e[5].autonomy, Autonomy::full);
  EXPECT_EQ(e[5].time, 0ms);
  EXPECT_EQ(e[6].command, 1u);
  EXPECT_TRUE(e[6].accepted);
  EXPECT_EQ(e[6].message, "done");
  EXPECT_EQ(e[6].time, 100ms);
  EXPECT_EQ(e[7].outcome, 1);
  EXPECT_EQ(e[7].time, 100ms);
  EXPECT_EQ(e[8].state, state_id_of("/"));
  EXPECT_EQ(e[8].outcome, 0);
  EXPECT_EQ(e[9].kind, EventKind::behavior_finished);
  EXPECT_EQ(e[9].outcome, 0);
  EXPECT_EQ(e[9].outcome_name, "finished");
  EXPECT_EQ(e[9].state, 0u);
}

TEST(Events, LogLinesCarrySeverityAndTheState) {
  Harness h;
  h.start(
      StateMachineBuilder()
          .outcomes({"finished"})
          .add("a", h.probe("A", Scripted::spec_with({"done"}), chatty()), {}, {.transitions = {{"done", "finished"}}})
          .build());
  h.tick();
  h.behavior->log(Severity::info, "", "operator joined");
  const auto logs = h.rec.of(EventKind::log);
  ASSERT_EQ(logs.size(), 3u);
  EXPECT_EQ(logs[0].severity, Severity::debug);
  EXPECT_EQ(logs[1].severity, Severity::warning);
  EXPECT_EQ(logs[1].path, "/a");
  EXPECT_EQ(logs[1].state, state_id_of("/a"));
  EXPECT_EQ(logs[1].message, "battery at 20%");
  EXPECT_EQ(logs[2].path, "");
  EXPECT_EQ(logs[2].state, 0u);
  EXPECT_EQ(describe(logs[2]), "log info : operator joined");
}

TEST(Events, HeldLockedPausedAndAutonomyEvents) {
  Harness h;
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("a", h.scripted("A", {"done"}, {"", "done"}), {}, {.transitions = {{"done", "finished"}}})
              .build());
  h.tick();
  h.send(command::Lock{""});
  h.send(command::SetAutonomy{Autonomy::low});
  h.tick();
  h.send(command::Pause{});
  h.send(command::Resume{});
  h.send(command::Unlock{""});
  h.tick();
  EXPECT_EQ(
      h.rec.lines(3),
      (Lines{"locked /a", "feedback lock #1 accepted", "autonomy low", "feedback autonomy #2 accepted", "held /a done",
             "paused", "feedback pause #3 accepted", "resumed", "feedback resume #4 accepted", "unlocked /a",
             "feedback unlock #5 accepted", "exited /a done", "exited / finished", "finished finished"}));
  const auto held = h.rec.of(EventKind::outcome_held);
  ASSERT_EQ(held.size(), 1u);
  EXPECT_EQ(held[0].outcome, 0);
  EXPECT_EQ(held[0].outcome_name, "done");
  EXPECT_EQ(h.rec.of(EventKind::autonomy_changed).at(0).autonomy, Autonomy::low);
}

TEST(Events, ARefusalCarriesTheReasonAndTheCommandsName) {
  Harness h;
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("a", h.scripted("A", {"done"}, {""}), {}, {.transitions = {{"done", "finished"}}})
              .build());
  h.tick();
  h.behavior->submit({42, command::Lock{"/x"}});
  h.tick();
  const Recorded* fb = h.rec.last_feedback();
  ASSERT_NE(fb, nullptr);
  EXPECT_EQ(fb->command, 42u);
  EXPECT_FALSE(fb->accepted);
  EXPECT_EQ(fb->outcome_name, "lock");
  EXPECT_EQ(fb->message, "there is no state at '/x'");
  EXPECT_EQ(fb->path, "");
}

TEST(Events, EveryObserverGetsEveryEventAndARemovedOneNoMore) {
  Harness h;
  Recorder second;
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("a", h.scripted("A", {"done"}, {"", "", "done"}), {}, {.transitions = {{"done", "finished"}}})
              .build());
  h.behavior->add_observer(second);
  h.tick();
  EXPECT_EQ(second.lines(), h.rec.lines(1));  // second joined after "started"
  h.behavior->remove_observer(second);
  h.ticks(2);
  EXPECT_EQ(second.lines(), (Lines{"entered /", "entered /a"}));
  EXPECT_EQ(h.rec.lines().back(), "finished finished");
}

TEST(Events, ALeaveWithoutOutcomeReportsNoOutcome) {
  Harness h;
  auto sub = StateMachineBuilder()
                 .outcomes({"out"})
                 .add("x", h.scripted("X", {"done"}, {""}), {}, {.transitions = {{"done", "out"}}})
                 .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}})
              .build());
  h.tick();
  h.send(command::Force{.outcome = "out", .path = "/sub"});
  h.tick();
  const auto exits = h.rec.of(EventKind::exited);
  ASSERT_EQ(exits.size(), 3u);
  EXPECT_EQ(exits[0].path, "/sub/x");
  EXPECT_EQ(exits[0].outcome, -1);
  EXPECT_EQ(exits[0].outcome_name, "");
  EXPECT_EQ(exits[1].outcome, 0);
}

TEST(Events, KindsSeveritiesAndStatusesHaveNames) {
  const std::vector<std::pair<EventKind, std::string>> kinds{{EventKind::behavior_started, "behavior_started"},
                                                             {EventKind::behavior_finished, "behavior_finished"},
                                                             {EventKind::behavior_failed, "behavior_failed"},
                                                             {EventKind::behavior_preempted, "behavior_preempted"},
                                                             {EventKind::entered, "entered"},
                                                             {EventKind::exited, "exited"},
                                                             {EventKind::outcome_requested, "outcome_requested"},
                                                             {EventKind::request_withdrawn, "request_withdrawn"},
                                                             {EventKind::outcome_held, "outcome_held"},
                                                             {EventKind::paused, "paused"},
                                                             {EventKind::resumed, "resumed"},
                                                             {EventKind::locked, "locked"},
                                                             {EventKind::unlocked, "unlocked"},
                                                             {EventKind::autonomy_changed, "autonomy_changed"},
                                                             {EventKind::feedback, "feedback"},
                                                             {EventKind::log, "log"},
                                                             {EventKind::input_requested, "input_requested"},
                                                             {EventKind::telemetry, "telemetry"}};
  for (const auto& [kind, name] : kinds) EXPECT_EQ(to_string(kind), name);
  EXPECT_EQ(to_string(Severity::debug), "debug");
  EXPECT_EQ(to_string(Severity::error), "error");
  EXPECT_EQ(to_string(BehaviorStatus::idle), "idle");
  EXPECT_EQ(to_string(BehaviorStatus::preempted), "preempted");
  EXPECT_EQ(to_string(NodeKind::concurrency), "concurrency");
}

TEST(Events, OutcomesTravelAsIndices) {
  constexpr Outcome none = Outcome::none();
  constexpr Outcome preempted = Outcome::preempted();
  constexpr Outcome second{1};
  static_assert(!none.has_value() && !none.is_preempted() && none.wire_index() == -1);
  static_assert(preempted.has_value() && preempted.is_preempted() && preempted.wire_index() == -1);
  static_assert(second.has_value() && !second.is_preempted() && second.index() == 1 && second.wire_index() == 1);
  static_assert(Outcome{} == Outcome::none() && Outcome{1} != Outcome{2});
  EXPECT_FALSE(static_cast<bool>(none));
  EXPECT_TRUE(static_cast<bool>(second));
}
