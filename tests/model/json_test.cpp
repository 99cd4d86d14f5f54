// Documents as JSON: round trip, hash stability and JSON Patch (what crosses the operator link).
#include "tandem/model/json.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "tandem/model/yaml.hpp"

using namespace tandem;
using namespace tandem::model;

namespace {

std::vector<std::filesystem::path> examples() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(TANDEM_SOURCE_DIR "/examples/behaviors")) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(DocumentJson, EveryExampleRoundTripsThroughJson) {
  const auto files = examples();
  ASSERT_FALSE(files.empty());
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const ParseResult yaml = load_document(f);
    ASSERT_TRUE(yaml.ok());
    const Value json = to_json(yaml.document);
    const ParseResult back = document_from_json(json);
    ASSERT_TRUE(back.ok()) << (back.diagnostics.empty() ? "" : back.diagnostics.front().message);
    EXPECT_EQ(to_json(back.document), json);
    EXPECT_EQ(document_hash(back.document), document_hash(yaml.document));
  }
}

TEST(DocumentJson, ParameterReferencesSurviveAsParamObjects) {
  const ParseResult doc = load_document(TANDEM_SOURCE_DIR "/examples/behaviors/inspect_site.yaml");
  ASSERT_TRUE(doc.ok());
  const Value json = to_json(doc.document);
  bool found = false;
  for (const auto& s : json["root"]["states"]) {
    if (s.contains("parameters") && s["parameters"].contains("drive_seconds")) {
      EXPECT_EQ(s["parameters"]["drive_seconds"], (Value{{"$param", "travel_time"}}));
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST(DocumentJson, HashChangesWithTheModelNotWithMapOrder) {
  const ParseResult a = parse_document(
      "format: 1\nname: A\ndescription: d\nauthor: me\ninterface: {outcomes: [done]}\n"
      "userdata: {x: 1, y: 2}\nroot:\n  container: state_machine\n  initial: s\n  states:\n"
      "    - name: s\n      implementation: Log\n      parameters: {text: hi}\n      transitions: {done: done}\n");
  const ParseResult b = parse_document(
      "format: 1\nname: A\ndescription: d\nauthor: me\ninterface: {outcomes: [done]}\n"
      "userdata: {y: 2, x: 1}\nroot:\n  container: state_machine\n  initial: s\n  states:\n"
      "    - name: s\n      implementation: Log\n      parameters: {text: hi}\n      transitions: {done: done}\n");
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(document_hash(a.document), document_hash(b.document));
  Document c = a.document;
  c.description = "changed";
  EXPECT_NE(document_hash(c), document_hash(a.document));
  EXPECT_EQ(document_hash(a.document).size(), 16u);
}

TEST(DocumentJson, PatchTurnsOneVersionIntoTheOther) {
  const ParseResult base = load_document(TANDEM_SOURCE_DIR "/examples/behaviors/hello_world.yaml");
  ASSERT_TRUE(base.ok());
  Document edited = base.document;
  edited.description = "Says hello twice.";
  const Value patch = Value::diff(to_json(base.document), to_json(edited));
  ASSERT_TRUE(patch.is_array());
  EXPECT_LT(patch.dump().size(), 120u);  // a small edit is a small patch
  const ParseResult patched = document_from_json(to_json(base.document).patch(patch));
  ASSERT_TRUE(patched.ok());
  EXPECT_EQ(document_hash(patched.document), document_hash(edited));
}

TEST(DocumentJson, BrokenJsonDocumentGivesDiagnosticsNotACrash) {
  for (const Value& broken : {Value(42), Value::array(), Value{{"format", "one"}}, Value{{"name", Value::array()}},
                              Value{{"root", {{"states", {{{"$param", 3}}}}}}}}) {
    const ParseResult r = document_from_json(broken);
    EXPECT_FALSE(r.ok()) << broken.dump();
    EXPECT_FALSE(r.diagnostics.empty());
  }
}
