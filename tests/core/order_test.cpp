// The per-tick order of DESIGN.md section 3: pause/resume -> enter -> preempt -> lock -> forced
// outcome -> execute -> autonomy gate -> repeat -> exit. Each test pins one step against the next,
// on a single sequence of lifecycle calls and events.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

/// root: a -> b -> finished, with events written into the call log.
Harness& make(Harness& h, std::vector<std::string> script_a,
              std::vector<std::pair<std::string, Autonomy>> autonomy = {}, std::vector<std::string> script_b = {""}) {
  h.interleaved = true;
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("a", h.scripted("A", {"done"}, std::move(script_a)), {},
                   {.transitions = {{"done", "b"}}, .autonomy = std::move(autonomy)})
              .add("b", h.scripted("B", {"done"}, std::move(script_b)), {}, {.transitions = {{"done", "finished"}}})
              .build());
  return h;
}

}  // namespace

TEST(TickOrder, TheFirstTickEntersThenExecutesThenPassesTheGateThenExits) {
  Harness h;
  make(h, {"done"});
  h.tick();
  EXPECT_EQ(since(*h.log, 2), (CallLog{"event started", "event entered /", "on_enter A", "event entered /a",
                                       "execute A", "on_exit A", "event exited /a done"}));
}

TEST(TickOrder, ResumeComesBeforeExecute) {
  Harness h;
  make(h, {""});
  h.tick();
  h.send(command::Pause{});
  h.tick();
  const std::size_t c = h.log->size();
  h.send(command::Resume{});
  h.tick();
  EXPECT_EQ(since(*h.log, c),
            (CallLog{"on_resume A", "event resumed", "event feedback resume #2 accepted", "execute A"}));
}

TEST(TickOrder, ResumeComesBeforeEnter) {
  Harness h;
  make(h, {"done"});
  h.tick();  // b activated, not entered
  h.send(command::Pause{});
  h.tick();
  const std::size_t c = h.log->size();
  h.send(command::Resume{});
  h.tick();
  EXPECT_EQ(since(*h.log, c), (CallLog{"event resumed", "event feedback resume #2 accepted", "on_enter B",
                                       "event entered /b", "execute B"}));
}

TEST(TickOrder, EnterComesBeforePreempt) {
  Harness h;
  make(h, {"done"});
  h.tick();
  const std::size_t c = h.log->size();
  h.send(command::Preempt{});
  h.tick();
  EXPECT_EQ(since(*h.log, c), (CallLog{"event feedback preempt #1 accepted", "on_enter B", "event entered /b",
                                       "event preempted", "on_stop A", "on_stop B"}));
}

TEST(TickOrder, PreemptComesBeforeLock) {
  Harness h;
  make(h, {"", "done"});
  h.tick();
  h.send(command::Lock{""});
  h.ticks(2);  // done is held
  const std::size_t c = h.log->size();
  h.send(command::Preempt{});
  h.tick();
  EXPECT_EQ(since(*h.log, c),
            (CallLog{"event feedback preempt #2 accepted", "event preempted", "on_stop A", "on_stop B"}));
}

TEST(TickOrder, LockComesBeforeTheForcedOutcome) {
  Harness h;
  make(h, {""});
  h.tick();
  const std::size_t c = h.log->size();
  h.send(command::Lock{""});
  h.send(command::Force{.outcome = "done", .path = ""});
  h.tick();
  EXPECT_EQ(since(*h.log, c), (CallLog{"event locked /a", "event feedback lock #1 accepted",
                                       "event feedback force #2 accepted", "event held /a done"}));
}

TEST(TickOrder, TheForcedOutcomeComesBeforeExecuteAndReplacesIt) {
  Harness h;
  make(h, {""});
  h.tick();
  const std::size_t c = h.log->size();
  h.send(command::Force{.outcome = "done", .path = ""});
  h.tick();
  EXPECT_EQ(since(*h.log, c), (CallLog{"event feedback force #1 accepted", "on_exit A", "event exited /a done"}));
}

TEST(TickOrder, ExecuteComesBeforeTheGate) {
  Harness h;
  make(h, {"", "done"}, {{"done", Autonomy::full}});
  h.tick();
  const std::size_t c = h.log->size();
  h.tick();
  EXPECT_EQ(since(*h.log, c), (CallLog{"execute A", "event requested /a done"}));
}

TEST(TickOrder, TheGateComesBeforeRepeat) {
  Harness h;
  make(h, {"", "done"}, {{"done", Autonomy::full}});
  h.tick();
  const std::size_t c = h.log->size();
  h.send(command::Repeat{""});
  h.tick();
  EXPECT_EQ(since(*h.log, c), (CallLog{"event feedback repeat #1 accepted", "execute A", "event requested /a done",
                                       "event withdrawn /a", "on_exit A", "event exited /a"}));
}

TEST(TickOrder, AnOutcomeThatPassesTheGateIsTakenAndTheRepeatIsDropped) {
  Harness h;
  make(h, {"", "done"});
  h.tick();
  const std::size_t c = h.log->size();
  h.send(command::Repeat{""});
  h.ticks(2);
  EXPECT_EQ(since(*h.log, c), (CallLog{"event feedback repeat #1 accepted", "execute A", "on_exit A",
                                       "event exited /a done", "on_enter B", "event entered /b", "execute B"}));
}

TEST(TickOrder, AConfirmedRequestIsTakenOnTheNextTickWithoutExecute) {
  Harness h;
  make(h, {"done"}, {{"done", Autonomy::full}});
  h.tick();
  const std::size_t c = h.log->size();
  h.send(command::Confirm{});
  h.tick();
  EXPECT_EQ(since(*h.log, c), (CallLog{"event feedback confirm #1 accepted", "on_exit A", "event exited /a done"}));
}

TEST(TickOrder, ATransitionEntersTheNextStateOnTheFollowingTick) {
  Harness h;
  make(h, {"done"}, {}, {"done"});
  h.tick();
  const std::size_t c = h.log->size();
  h.tick();
  EXPECT_EQ(since(*h.log, c),
            (CallLog{"on_enter B", "event entered /b", "execute B", "on_exit B", "event exited /b done",
                     "event exited / finished", "event finished finished", "on_stop A", "on_stop B"}));
}
