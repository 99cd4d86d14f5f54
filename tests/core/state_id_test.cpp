// Stable numeric ids (issue 2): every state path has an id derived from the path alone, the same
// in every run and in every version of a behavior that keeps the path. The link sends ids.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

/// root: first -> sub(x) -> finished, optionally with an extra state before sub.
std::unique_ptr<StateMachine> version(const std::shared_ptr<CallLog>& log, bool extra) {
  auto sub =
      StateMachineBuilder()
          .outcomes({"out"})
          .add("x", Scripted::implementation("X", {"done"}, log, {"done"}), {}, {.transitions = {{"done", "out"}}})
          .build();
  StateMachineBuilder root;
  root.outcomes({"finished"});
  root.add("first", Scripted::implementation("First", {"done"}, log, {"done"}), {},
           {.transitions = {{"done", extra ? "extra" : "sub"}}});
  if (extra) {
    root.add("extra", Scripted::implementation("Extra", {"done"}, log, {"done"}), {},
             {.transitions = {{"done", "sub"}}});
  }
  root.add("sub", std::move(sub), {.transitions = {{"out", "finished"}}});
  return root.build();
}

}  // namespace

// FNV-1a, 32 bit, of the path text: values computed independently of this code.
static_assert(state_id_of("") == 2166136261u);
static_assert(state_id_of("/") == 705468254u);
static_assert(state_id_of("/a") == 1892816941u);
static_assert(state_id_of("/a/b") == 4288740364u);

TEST(StateId, IsTheFnv1aOfThePath) {
  EXPECT_EQ(state_id_of("/patrol/cp1/navigate"), 2183195121u);
  EXPECT_NE(state_id_of("/a/b"), state_id_of("/b/a"));
}

TEST(StateId, EveryNodeCarriesTheIdOfItsPathAndCanBeFoundByIt) {
  auto log = std::make_shared<CallLog>();
  Behavior b(version(log, false));
  for (const std::string path : {"/", "/first", "/sub", "/sub/x"}) {
    Node* n = b.find(path);
    ASSERT_NE(n, nullptr) << path;
    EXPECT_EQ(n->id(), state_id_of(path)) << path;
    EXPECT_EQ(b.find(state_id_of(path)), n) << path;
  }
  EXPECT_EQ(b.find(state_id_of("/nope")), nullptr);
}

TEST(StateId, IsTheSameAcrossRunsBehaviorsAndVersionsThatKeepThePath) {
  auto log = std::make_shared<CallLog>();
  const auto ids_of = [&](bool extra) {
    Recorder rec;
    Behavior b(version(log, extra), {.name = extra ? "v2" : "v1"});
    b.add_observer(rec);
    SimulatedClock clock;
    EXPECT_EQ(run(b, clock), BehaviorStatus::finished);
    std::vector<std::pair<std::string, StateId>> out;
    for (const auto& e : rec.of(EventKind::entered)) out.emplace_back(e.path, e.state);
    return out;
  };
  const auto first = ids_of(false);
  const auto again = ids_of(false);
  const auto v2 = ids_of(true);
  EXPECT_EQ(first, again);
  const std::vector<std::pair<std::string, StateId>> expected{{"/", 705468254u},
                                                              {"/first", state_id_of("/first")},
                                                              {"/sub", state_id_of("/sub")},
                                                              {"/sub/x", state_id_of("/sub/x")}};
  EXPECT_EQ(first, expected);
  // the new version adds /extra; every path it kept has its old id
  ASSERT_EQ(v2.size(), 5u);
  EXPECT_EQ(v2[1], expected[1]);
  EXPECT_EQ(v2[2].first, "/extra");
  EXPECT_EQ(v2[3], expected[2]);
  EXPECT_EQ(v2[4], expected[3]);
}

TEST(StateId, EventsAboutAStateCarryItsId) {
  Harness h;
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("a", h.scripted("A", {"done"}, {"", "done"}), {}, {.transitions = {{"done", "finished"}}})
              .build());
  h.tick();
  h.send(command::Lock{"/a"});
  h.send(command::Unlock{"/a"});
  h.ticks(2);
  for (const auto& e : h.rec.events) {
    if (e.path.empty()) {
      EXPECT_EQ(e.state, 0u) << describe(e);
    } else {
      EXPECT_EQ(e.state, state_id_of(e.path)) << describe(e);
    }
  }
  EXPECT_EQ(h.rec.of(EventKind::locked).at(0).state, state_id_of("/a"));
}

TEST(StateId, TwoPathsWithTheSameIdAreRefused) {
  // "/s688748" and "/s1649656" have the same FNV-1a hash, 4121138216.
  static_assert(state_id_of("/s688748") == state_id_of("/s1649656"));
  auto log = std::make_shared<CallLog>();
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("s688748", Scripted::implementation("A", {"done"}, log, {"done"}), {},
                       {.transitions = {{"done", "s1649656"}}})
                  .add("s1649656", Scripted::implementation("B", {"done"}, log, {"done"}), {},
                       {.transitions = {{"done", "finished"}}})
                  .build();
  try {
    Behavior b(std::move(root));
    FAIL() << "an id collision was accepted";
  } catch (const LogicError& e) {
    EXPECT_EQ(e.path(), "/s1649656");
    EXPECT_STREQ(e.what(), "/s1649656: its id collides with the id of /s688748: rename one of them");
  }
}
