// Failure (DESIGN.md section 3): an exception in a state fails the behavior with a message naming
// the state's path; the engine stays ready for the next behavior. Nothing a behavior does can take
// the engine down.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

using Lines = std::vector<std::string>;

struct Boom {
  bool in_start = false, in_enter = false, in_execute = false, in_exit = false, in_stop = false;
  bool odd = false;  ///< throw something that is not a std::exception
};

Hooks throwing(const Boom& b) {
  const auto raise = [odd = b.odd](const char* where) {
    if (odd) throw 42;
    throw std::runtime_error(std::string("boom in ") + where);
  };
  Hooks h;
  if (b.in_start) h.on_start = [raise](Context&) { raise("on_start"); };
  if (b.in_enter) h.on_enter = [raise](Context&) { raise("on_enter"); };
  h.execute = [raise, b](Context& ctx) {
    if (b.in_execute) raise("execute");
    return ctx.outcome("done");
  };
  if (b.in_exit) h.on_exit = [raise](Context&) { raise("on_exit"); };
  if (b.in_stop) h.on_stop = [raise](Context&) { raise("on_stop"); };
  return h;
}

/// root: first -> sub(x = the throwing state) -> finished
std::unique_ptr<StateMachine> with_bad_state(Harness& h, const Boom& b) {
  auto sub =
      StateMachineBuilder()
          .outcomes({"out"})
          .add("x", h.probe("X", Scripted::spec_with({"done"}), throwing(b)), {}, {.transitions = {{"done", "out"}}})
          .build();
  return StateMachineBuilder()
      .outcomes({"finished"})
      .add("first", h.scripted("First", {"done"}, {"done"}), {}, {.transitions = {{"done", "sub"}}})
      .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}})
      .build();
}

}  // namespace

TEST(Failure, AThrowingExecuteFailsTheBehaviorNamingTheStatesPath) {
  Harness h;
  h.start(with_bad_state(h, {.in_execute = true}));
  h.tick();
  const std::size_t m = h.rec.mark();
  const std::size_t c = h.log->size();
  EXPECT_EQ(h.tick(), BehaviorStatus::failed);
  EXPECT_EQ(h.behavior->failure_path(), "/sub/x");
  EXPECT_EQ(h.behavior->failure(), "/sub/x: boom in execute");
  EXPECT_EQ(h.behavior->outcome(), "");
  // no on_exit for anyone: every state gets on_stop
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_enter X", "execute X", "on_stop First", "on_stop X"}));
  EXPECT_EQ(h.rec.lines(m), (Lines{"entered /sub", "entered /sub/x", "failed /sub/x"}));
  const auto failed = h.rec.of(EventKind::behavior_failed);
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0].message, "/sub/x: boom in execute");
  EXPECT_EQ(failed[0].state, state_id_of("/sub/x"));
  EXPECT_EQ(failed[0].severity, Severity::error);
  EXPECT_EQ(h.tick(), BehaviorStatus::failed);  // a failed behavior is not ticked again
  EXPECT_EQ(count(*h.log, "execute X"), 1u);
}

TEST(Failure, AThrowingOnEnterOrOnExitFailsLikewise) {
  {
    Harness h;
    h.start(with_bad_state(h, {.in_enter = true}));
    EXPECT_EQ(h.ticks(2), BehaviorStatus::failed);
    EXPECT_EQ(h.behavior->failure(), "/sub/x: boom in on_enter");
    EXPECT_EQ(count(*h.log, "execute X"), 0u);
  }
  {
    Harness h;
    h.start(with_bad_state(h, {.in_exit = true}));
    EXPECT_EQ(h.ticks(2), BehaviorStatus::failed);
    EXPECT_EQ(h.behavior->failure(), "/sub/x: boom in on_exit");
    EXPECT_EQ(count(*h.log, "on_stop X"), 1u);
  }
}

TEST(Failure, AThrowingOnStartFailsTheStartAndStopsEveryState) {
  Harness h;
  h.start(with_bad_state(h, {.in_start = true}));
  EXPECT_EQ(h.behavior->status(), BehaviorStatus::failed);
  EXPECT_EQ(h.behavior->failure_path(), "/sub/x");
  EXPECT_EQ(h.behavior->failure(), "/sub/x: on_start failed: boom in on_start");
  EXPECT_EQ(*h.log, (CallLog{"on_start First", "on_start X", "on_stop First", "on_stop X"}));
  EXPECT_EQ(h.rec.lines(), (Lines{"failed /sub/x"}));  // never reported as started
  EXPECT_EQ(h.tick(), BehaviorStatus::failed);
}

TEST(Failure, AThrowingOnStopIsLoggedAndTheOtherStatesStillStop) {
  Harness h;
  h.start(with_bad_state(h, {.in_stop = true}));
  EXPECT_EQ(h.ticks(2), BehaviorStatus::finished);
  EXPECT_EQ(h.rec.lines_of({EventKind::log}), (Lines{"log error /sub/x: on_stop failed: boom in on_stop"}));
  EXPECT_EQ(since(*h.log, h.log->size() - 2), (CallLog{"on_stop First", "on_stop X"}));
}

TEST(Failure, SomethingThatIsNotAStdExceptionFailsTheBehaviorToo) {
  {
    Harness h;
    h.start(with_bad_state(h, {.in_execute = true, .odd = true}));
    EXPECT_EQ(h.ticks(2), BehaviorStatus::failed);
    EXPECT_EQ(h.behavior->failure_path(), "/sub/x");
    EXPECT_EQ(h.behavior->failure(), "/sub/x: threw something that is not a std::exception");
  }
  {
    Harness h;
    h.start(with_bad_state(h, {.in_start = true, .odd = true}));
    EXPECT_EQ(h.behavior->status(), BehaviorStatus::failed);
    EXPECT_EQ(h.behavior->failure(), "/sub/x: on_start failed: threw something that is not a std::exception");
  }
  {
    Harness h;
    h.start(with_bad_state(h, {.in_stop = true, .odd = true}));
    EXPECT_EQ(h.ticks(2), BehaviorStatus::finished);
    EXPECT_EQ(h.rec.lines_of({EventKind::log}),
              (Lines{"log error /sub/x: on_stop failed: threw something that is not a std::exception"}));
  }
}

TEST(Failure, AThrowingStateInAConcurrencyFailsTheBehaviorAndStopsItsSiblings) {
  Harness h;
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("p", h.scripted("P", {"ok"}, {""}))
               .add("bad", h.probe("Bad", Scripted::spec_with({"ok"}), {.execute = [](Context& ctx) -> Outcome {
                                     if (ctx.now() > Time::zero()) throw RuntimeError(ctx.path(), "sensor lost");
                                     return Outcome::none();
                                   }}))
               .add("q", h.scripted("Q", {"ok"}, {""}))
               .condition("done", {{"p", "ok"}, {"bad", "ok"}, {"q", "ok"}})
               .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("c", std::move(c), {.transitions = {{"done", "finished"}}})
              .build());
  h.tick();
  const std::size_t c0 = h.log->size();
  EXPECT_EQ(h.tick(), BehaviorStatus::failed);
  EXPECT_EQ(h.behavior->failure_path(), "/c/bad");
  EXPECT_EQ(h.behavior->failure(), "/c/bad: sensor lost");
  // q was not ticked after the throw; nobody got on_exit; everybody got on_stop
  EXPECT_EQ(since(*h.log, c0), (CallLog{"execute P", "execute Bad", "on_stop P", "on_stop Bad", "on_stop Q"}));
}

TEST(Failure, ANewBehaviorRunsFineAfterAFailedOne) {
  auto log = std::make_shared<CallLog>();
  bool fail = true;
  auto impl = Probe::implementation("S", Scripted::spec_with({"done"}), log, {.execute = [&fail](Context& ctx) {
                                      if (fail) throw std::logic_error("bad input");
                                      return ctx.outcome("done");
                                    }});
  const auto make = [&] {
    return StateMachineBuilder()
        .outcomes({"finished"})
        .add("s", impl, {}, {.transitions = {{"done", "finished"}}})
        .build();
  };
  SimulatedClock clock;
  {
    Behavior first(make(), {.name = "first"});
    EXPECT_EQ(run(first, clock), BehaviorStatus::failed);
    EXPECT_EQ(first.failure(), "/s: bad input");
  }
  fail = false;
  Recorder rec;
  Behavior second(make(), {.name = "second"});
  second.add_observer(rec);
  EXPECT_EQ(run(second, clock), BehaviorStatus::finished);
  EXPECT_EQ(second.outcome(), "finished");
  EXPECT_EQ(second.failure(), "");
  EXPECT_EQ(rec.lines().back(), "finished finished");
}

TEST(Failure, AnOutcomeIndexOutsideTheDeclarationFailsTheBehavior) {
  Harness h;
  h.start(
      StateMachineBuilder()
          .outcomes({"finished"})
          .add("a",
               h.probe("A", Scripted::spec_with({"done", "fail"}), {.execute = [](Context&) { return Outcome(5); }}),
               {}, {.transitions = {{"done", "finished"}, {"fail", "finished"}}})
          .build());
  EXPECT_EQ(h.tick(), BehaviorStatus::failed);
  EXPECT_EQ(h.behavior->failure(), "/a: execute returned outcome index 5, but 'A' declares 2 outcome(s)");
}

TEST(Failure, AnOutcomeNameTheStateDoesNotDeclareFailsTheBehavior) {
  Harness h;
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("a",
                   h.probe("A", Scripted::spec_with({"done"}),
                           {.execute = [](Context& ctx) { return ctx.outcome("finish"); }}),
                   {}, {.transitions = {{"done", "finished"}}})
              .build());
  EXPECT_EQ(h.tick(), BehaviorStatus::failed);
  EXPECT_EQ(h.behavior->failure(), "/a: has no outcome 'finish'");
}

TEST(Failure, AnEngineErrorWithoutPathGetsTheStatesPath) {
  Harness h;
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("a", h.probe("A", Scripted::spec_with({"done"}), {.execute = [](Context&) -> Outcome {
                                  throw RuntimeError("the arm is not calibrated");
                                }}),
                   {}, {.transitions = {{"done", "finished"}}})
              .build());
  EXPECT_EQ(h.tick(), BehaviorStatus::failed);
  EXPECT_EQ(h.behavior->failure_path(), "/a");
  EXPECT_EQ(h.behavior->failure(), "/a: the arm is not calibrated");
}
