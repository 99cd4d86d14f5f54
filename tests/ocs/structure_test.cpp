// The station's structure of a running version: ids, paths, outcome names and transitions made
// from the document and the state library, as the robot's builder makes them.

#include <gtest/gtest.h>

#include "ocs/support/station.hpp"
#include "tandem/ocs/structure.hpp"

namespace tandem::ocs::testing {
namespace {

[[nodiscard]] std::shared_ptr<const model::Document> parse(const std::string& text) {
  auto parsed = model::parse_document(text, "test");
  EXPECT_TRUE(parsed.ok()) << (parsed.diagnostics.empty() ? "" : model::format(parsed.diagnostics.front()));
  return std::make_shared<const model::Document>(std::move(parsed.document));
}

const StructureNode& at(const Structure& s, const std::string& path) {
  const StructureNode* n = s.find(state_id_of(path));
  EXPECT_NE(n, nullptr) << path;
  static const StructureNode none;
  return n ? *n : none;
}

TEST(Structure, NodesHaveTheRobotsPathsAndIds) {
  const auto registry = test_registry();
  const Structure s = Structure::of(parse(kPatrol), registry.get(), model::no_behaviors());
  EXPECT_EQ(s.nodes().size(), 9u);
  EXPECT_EQ(s.root().path, "/");
  EXPECT_EQ(s.root().id, state_id_of("/"));
  for (const char* path : {"/first", "/inner", "/inner/a", "/inner/b", "/both", "/both/left", "/both/right", "/last"}) {
    EXPECT_EQ(at(s, path).id, state_id_of(path));
    EXPECT_EQ(s.path_of(state_id_of(path)), path);
  }
  EXPECT_EQ(s.path_of(12345), "#12345");
  EXPECT_EQ(s.hash(), model::document_hash(*s.document()));
  EXPECT_EQ(s.behavior_id(), model::behavior_id_of(s.hash()));
}

TEST(Structure, OutcomesComeFromTheStateLibraryAndTransitionsFromTheDocument) {
  const auto registry = test_registry();
  const Structure s = Structure::of(parse(kPatrol), registry.get(), model::no_behaviors());
  const StructureNode& first = at(s, "/first");
  ASSERT_EQ(first.outcomes, (std::vector<std::string>{"next", "abort"}));  // OperatorDecision: from its parameters
  EXPECT_TRUE(first.outcomes_known);
  ASSERT_EQ(first.targets.size(), 2u);
  ASSERT_TRUE(first.targets[0].sibling);
  EXPECT_EQ(s.nodes()[*first.targets[0].sibling].path, "/inner");
  ASSERT_TRUE(first.targets[1].outcome);
  EXPECT_EQ(s.root().outcomes[*first.targets[1].outcome], "failed");
  EXPECT_EQ(s.outcome_name(state_id_of("/first"), 1), "abort");
  EXPECT_EQ(s.outcome_name(state_id_of("/first"), 7), "#7");

  const StructureNode& inner = at(s, "/inner");
  EXPECT_EQ(inner.kind, NodeKind::state_machine);
  ASSERT_TRUE(inner.initial);
  EXPECT_EQ(s.nodes()[*inner.initial].path, "/inner/a");
  const StructureNode& b = at(s, "/inner/b");
  ASSERT_TRUE(b.targets.at(0).outcome);
  EXPECT_EQ(inner.outcomes[*b.targets[0].outcome], "finished");

  const StructureNode& both = at(s, "/both");
  EXPECT_EQ(both.kind, NodeKind::concurrency);
  EXPECT_FALSE(both.initial);
  EXPECT_EQ(both.children.size(), 2u);
  EXPECT_FALSE(at(s, "/both/left").targets.at(0).sibling);  // concurrency children have no transitions
  EXPECT_EQ(at(s, "/both/left").depth, 2u);
}

TEST(Structure, EmbeddedBehaviorsAreExpandedFromTheLibrary) {
  const auto registry = test_registry();
  model::BehaviorSet library;
  const auto diagnostics = library.load_directory(std::filesystem::path(TANDEM_SOURCE_DIR) / "examples/behaviors");
  ASSERT_FALSE(model::has_errors(diagnostics));
  const auto inspect = library.find("Inspect Site");
  ASSERT_NE(inspect, nullptr);
  const Structure s = Structure::of(inspect, registry.get(), library.resolver());
  EXPECT_TRUE(s.missing().empty());
  const StructureNode& greet = at(s, "/greet");
  EXPECT_TRUE(greet.embedded);
  EXPECT_EQ(greet.implementation, "Hello World");
  EXPECT_EQ(greet.outcomes, (std::vector<std::string>{"finished"}));
  EXPECT_EQ(at(s, "/greet/wait").implementation, "Wait");
  EXPECT_EQ(at(s, "/greet/goodbye").outcomes, (std::vector<std::string>{"done"}));
  // The embedded behavior's own transitions lead inside it.
  const StructureNode& wait = at(s, "/greet/wait");
  ASSERT_TRUE(wait.targets.at(0).sibling);
  EXPECT_EQ(s.nodes()[*wait.targets[0].sibling].path, "/greet/goodbye");
}

TEST(Structure, WhatTheStationLacksIsSaidNotGuessed) {
  // No library: the embedded behavior's insides are unknown and reported as missing.
  const auto registry = test_registry();
  model::BehaviorSet library;
  (void)library.load_directory(std::filesystem::path(TANDEM_SOURCE_DIR) / "examples/behaviors");
  const Structure s = Structure::of(library.find("Inspect Site"), registry.get(), model::no_behaviors());
  EXPECT_EQ(s.missing().size(), 3u);
  EXPECT_FALSE(at(s, "/greet").outcomes_known);
  EXPECT_EQ(s.find(state_id_of("/greet/wait")), nullptr);

  // No state library: outcomes are those the document connects, marked as not known.
  const Structure bare = Structure::of(library.find("Hello World"), nullptr, model::no_behaviors());
  EXPECT_FALSE(at(bare, "/wait").outcomes_known);
  EXPECT_EQ(at(bare, "/wait").outcomes, (std::vector<std::string>{"done"}));
  EXPECT_EQ(bare.outcome_name(state_id_of("/wait"), 0), "#0");
}

}  // namespace
}  // namespace tandem::ocs::testing
