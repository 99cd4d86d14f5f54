// Userdata (DESIGN.md section 3, paper IV): input keys are read-only (a write is an error naming
// state and key), output keys propagate, each key may be remapped to a key of the container,
// containers have defaults, behavior inputs override defaults. Design decision: containers copy
// their input keys in on enter and their output keys out on exit; leaves bind to their
// container's slots directly.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

using Lines = std::vector<std::string>;

StateSpec keys(std::vector<std::string> inputs, std::vector<std::string> outputs,
               std::vector<std::string> outcomes = {"done"}) {
  StateSpec s = Scripted::spec_with(std::move(outcomes));
  for (auto& k : inputs) s.input_keys.push_back({k, ""});
  for (auto& k : outputs) s.output_keys.push_back({k, ""});
  return s;
}

/// out = in * 2
Hooks doubler(std::string in = "in", std::string out = "out") {
  return {.execute = [in, out](Context& ctx) {
    ctx.set(out, ctx.input<int>(in) * 2);
    return ctx.outcome("done");
  }};
}

/// Logs "<label> read <key>=<value>" for every key it reads.
Hooks reader(std::shared_ptr<CallLog> log, std::string label, std::vector<std::string> read) {
  return {.execute = [log, label, read](Context& ctx) {
    for (const auto& k : read) {
      const Value* v = ctx.find(k);
      log->push_back(label + " read " + k + "=" + (v ? v->dump() : "undefined"));
    }
    return ctx.outcome("done");
  }};
}

std::string failure_of(Harness& h, std::unique_ptr<Container> root, BehaviorOptions options = {}) {
  h.start(std::move(root), std::move(options));
  h.ticks(5);
  EXPECT_EQ(h.behavior->status(), BehaviorStatus::failed);
  return h.behavior->failure();
}

}  // namespace

TEST(Userdata, AnOutputKeyIsReadByTheNextStateAndReachesTheBehaviorOutputs) {
  Harness h;
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .output_keys({"out"})
                  .userdata("in", 21)
                  .add("a", h.probe("A", keys({"in"}, {"out"}), doubler()), {}, {.transitions = {{"done", "b"}}})
                  .add("b", h.probe("B", keys({"out"}, {}), reader(h.log, "b", {"out"})), {},
                       {.transitions = {{"done", "finished"}}})
                  .build();
  h.start(std::move(root));
  EXPECT_EQ(h.ticks(2), BehaviorStatus::finished);
  EXPECT_EQ(count(*h.log, "b read out=42"), 1u);
  EXPECT_EQ(h.behavior->outputs(), (std::vector<std::pair<std::string, Value>>{{"out", 42}}));
  EXPECT_EQ(*h.behavior->userdata_of("/a", "in"), 21);
}

TEST(Userdata, RemappingThroughThreeLevelsInAndOut) {
  Harness h;
  // /l1/l2/calc reads "in" and writes "out"; each level renames the keys on the way.
  auto l2 = StateMachineBuilder()
                .outcomes({"done"})
                .input_keys({"t2"})
                .output_keys({"r2"})
                .add("calc", h.probe("Calc", keys({"in"}, {"out"}), doubler()), {},
                     {.transitions = {{"done", "done"}}, .remapping = {{"in", "t2"}, {"out", "r2"}}})
                .build();
  auto l1 = StateMachineBuilder()
                .outcomes({"done"})
                .input_keys({"target"})
                .output_keys({"result"})
                .add("l2", std::move(l2),
                     {.transitions = {{"done", "done"}}, .remapping = {{"t2", "target"}, {"r2", "result"}}})
                .build();
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .input_keys({"goal"})
                  .output_keys({"final"})
                  .userdata("goal", 5)
                  .add("l1", std::move(l1),
                       {.transitions = {{"done", "finished"}}, .remapping = {{"target", "goal"}, {"result", "final"}}})
                  .build();
  h.start(std::move(root), {.inputs = {{"goal", 7}}});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->outputs(), (std::vector<std::pair<std::string, Value>>{{"final", 14}}));
  // every level holds its own copy under its own name
  EXPECT_EQ(*h.behavior->userdata_of("/l1", "target"), 7);
  EXPECT_EQ(*h.behavior->userdata_of("/l1", "result"), 14);
  EXPECT_EQ(*h.behavior->userdata_of("/l1/l2", "t2"), 7);
  EXPECT_EQ(*h.behavior->userdata_of("/l1/l2", "r2"), 14);
  EXPECT_EQ(*h.behavior->userdata_of("/l1/l2/calc", "in"), 7);  // read through the leaf's remapping
  EXPECT_EQ(*h.behavior->userdata_of("/l1/l2/calc", "out"), 14);
  EXPECT_EQ(h.behavior->userdata_of("/", "result"), nullptr);  // no leak under the inner names
  EXPECT_EQ(h.behavior->userdata_of("/l1", "t2"), nullptr);
}

TEST(Userdata, WritingAnInputOnlyKeyFailsTheBehaviorNamingStateAndKey) {
  Harness h;
  auto sub = StateMachineBuilder()
                 .outcomes({"out"})
                 .userdata("speed", 1)
                 .add("a",
                      h.probe("A", keys({"speed"}, {}),
                              {.execute =
                                   [](Context& ctx) {
                                     ctx.set("speed", 2);
                                     return ctx.outcome("done");
                                   }}),
                      {}, {.transitions = {{"done", "out"}}})
                 .build();
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}})
                  .build();
  EXPECT_EQ(failure_of(h, std::move(root)),
            "/sub/a: writes userdata key 'speed', which is an input-only key: input keys are read-only");
  EXPECT_EQ(h.behavior->failure_path(), "/sub/a");
  EXPECT_EQ(*h.behavior->userdata_of("/sub", "speed"), 1);  // unchanged
}

TEST(Userdata, WritingAnUndeclaredKeyIsAnError) {
  Harness h;
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("a",
                       h.probe("A", keys({}, {"out"}),
                               {.execute =
                                    [](Context& ctx) {
                                      ctx.set("other", 2);
                                      return ctx.outcome("done");
                                    }}),
                       {}, {.transitions = {{"done", "finished"}}})
                  .build();
  EXPECT_EQ(failure_of(h, std::move(root)),
            "/a: writes userdata key 'other', which is not declared as an output key of its implementation");
}

TEST(Userdata, ReadingAnUndeclaredOrOutputOnlyKeyIsAnError) {
  for (const std::string key : {"other", "out"}) {
    Harness h;
    auto root = StateMachineBuilder()
                    .outcomes({"finished"})
                    .userdata("other", 1)
                    .add("a",
                         h.probe("A", keys({}, {"out"}),
                                 {.execute =
                                      [key](Context& ctx) {
                                        (void)ctx.find(key);
                                        return ctx.outcome("done");
                                      }}),
                         {}, {.transitions = {{"done", "finished"}}})
                    .build();
    EXPECT_EQ(failure_of(h, std::move(root)),
              "/a: reads userdata key '" + key + "', which its implementation does not declare as an input key");
  }
}

TEST(Userdata, ReadingAKeyThatHoldsNoValueNamesTheKeyAndItsContainerKey) {
  Harness h;
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("a",
                       h.probe("A", keys({"in"}, {}),
                               {.execute =
                                    [](Context& ctx) {
                                      (void)ctx.get("in");
                                      return ctx.outcome("done");
                                    }}),
                       {}, {.transitions = {{"done", "finished"}}, .remapping = {{"in", "pose"}}})
                  .build();
  EXPECT_EQ(failure_of(h, std::move(root)),
            "/a: input key 'in' (container key 'pose') has no value: no state wrote it before and it has no default");
}

TEST(Userdata, FindTellsAnUndefinedKeyFromADefinedOne) {
  Harness h;
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .userdata("set", "yes")
                  .add("a", h.probe("A", keys({"set", "unset"}, {}), reader(h.log, "a", {"set", "unset"})), {},
                       {.transitions = {{"done", "finished"}}})
                  .build();
  h.start(std::move(root));
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(count(*h.log, "a read set=\"yes\""), 1u);
  EXPECT_EQ(count(*h.log, "a read unset=undefined"), 1u);
}

TEST(Userdata, TypedReadOfAValueOfAnotherTypeNamesStateKeyAndValue) {
  Harness h;
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .userdata("in", "abc")
                  .add("a", h.probe("A", keys({"in"}, {"out"}), doubler()), {}, {.transitions = {{"done", "finished"}}})
                  .build();
  EXPECT_EQ(failure_of(h, std::move(root)),
            "/a: input key 'in' holds a text \"abc\", which does not convert to the type this state reads");
}

TEST(Userdata, BehaviorInputsOverrideDefaults) {
  Harness h;
  auto root =
      StateMachineBuilder()
          .outcomes({"finished"})
          .input_keys({"goal"})
          .userdata("speed", 1)
          .userdata("mode", "auto")
          .add("a", h.probe("A", keys({"speed", "goal", "mode"}, {}), reader(h.log, "a", {"speed", "goal", "mode"})),
               {}, {.transitions = {{"done", "finished"}}})
          .build();
  h.start(std::move(root), {.inputs = {{"speed", 5}, {"goal", "cp1"}}});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(since(*h.log, 2), (CallLog{"execute A", "a read speed=5", "a read goal=\"cp1\"", "a read mode=\"auto\"",
                                       "on_exit A", "on_stop A"}));
}

TEST(Userdata, AnInputForAKeyTheBehaviorDoesNotHaveIsAMistake) {
  Harness h;
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .input_keys({"goal"})
                  .add("a", h.scripted("A", {"done"}, {"done"}), {}, {.transitions = {{"done", "finished"}}})
                  .build();
  try {
    Behavior b(std::move(root), {.name = "patrol", .inputs = {{"gaol", 1}}});
    FAIL() << "an unknown input was accepted";
  } catch (const LogicError& e) {
    EXPECT_STREQ(e.what(),
                 "behavior 'patrol' has no input key 'gaol': declare it as an input key or give it a default");
  }
}

TEST(Userdata, AContainerCopiesItsInputKeysInOnEnterAndItsOutputKeysOutOnExit) {
  Harness h;
  // inside sub: w writes x (its own copy), y (an output key of sub) and z (not an output of sub)
  auto sub = StateMachineBuilder()
                 .outcomes({"out"})
                 .input_keys({"x"})
                 .output_keys({"y"})
                 .add("w",
                      h.probe("W", keys({"x"}, {"x", "y", "z"}),
                              {.execute =
                                   [](Context& ctx) {
                                     ctx.set("x", ctx.input<int>("x") + 1);
                                     ctx.set("y", 10);
                                     ctx.set("z", 20);
                                     return ctx.outcome("done");
                                   }}),
                      {}, {.transitions = {{"done", "wait"}}})
                 .add("wait", h.scripted("Wait", {"done"}, {"", "done"}), {}, {.transitions = {{"done", "out"}}})
                 .build();
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .userdata("x", 1)
                  .userdata("y", 0)
                  .userdata("z", 0)
                  .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}})
                  .build();
  h.start(std::move(root));
  h.ticks(2);  // w has written; sub still runs
  EXPECT_EQ(*h.behavior->userdata_of("/sub", "x"), 2);
  EXPECT_EQ(*h.behavior->userdata_of("/sub", "y"), 10);
  EXPECT_EQ(*h.behavior->userdata_of("/", "y"), 0);  // not yet: sub has not exited
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(*h.behavior->userdata_of("/", "y"), 10);  // the output key came out
  EXPECT_EQ(*h.behavior->userdata_of("/", "x"), 1);   // an input key is the container's own copy
  EXPECT_EQ(*h.behavior->userdata_of("/", "z"), 0);   // not an output key of sub: stays inside
  EXPECT_EQ(*h.behavior->userdata_of("/sub", "z"), 20);
}

TEST(Userdata, AContainerDefaultIsUsedUnlessItsInputKeyBringsAValue) {
  for (const bool outer_has_value : {false, true}) {
    Harness h;
    auto sub = StateMachineBuilder()
                   .outcomes({"out"})
                   .input_keys({"level"})
                   .userdata("level", 3)
                   .add("r", h.probe("R", keys({"level"}, {}), reader(h.log, "r", {"level"})), {},
                        {.transitions = {{"done", "out"}}})
                   .build();
    StateMachineBuilder root;
    root.outcomes({"finished"}).add("sub", std::move(sub), {.transitions = {{"out", "finished"}}});
    if (outer_has_value) root.userdata("level", 8);
    h.start(root.build());
    EXPECT_EQ(h.tick(), BehaviorStatus::finished);
    EXPECT_EQ(count(*h.log, outer_has_value ? "r read level=8" : "r read level=3"), 1u);
  }
}

TEST(Userdata, ChildrenOfAConcurrencyShareItsSlots) {
  Harness h;
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("writer", h.probe("Wr", keys({}, {"seen"}),
                                      {.execute =
                                           [](Context& ctx) {
                                             ctx.set("seen", true);
                                             return ctx.outcome("done");
                                           }}))
               .add("r", h.probe("R", keys({"seen"}, {}), reader(h.log, "r", {"seen"})))
               .condition("done", {{"writer", "done"}, {"r", "done"}})
               .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("c", std::move(c), {.transitions = {{"done", "finished"}}})
              .build());
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(count(*h.log, "r read seen=true"), 1u);  // the writer ran first in the same tick
}

TEST(Userdata, ALeafOutputKeyMayBeRemappedToAnotherContainerKey) {
  Harness h;
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .output_keys({"left", "right"})
                  .userdata("in", 1)
                  .add("a", h.probe("A", keys({"in"}, {"out"}), doubler()), {},
                       {.transitions = {{"done", "b"}}, .remapping = {{"out", "left"}}})
                  .add("b", h.probe("B", keys({"in"}, {"out"}), doubler()), {},
                       {.transitions = {{"done", "finished"}}, .remapping = {{"in", "left"}, {"out", "right"}}})
                  .build();
  h.start(std::move(root));
  EXPECT_EQ(h.ticks(2), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->outputs(), (std::vector<std::pair<std::string, Value>>{{"left", 2}, {"right", 4}}));
  EXPECT_EQ(h.behavior->userdata_of("/", "out"), nullptr);
}

TEST(Userdata, UserdataOfAnUnknownPathIsAMistake) {
  Harness h;
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("a", h.scripted("A", {"done"}, {""}), {}, {.transitions = {{"done", "finished"}}})
              .build(),
          {.name = "b1"});
  EXPECT_THROW((void)h.behavior->userdata_of("/zz", "k"), LogicError);
  try {
    (void)h.behavior->userdata_of("/zz", "k");
  } catch (const LogicError& e) {
    EXPECT_STREQ(e.what(), "there is no state at '/zz' in behavior 'b1'");
  }
}

TEST(Userdata, ParametersAreReadTypedAndAWrongTypeNamesTheState) {
  Harness h;
  StateSpec spec = Scripted::spec_with({"done"});
  spec.parameters = {{.name = "speed", .type = ParamType::number, .default_value = 0.5},
                     {.name = "label", .type = ParamType::text, .default_value = "x"}};
  auto impl = h.probe("P", spec, {.execute = [log = h.log](Context& ctx) {
                        log->push_back("speed " + std::to_string(ctx.param<double>("speed")));
                        (void)ctx.param<int>("label");
                        return ctx.outcome("done");
                      }});
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("p", impl, {{"speed", 2.0}}, {.transitions = {{"done", "finished"}}})
              .build());
  EXPECT_EQ(h.tick(), BehaviorStatus::failed);
  EXPECT_EQ(count(*h.log, "speed 2.000000"), 1u);
  EXPECT_EQ(h.behavior->failure_path(), "/p");
  EXPECT_EQ(h.behavior->failure(),
            "/p: parameter 'label' holds a text \"x\", which does not convert to the type the state reads");
}

TEST(Userdata, SlotsStartUndefinedAndAreDefinedBySet) {
  Userdata u;
  const auto s = u.slot_of("k");
  EXPECT_EQ(u.slot_of("k"), s);
  EXPECT_EQ(u.size(), 1u);
  EXPECT_FALSE(u.slot(s).defined);
  EXPECT_EQ(u.get("k"), nullptr);
  EXPECT_EQ(u.get("missing"), nullptr);
  EXPECT_EQ(u.find("missing"), std::nullopt);
  u.set("k", 3);
  ASSERT_NE(u.get("k"), nullptr);
  EXPECT_EQ(*u.get("k"), 3);
  EXPECT_EQ(u.key(s), "k");
}
