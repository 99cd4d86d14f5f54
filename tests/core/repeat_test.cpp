// Repeat (DESIGN.md section 3): the active state gets on_exit then on_enter again; an outcome
// taken in the same tick wins over the repeat.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

using Lines = std::vector<std::string>;

std::unique_ptr<StateMachine> chain(Harness& h, std::vector<std::string> script_a,
                                    std::vector<std::pair<std::string, Autonomy>> autonomy = {}) {
  return StateMachineBuilder()
      .outcomes({"finished"})
      .add("a", h.scripted("A", {"done"}, std::move(script_a)), {},
           {.transitions = {{"done", "b"}}, .autonomy = std::move(autonomy)})
      .add("b", h.scripted("B", {"done"}, {"", "done"}), {}, {.transitions = {{"done", "finished"}}})
      .build();
}

}  // namespace

TEST(Repeat, TheStateExitsAndIsEnteredAgainOnTheNextTick) {
  Harness h;
  h.start(chain(h, {"", "", "done"}));
  h.tick();
  const std::size_t m = h.rec.mark();
  const std::size_t c = h.log->size();
  const CommandId id = h.send(command::Repeat{""});
  h.tick();
  EXPECT_EQ(since(*h.log, c), (CallLog{"execute A", "on_exit A"}));
  EXPECT_TRUE(h.node("/a").active());
  EXPECT_FALSE(h.node("/a").entered());
  h.tick();
  EXPECT_EQ(since(*h.log, c), (CallLog{"execute A", "on_exit A", "on_enter A", "execute A", "on_exit A"}));
  EXPECT_EQ(h.feedback(id), "accepted");
  EXPECT_EQ(h.rec.feedback_of(id)[0].message, "/a");
  // The repeat's exit carries no outcome: no transition is followed.
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback repeat #1 accepted", "exited /a", "entered /a", "exited /a done"}));
}

TEST(Repeat, APendingRequestIsWithdrawnByTheRepeat) {
  Harness h;
  h.start(chain(h, {"done"}, {{"done", Autonomy::full}}));
  h.tick();
  const std::size_t m = h.rec.mark();
  h.send(command::Repeat{"/a"});
  h.ticks(2);
  EXPECT_EQ(h.rec.lines(m),
            (Lines{"feedback repeat #1 accepted", "withdrawn /a", "exited /a", "entered /a", "requested /a done"}));
}

TEST(Repeat, RepeatingAContainerRestartsItFromItsInitialState) {
  Harness h;
  auto sub = StateMachineBuilder()
                 .outcomes({"out"})
                 .add("x", h.scripted("X", {"done"}, {"done"}), {}, {.transitions = {{"done", "y"}}})
                 .add("y", h.scripted("Y", {"done"}, {""}), {}, {.transitions = {{"done", "out"}}})
                 .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}})
              .build());
  h.ticks(2);  // x left, y entered
  ASSERT_EQ(h.active(), (Lines{"/sub/y"}));
  const std::size_t m = h.rec.mark();
  const std::size_t c = h.log->size();
  h.send(command::Repeat{"/sub"});
  h.ticks(2);
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback repeat #1 accepted", "exited /sub/y", "exited /sub", "entered /sub",
                                   "entered /sub/x", "exited /sub/x done"}));
  EXPECT_EQ(since(*h.log, c), (CallLog{"execute Y", "on_exit Y", "on_enter X", "execute X", "on_exit X"}));
}

TEST(Repeat, AnOutcomeTakenInTheSameTickWinsOverTheRepeat) {
  Harness h;
  h.start(chain(h, {"", "done"}));
  h.tick();
  const std::size_t m = h.rec.mark();
  h.send(command::Repeat{""});
  h.ticks(2);
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback repeat #1 accepted", "exited /a done", "entered /b"}));
  EXPECT_EQ(count(*h.log, "on_enter A"), 1u);
}

TEST(Repeat, RepeatOfAnInactiveStateIsRefused) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const CommandId id = h.send(command::Repeat{"/b"});
  h.ticks(2);
  EXPECT_EQ(h.feedback(id), "refused: '/b' is not active");
  EXPECT_EQ(count(*h.log, "on_exit A"), 0u);
  EXPECT_EQ(count(*h.log, "on_enter B"), 0u);
}

TEST(Repeat, ALockSurvivesTheRepeat) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  h.send(command::Lock{""});
  h.send(command::Repeat{""});
  h.ticks(2);
  EXPECT_EQ(count(*h.log, "on_exit A"), 1u);
  EXPECT_EQ(count(*h.log, "on_enter A"), 2u);
  EXPECT_TRUE(h.node("/a").locked());
  EXPECT_TRUE(h.rec.of(EventKind::unlocked).empty());
}

TEST(Repeat, RepeatOfAChildOfAConcurrencyRestartsOnlyThatChild) {
  Harness h;
  auto conc = ConcurrencyBuilder()
                  .outcomes({"done"})
                  .add("p", h.scripted("P", {"ok"}, {""}))
                  .add("q", h.scripted("Q", {"ok"}, {""}))
                  .condition("done", {{"p", "ok"}, {"q", "ok"}})
                  .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("c", std::move(conc), {.transitions = {{"done", "finished"}}})
              .build());
  h.tick();
  const std::size_t c = h.log->size();
  h.send(command::Repeat{"/c/q"});
  h.ticks(2);
  EXPECT_EQ(since(*h.log, c), (CallLog{"execute P", "execute Q", "on_exit Q", "execute P", "on_enter Q", "execute Q"}));
}
