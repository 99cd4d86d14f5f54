// Lifecycle of a state (DESIGN.md section 3): on_start/on_stop once for every state, on_enter on
// the first tick after activation, execute on every tick until an outcome is taken, on_exit when
// it is taken (a transition back to itself too).
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

/// root: a -> b -> finished; c is never reached.
std::unique_ptr<StateMachine> chain(Harness& h, std::vector<std::string> script_a = {"", "done"}) {
  return StateMachineBuilder()
      .outcomes({"finished", "other"})
      .add("a", h.scripted("A", {"done", "skip"}, std::move(script_a)), {},
           {.transitions = {{"done", "b"}, {"skip", "c"}}})
      .add("b", h.scripted("B", {"done"}, {"done"}), {}, {.transitions = {{"done", "finished"}}})
      .add("c", h.scripted("C", {"done"}, {"done"}), {}, {.transitions = {{"done", "other"}}})
      .build();
}

}  // namespace

TEST(Lifecycle, StatusAndOutcomeOfAFinishedBehavior) {
  Harness h;
  h.behavior = std::make_unique<Behavior>(chain(h));
  EXPECT_EQ(h.behavior->status(), BehaviorStatus::idle);
  EXPECT_EQ(h.behavior->outcome(), "");
  h.behavior->add_observer(h.rec);
  h.behavior->start(h.clock.now());
  EXPECT_EQ(h.behavior->status(), BehaviorStatus::running);
  EXPECT_TRUE(h.behavior->running());
  EXPECT_EQ(h.ticks(3), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->outcome(), "finished");
  EXPECT_EQ(h.behavior->failure(), "");
  EXPECT_FALSE(h.behavior->running());
}

TEST(Lifecycle, CallOrderTickByTick) {
  Harness h;
  h.start(chain(h));
  // on_start of every state, the unreachable one too, before anything is entered.
  EXPECT_EQ(*h.log, (CallLog{"on_start A", "on_start B", "on_start C"}));

  h.tick();  // a becomes active and is entered on this first tick, then executed
  EXPECT_EQ(since(*h.log, 3), (CallLog{"on_enter A", "execute A"}));

  h.tick();  // a returns done: on_exit; b is activated but not entered yet
  EXPECT_EQ(since(*h.log, 5), (CallLog{"execute A", "on_exit A"}));

  EXPECT_EQ(h.tick(), BehaviorStatus::finished);  // b entered on the next tick, ends at once
  EXPECT_EQ(since(*h.log, 7), (CallLog{"on_enter B", "execute B", "on_exit B", "on_stop A", "on_stop B", "on_stop C"}));
}

TEST(Lifecycle, EventsFollowTheCalls) {
  Harness h;
  h.start(chain(h));
  h.ticks(3);
  EXPECT_EQ(h.rec.lines(),
            (std::vector<std::string>{"started", "entered /", "entered /a", "exited /a done", "entered /b",
                                      "exited /b done", "exited / finished", "finished finished"}));
}

TEST(Lifecycle, ExecuteIsCalledOnEveryTickUntilAnOutcomeIsTaken) {
  Harness h;
  h.start(chain(h, {"", "", "", "", "done"}));
  h.ticks(5);
  EXPECT_EQ(count(*h.log, "execute A"), 5u);
  EXPECT_EQ(count(*h.log, "on_enter A"), 1u);
  EXPECT_EQ(count(*h.log, "on_exit A"), 1u);
  h.ticks(3);
  EXPECT_EQ(count(*h.log, "execute A"), 5u);  // never again once its outcome was taken
}

TEST(Lifecycle, OnStartRunsBeforeBehaviorStartedIsReported) {
  Harness h;
  std::size_t events_at_start = 99;
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("p",
                       h.probe("P", Scripted::spec_with({"done"}),
                               {.on_start = [&](Context&) { events_at_start = h.rec.events.size(); }}),
                       {}, {.transitions = {{"done", "finished"}}})
                  .build();
  h.start(std::move(root));
  EXPECT_EQ(events_at_start, 0u);
  EXPECT_EQ(h.rec.lines(), (std::vector<std::string>{"started"}));
  EXPECT_EQ(*h.log, (CallLog{"on_start P"}));  // nothing is entered before the first tick
}

TEST(Lifecycle, TransitionToItselfExitsAndEntersAgain) {
  Harness h;
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("a", h.scripted("A", {"again", "done"}, {"again", "done"}), {},
                       {.transitions = {{"again", "a"}, {"done", "finished"}}})
                  .build();
  h.start(std::move(root));
  EXPECT_EQ(h.ticks(2), BehaviorStatus::finished);
  EXPECT_EQ(*h.log, (CallLog{"on_start A", "on_enter A", "execute A", "on_exit A", "on_enter A", "execute A",
                             "on_exit A", "on_stop A"}));
  EXPECT_EQ(h.rec.trace(), (std::vector<std::string>{"entered /", "entered /a", "exited /a again", "entered /a",
                                                     "exited /a done", "exited / finished"}));
}

TEST(Lifecycle, NestedContainersAreEnteredOutsideInAndExitedInsideOut) {
  Harness h;
  auto inner = StateMachineBuilder()
                   .outcomes({"out"})
                   .add("x", h.scripted("X", {"done"}, {"done"}), {}, {.transitions = {{"done", "out"}}})
                   .build();
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("sub", std::move(inner), {.transitions = {{"out", "finished"}}})
                  .build();
  h.start(std::move(root));
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);  // everything ends at once, in one tick
  EXPECT_EQ(h.rec.trace(), (std::vector<std::string>{"entered /", "entered /sub", "entered /sub/x",
                                                     "exited /sub/x done", "exited /sub out", "exited / finished"}));
  EXPECT_EQ(*h.log, (CallLog{"on_start X", "on_enter X", "execute X", "on_exit X", "on_stop X"}));
}

TEST(Lifecycle, OnStartAndOnStopOnceForStatesOfNestedContainersNeverEntered) {
  Harness h;
  auto inner = StateMachineBuilder()
                   .outcomes({"out"})
                   .add("y", h.scripted("Y", {"done"}, {"done"}), {}, {.transitions = {{"done", "out"}}})
                   .build();
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("a", h.scripted("A", {"done", "deeper"}, {"done"}), {},
                       {.transitions = {{"done", "finished"}, {"deeper", "sub"}}})
                  .add("sub", std::move(inner), {.transitions = {{"out", "finished"}}})
                  .build();
  h.start(std::move(root));
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(*h.log,
            (CallLog{"on_start A", "on_start Y", "on_enter A", "execute A", "on_exit A", "on_stop A", "on_stop Y"}));
}

TEST(Lifecycle, OnStopOnceEvenWhenStopIsCalledAgain) {
  Harness h;
  h.start(chain(h));
  h.ticks(3);
  ASSERT_EQ(h.behavior->status(), BehaviorStatus::finished);
  h.behavior->stop();
  h.behavior->stop();
  EXPECT_EQ(count(*h.log, "on_stop A"), 1u);
  EXPECT_EQ(count(*h.log, "on_stop B"), 1u);
  EXPECT_EQ(count(*h.log, "on_stop C"), 1u);
}

TEST(Lifecycle, DestroyingARunningBehaviorStopsEveryStateOnce) {
  auto log = std::make_shared<CallLog>();
  {
    auto root =
        StateMachineBuilder()
            .outcomes({"finished"})
            .add("a", Scripted::implementation("A", {"done"}, log, {""}), {}, {.transitions = {{"done", "finished"}}})
            .build();
    Behavior b(std::move(root));
    b.start(Time::zero());
    b.tick(Time::zero());
  }
  EXPECT_EQ(*log, (CallLog{"on_start A", "on_enter A", "execute A", "on_stop A"}));
}

TEST(Lifecycle, ExplicitStopOfARunningBehaviorStopsEveryStateWithoutOnExit) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  h.behavior->stop();
  EXPECT_EQ(h.behavior->status(), BehaviorStatus::preempted);
  EXPECT_EQ(since(*h.log, 5), (CallLog{"on_stop A", "on_stop B", "on_stop C"}));
  EXPECT_EQ(h.tick(), BehaviorStatus::preempted);  // a stopped behavior is not ticked any more
  EXPECT_EQ(count(*h.log, "execute A"), 1u);
}

TEST(Lifecycle, StartingTwiceIsAMistake) {
  Harness h;
  h.start(chain(h));
  try {
    h.behavior->start(h.clock.now());
    FAIL() << "a second start was accepted";
  } catch (const LogicError& e) {
    EXPECT_NE(std::string(e.what()).find("already started"), std::string::npos) << e.what();
  }
  EXPECT_EQ(count(*h.log, "on_start A"), 1u);
}

TEST(Lifecycle, TickBeforeStartDoesNothing) {
  Harness h;
  h.behavior = std::make_unique<Behavior>(chain(h));
  h.behavior->add_observer(h.rec);
  EXPECT_EQ(h.tick(), BehaviorStatus::idle);
  EXPECT_TRUE(h.log->empty());
  EXPECT_TRUE(h.rec.events.empty());
}

TEST(Lifecycle, ActiveStatesFollowTheRun) {
  Harness h;
  h.start(chain(h));
  EXPECT_EQ(h.active(), (std::vector<std::string>{"/"}));  // activated, not entered yet
  EXPECT_FALSE(h.node("/").entered());
  h.tick();
  EXPECT_EQ(h.active(), (std::vector<std::string>{"/a"}));
  EXPECT_TRUE(h.node("/a").entered());
  h.tick();
  EXPECT_EQ(h.active(), (std::vector<std::string>{"/b"}));
  EXPECT_TRUE(h.node("/b").active());
  EXPECT_FALSE(h.node("/b").entered());
  EXPECT_FALSE(h.node("/a").active());
  h.tick();
  EXPECT_TRUE(h.active().empty());
}
