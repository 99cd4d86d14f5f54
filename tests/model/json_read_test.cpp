// Reading the JSON form: the one reader behind both forms gives the same Document from a
// document's JSON as from its YAML, for every document the project has; every mistake in the JSON
// is reported with the JSON Pointer of the bad value and what was expected there.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "tandem/model/generate.hpp"
#include "tandem/model/json.hpp"
#include "tandem/model/yaml.hpp"

using namespace tandem;
using namespace tandem::model;
namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Source {
  std::string name;
  std::string yaml;
};

/// Every behavior document of the project: the examples, the complete example of the format's
/// documentation, and every document written out in the tests (raw literals starting "format: 1").
std::vector<Source> every_document() {
  std::vector<Source> out;
  const fs::path root(TANDEM_SOURCE_DIR);
  for (const auto& e : fs::directory_iterator(root / "examples" / "behaviors")) {
    if (e.path().extension() == ".yaml") out.push_back({e.path().filename().string(), read(e.path())});
  }
  const std::string format_doc = read(root / "docs" / "behavior-format.md");
  const auto start = format_doc.find("```yaml\n", format_doc.find("## A complete example"));
  out.push_back({"behavior-format.md", format_doc.substr(start + 8, format_doc.find("```\n", start + 8) - start - 8)});
  for (const auto& e : fs::recursive_directory_iterator(root / "tests")) {
    const auto ext = e.path().extension();
    if (ext != ".cpp" && ext != ".hpp") continue;
    const std::string text = read(e.path());
    for (auto at = text.find("R\"(format: 1"); at != std::string::npos; at = text.find("R\"(format: 1", at + 1)) {
      const auto end = text.find(")\"", at);
      out.push_back(
          {e.path().filename().string() + ":" +
               std::to_string(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n') + 1),
           text.substr(at + 3, end - at - 3)});
    }
  }
  return out;
}

/// A valid document's JSON, to break in one place at a time.
Value valid_json() {
  const ParseResult r = parse_document(R"(format: 1
name: Valid
description: A document to break.
author: Tests
parameters:
  - name: speed
    type: number
    default: 1
interface:
  outcomes: [done]
userdata:
  count: 0
root:
  container: state_machine
  initial: a
  layout:
    outcomes: {done: [1, 2]}
    notes:
      - text: note
        position: [0, 0]
  states:
    - name: a
      implementation: Log
      parameters: {text: !param speed}
      transitions: {done: inner}
      autonomy: {done: low}
      rate: 2
      position: [3, 4]
    - name: inner
      container: concurrency
      outcomes: [ok]
      transitions: {ok: done}
      conditions:
        - outcome: ok
          when: {b: done}
      states:
        - name: b
          implementation: Log
)");
  EXPECT_TRUE(r.ok());
  return to_json(r.document);
}

/// `json` with the value at `pointer` replaced (or added), or removed when `value` is discarded.
Value with(Value json, const std::string& pointer, const Value& value) {
  const Value::json_pointer p(pointer);
  if (value.is_discarded()) {
    json[p.parent_pointer()].erase(p.back());
  } else {
    json[p] = value;
  }
  return json;
}

struct Broken {
  std::string pointer;  ///< where the document is broken
  Value value;          ///< what is put there (discarded: the member is removed)
  std::string code;
  std::string at;    ///< the JSON Pointer the diagnostic must name
  std::string says;  ///< a part of its message
};

}  // namespace

TEST(JsonReading, EveryDocumentReadsTheSameFromJsonAsFromYaml) {
  const auto documents = every_document();
  ASSERT_GE(documents.size(), 12u);
  std::size_t readable = 0;
  for (const auto& [name, yaml] : documents) {
    SCOPED_TRACE(name);
    const ParseResult original = parse_document(yaml, name);
    if (!original.ok()) continue;  // some tests' documents are broken on purpose
    ++readable;
    const ParseResult from_yaml = parse_document(write_document(original.document));
    const Value json = to_json(original.document);
    const ParseResult from_json = document_from_json(json);
    ASSERT_TRUE(from_yaml.ok());
    ASSERT_TRUE(from_json.ok()) << format(from_json.diagnostics.front());
    EXPECT_EQ(from_json.document, from_yaml.document);
    EXPECT_EQ(from_json.document, original.document);
    EXPECT_EQ(to_json(from_json.document), json);
    EXPECT_EQ(document_hash(from_json.document), document_hash(from_yaml.document));
    // The JSON as it crosses the link: its text, read back.
    EXPECT_EQ(document_from_json(Value::parse(json.dump())).document, original.document);
  }
  EXPECT_GE(readable, 10u);
}

TEST(JsonReading, GeneratedDocumentsReadTheSameFromJsonAsFromYaml) {
  for (const std::size_t n : {10u, 1000u}) {
    const Document d = generate_document(n);
    const ParseResult from_json = document_from_json(to_json(d));
    ASSERT_TRUE(from_json.ok());
    EXPECT_EQ(from_json.document, d);
    EXPECT_EQ(from_json.document, parse_document(write_document(d)).document);
  }
}

TEST(JsonReading, TheHashIsFnv1aOfTheSortedCompactJson) {
  // document_hash streams the bytes of to_json(d).dump() without building them: the same bytes.
  const auto fnv = [](const std::string& text) {
    std::uint64_t h = 14695981039346656037ull;
    for (const char c : text) h = (h ^ static_cast<std::uint8_t>(c)) * 1099511628211ull;
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return std::string(buf);
  };
  for (const auto& [name, yaml] : every_document()) {
    const ParseResult r = parse_document(yaml, name);
    if (!r.ok()) continue;
    EXPECT_EQ(document_hash(r.document), fnv(to_json(r.document).dump())) << name;
  }
  Document d = generate_document(100);
  d.description = "quotes \" and \\ backslashes, a tab\t, UTF-8: caf\xc3\xa9, \xe2\x9c\x93";
  d.root.states[0].transitions.push_back({"done", "group2", {}});  // a repeated key: the last one counts
  d.root.states[0].container.states[3].remapping.insert(d.root.states[0].container.states[3].remapping.begin(),
                                                        {"zeta", "z", {}});  // not in key order
  // Numbers as dump() writes them: whole floats with ".0", exponents, what is not finite as null.
  d.root.states[1].position = Position{1e300, -0.1};
  d.root.states[2].position = Position{std::numeric_limits<double>::quiet_NaN(), 3.0};
  d.userdata.push_back({"many", Value::array({1e-7, -12, 18446744073709551615ull, 2.5, true, nullptr}), {}});
  d.userdata.push_back({"nested", Value{{"b", 1}, {"a", {{"$param", "x"}}}}, {}});
  d.parameters[0].max = std::numeric_limits<double>::infinity();
  EXPECT_EQ(document_hash(d), fnv(to_json(d).dump()));
}

TEST(JsonReading, DocumentsAreEqualWhateverTheOrderOfTheirMaps) {
  const ParseResult a = parse_document(
      "format: 1\nname: A\nuserdata: {x: 1, y: 2}\nroot:\n  container: state_machine\n  initial: s\n  states:\n"
      "    - name: s\n      implementation: Log\n      transitions: {done: done, failed: failed}\n");
  const ParseResult b = parse_document(
      "format: 1\nname: A\nuserdata: {y: 2, x: 1}\nroot:\n  container: state_machine\n  initial: s\n  states:\n"
      "    - name: s\n      implementation: Log\n      transitions: {failed: failed, done: done}\n");
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a.document, b.document);
  Document c = b.document;
  c.root.states[0].transitions[0].target = "done";
  EXPECT_NE(a.document, c);
  c = b.document;
  c.root.states[0].transitions.push_back({"done", "done", {}});
  EXPECT_NE(a.document, c);
}

TEST(JsonReading, EveryMistakeNamesItsJsonPointerAndWhatIsExpected) {
  const Value discard = Value::value_t::discarded;
  const std::vector<Broken> cases = {
      // the document
      {"/format", "one", "format-unsupported", "/format", "positive whole number such as 1, not the string \"one\""},
      {"/format", 7, "format-unsupported", "/format", "update Tandem"},
      {"/format", discard, "format-missing", "", R"(add "format": 1)"},
      {"/root", discard, "missing-field", "", "no 'root'"},
      {"/nmae", "x", "unknown-key", "/nmae", "did you mean 'name'?"},
      {"/name", 3, "wrong-type", "/name", "name must be a string, not the number 3"},
      {"/description", Value::array(), "wrong-type", "/description", "description must be a string, not an array"},
      {"/tags", Value::object(), "wrong-type", "/tags", "tags must be an array, not an object"},
      {"/tags", {"a", true}, "wrong-type", "/tags/1", "tags items must be a string, not true"},
      {"/name", {{"$param", "speed"}}, "yaml-unsupported", "/name", R"({"$param": NAME} applies to parameter values)"},
      // behavior parameters
      {"/parameters/0/type", "float", "bad-value", "/parameters/0/type", "enum, number, integer, bool, text or yaml"},
      {"/parameters/0/type", discard, "missing-field", "/parameters/0", "has no type"},
      {"/parameters/0/min", "low", "wrong-type", "/parameters/0/min", "min must be a number, not the string \"low\""},
      {"/parameters/0/optoins", Value::array(), "unknown-key", "/parameters/0/optoins", "did you mean 'options'?"},
      {"/parameters", Value::object(), "wrong-type", "/parameters", "parameters must be an array, not an object"},
      // interface and userdata
      {"/interface/outcomes", "done", "wrong-type", "/interface/outcomes", "must be an array, not the string \"done\""},
      {"/interface/inputs", Value::array(), "unknown-key", "/interface/inputs", "(known: outcomes, input_keys"},
      {"/userdata", Value::array(), "wrong-type", "/userdata", "userdata must be an object, not an array"},
      {"/userdata/count",
       {{"$param", "speed"}},
       "yaml-unsupported",
       "/userdata/count",
       "not to the default of 'count'"},
      // the root container
      {"/root/container", discard, "missing-field", "/root", "does not say its kind"},
      {"/root/container", "sequence", "bad-value", "/root/container", "state_machine, concurrency or priority"},
      {"/root/outcomes", {"x"}, "key-not-allowed", "/root/outcomes", "write them under 'interface:'"},
      {"/root/states", Value::object(), "wrong-type", "/root/states", "states must be an array, not an object"},
      {"/root/layout/outcomes/done",
       {1, 2, 3},
       "wrong-type",
       "/root/layout/outcomes/done",
       "two numbers [x, y], not 3"},
      {"/root/layout/notes/0/size", "big", "wrong-type", "/root/layout/notes/0/size",
       "the note size must be two numbers [x, y], not the string \"big\""},
      {"/root/layout/notes/0/colour", "red", "unknown-key", "/root/layout/notes/0/colour", "not a key of a note"},
      {"/root/layout/grid", true, "unknown-key", "/root/layout/grid", "not a key of layout"},
      // a state
      {"/root/states/0/rate", "fast", "wrong-type", "/root/states/0/rate",
       "rate must be a number, not the string \"fast\""},
      {"/root/states/0/position",
       {1, "y"},
       "wrong-type",
       "/root/states/0/position/1",
       "position coordinates must be a number"},
      {"/root/states/0/transitons", Value::object(), "unknown-key", "/root/states/0/transitons",
       "did you mean 'transitions'?"},
      {"/root/states/0/transitions",
       {"inner"},
       "wrong-type",
       "/root/states/0/transitions",
       "transitions must be an object, not an array"},
      {"/root/states/0/transitions/done", 1, "wrong-type", "/root/states/0/transitions/done",
       "transitions of 'done' must be a string, not the number 1"},
      {"/root/states/0/autonomy/done", "medium", "bad-value", "/root/states/0/autonomy/done", "off, low, high or full"},
      {"/root/states/0/parameters/text",
       {{"$param", ""}},
       "bad-value",
       "/root/states/0/parameters/text",
       "needs the name of a behavior parameter"},
      {"/root/states/0/behavior", "Other", "state-kind", "/root/states/0", "more than one of"},
      {"/root/states/0/implementation", discard, "state-kind", "/root/states/0", "says neither"},
      {"/root/states/0/states", Value::array(), "key-not-allowed", "/root/states/0/states",
       "'states' does not apply to a state of an implementation"},
      {"/root/states/1/rate", 5, "key-not-allowed", "/root/states/1/rate", "does not apply to a concurrency container"},
      {"/root/states/1/conditions/0/when", discard, "missing-field", "/root/states/1/conditions/0", "no 'when'"},
      {"/root/states/1/conditions/0/if", "x", "unknown-key", "/root/states/1/conditions/0/if",
       "not a key of a concurrency"},
      {"/root/states/1/conditions/0/when/b",
       {"done"},
       "wrong-type",
       "/root/states/1/conditions/0/when/b",
       "when of 'b' must be a string, not an array"},
      {"/root/states/1/states/0/name", Value::object(), "wrong-type", "/root/states/1/states/0/name",
       "the state name must be a string, not an object"},
      // keys that need escaping in a pointer
      {"/root/states/0/a~1b", 1, "unknown-key", "/root/states/0/a~1b", "'a/b' is not a key of a state"},
      {"/root/states/0/a~0b", 1, "unknown-key", "/root/states/0/a~0b", "'a~b' is not a key of a state"},
  };
  const Value base = valid_json();
  ASSERT_TRUE(document_from_json(base).ok());
  for (const auto& c : cases) {
    SCOPED_TRACE(c.pointer + " = " + (c.value.is_discarded() ? "(removed)" : c.value.dump()));
    const ParseResult r = document_from_json(with(base, c.pointer, c.value), "switch");
    ASSERT_EQ(r.diagnostics.size(), 1u) << (r.diagnostics.empty() ? "" : format(r.diagnostics[1]));
    const Diagnostic& d = r.diagnostics.front();
    EXPECT_EQ(d.code, c.code) << format(d);
    EXPECT_EQ(d.pointer, c.at) << format(d);
    EXPECT_FALSE(d.where.known()) << "a JSON document has no lines: " << format(d);
    EXPECT_EQ(d.file, "switch");
    EXPECT_NE(d.message.find(c.says), std::string::npos) << d.message;
  }
}

TEST(JsonReading, NotADocumentAtAll) {
  for (const Value& v : {Value(42), Value::array(), Value("format: 1"), Value()}) {
    const ParseResult r = document_from_json(v);
    ASSERT_EQ(r.diagnostics.size(), 1u) << v.dump();
    EXPECT_EQ(r.diagnostics[0].code, "wrong-type");
    EXPECT_EQ(r.diagnostics[0].pointer, "");
    EXPECT_NE(r.diagnostics[0].message.find(R"(must be an object with "format": 1)"), std::string::npos)
        << r.diagnostics[0].message;
  }
}

TEST(JsonReading, SeveralMistakesAreReportedInOnePass) {
  Value j = valid_json();
  j["name"] = 1;
  j["root"]["states"][0]["rate"] = "fast";
  j["root"]["states"][1]["outcomes"] = "ok";
  const ParseResult r = document_from_json(j);
  ASSERT_EQ(r.diagnostics.size(), 3u);
  EXPECT_EQ(r.diagnostics[0].pointer, "/name");
  EXPECT_EQ(r.diagnostics[1].pointer, "/root/states/0/rate");
  EXPECT_EQ(r.diagnostics[2].pointer, "/root/states/1/outcomes");
}

TEST(JsonReading, DeepNestingIsRefusedWithItsPointer) {
  Value j = valid_json();
  Value deep = 1;
  for (int i = 0; i < 80; ++i) deep = Value::array({deep});
  j["userdata"]["count"] = deep;
  const ParseResult r = document_from_json(j);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].code, "wrong-type");
  EXPECT_EQ(r.diagnostics[0].pointer.rfind("/userdata/count/0/0/", 0), 0u) << r.diagnostics[0].pointer;
  EXPECT_NE(r.diagnostics[0].message.find("nested too deeply"), std::string::npos);
}

TEST(JsonReading, DiagnosticsShowThePointerLikeAUriFragment) {
  Value j = valid_json();
  j["root"]["states"][0]["rate"] = "fast";
  const ParseResult r = document_from_json(j, "switch of 'Valid'");
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(
      format(r.diagnostics[0]),
      "switch of 'Valid'#/root/states/0/rate: error: rate must be a number, not the string \"fast\" [wrong-type]");
  EXPECT_EQ(to_json(r.diagnostics)[0]["pointer"], "/root/states/0/rate");
}

TEST(JsonReading, IsJsonOfTellsWhetherAJsonIsExactlyTheDocumentsJson) {
  for (const auto& [name, yaml] : every_document()) {
    const ParseResult r = parse_document(yaml, name);
    if (r.ok()) {
      EXPECT_TRUE(is_json_of(to_json(r.document), r.document)) << name;
    }
  }
  const Value base = valid_json();
  const Document d = document_from_json(base).document;
  // A patch made by diffing two versions' JSON gives exactly the new version's JSON.
  Document edited = d;
  edited.description = "edited";
  edited.root.states[0].transitions[0].target = "done";
  Value patched = base;
  patched.patch_inplace(Value::diff(base, to_json(edited)));
  EXPECT_TRUE(is_json_of(patched, edited));
  EXPECT_FALSE(is_json_of(patched, d));
  // Numbers are compared as numbers: 2 and 2.0 are the same rate.
  EXPECT_TRUE(is_json_of(with(base, "/root/states/0/rate", 2), d));
  // What reads as the same document but is not its JSON.
  const Value discard = Value::value_t::discarded;
  for (const auto& [pointer, value] : std::vector<std::pair<std::string, Value>>{
           {"/tags", Value::array()},
           {"/date", ""},
           {"/description", discard},
           {"/root/states/0/remapping", Value::object()},
           {"/root/states/0/position", {3, 4, 5}},
           {"/root/states/0/position", {3}},
           {"/root/states/0/name", "b"},
           {"/root/states/2", {{"name", "c"}, {"implementation", "Log"}}},
       }) {
    EXPECT_FALSE(is_json_of(with(base, pointer, value), d)) << pointer;
  }
  EXPECT_FALSE(is_json_of(Value::array(), d));
  EXPECT_FALSE(is_json_of(Value(), d));
}
