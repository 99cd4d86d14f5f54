// The generator: the shape of the generated source, the embedded model and its extraction by
// markers, manual sections kept byte for byte across model changes, and every way regeneration
// refuses to lose someone's code.
#include <gtest/gtest.h>

#include <sstream>

#include "support.hpp"
#include "tandem/codegen/generate.hpp"
#include "tandem/core/error.hpp"
#include "tandem/model/json.hpp"

using namespace tandem;
using namespace tandem::codegen;
using namespace tandem::codegen::testing;

namespace {

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "no '" << from << "' in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The text of the manual section `name` of `source` ("<missing>" when it has none).
std::string section_text(const std::string& source, const std::string& name) {
  for (const auto& s : manual_sections(source)) {
    if (s.name == name) return s.text;
  }
  return "<missing>";
}

/// What `f` throws, or "" when it does not.
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const LogicError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Generate, BuildsTheBehaviorWithTheBuilderApi) {
  const model::Document d = load(examples_dir / "hello_world.yaml");
  const std::string source = generate_source(d);
  EXPECT_TRUE(is_generated(source));
  EXPECT_TRUE(contains(source, "#include <tandem/codegen/behavior_plugin.hpp>\n"));
  EXPECT_TRUE(contains(source, "namespace hello_world_behavior {\n"));
  EXPECT_TRUE(
      contains(source,
               "  return StateMachineBuilder()\n"
               "      .outcomes({\"finished\"})\n"
               "      .initial(\"greet\")\n"
               "      .add(\"greet\", ctx.state(\"Log\"),\n"
               "           {{\"text\", ctx.parameter(\"greeting\")}, {\"severity\", ctx.parameter(\"tone\")}},\n"
               "           {.transitions = {{\"done\", \"wait\"}}})\n"
               "      .add(\"wait\", ctx.state(\"Wait\"), {{\"seconds\", ctx.parameter(\"pause\")}}, "
               "{.transitions = {{\"done\", \"goodbye\"}}})\n"))
      << source;
  EXPECT_TRUE(contains(source,
                       "      .add(\"goodbye\", ctx.state(\"Log\"), {{\"text\", \"Goodbye.\"}}, "
                       "{.transitions = {{\"done\", \"finished\"}}})\n"
                       "      .build();\n"))
      << source;
  EXPECT_TRUE(contains(source, "TANDEM_COMPILED_BEHAVIOR(\"Hello World\", model, \"" + model::document_hash(d) +
                                   "\", build, register_states);\n"));
}

TEST(Generate, EveryContainerKindEmbeddingAndOption) {
  const std::string battery = generate_source(load(examples_dir / "watch_battery.yaml"));
  // Each nested container has a function of its own, defined before it is used, called where it is added.
  EXPECT_TRUE(contains(battery,
                       "std::unique_ptr<Container> build_drive_and_watch_watch_alert(const codegen::Build& ctx) {\n"
                       "  return StateMachineBuilder()\n"
                       "      .priority()\n"));
  EXPECT_LT(battery.find("build_drive_and_watch_watch_alert(const"), battery.find("build_drive_and_watch_watch(const"));
  EXPECT_LT(battery.find("build_drive_and_watch_watch(const"), battery.find("build_drive_and_watch(const"));
  EXPECT_TRUE(contains(battery, "  return ConcurrencyBuilder()\n"));
  EXPECT_TRUE(contains(battery, "      .condition(\"arrived\", {{\"drive\", \"done\"}})\n"));
  EXPECT_TRUE(contains(battery,
                       "      .add(\"drive_and_watch\", build_drive_and_watch(ctx),\n"
                       "           {.transitions = {{\"arrived\", \"report\"}, {\"aborted\", \"aborted\"}}})\n"));
  EXPECT_TRUE(contains(battery, ".rate_hz = 20.0}"));
  EXPECT_TRUE(contains(battery, ".autonomy = {{\"abort\", Autonomy::full}}"));
  EXPECT_TRUE(contains(battery, "{\"outcomes\", Value::array({\"resume\", \"abort\"})}"));
  EXPECT_TRUE(contains(battery, "      .userdata(\"battery\", 100)\n"));

  const std::string site = generate_source(load(examples_dir / "inspect_site.yaml"));
  EXPECT_TRUE(contains(site,
                       ".add(\"greet\", ctx.embed(\"Hello World\", {{\"greeting\", \"Starting the site "
                       "inspection.\"}, {\"pause\", 0}}),"));
  EXPECT_TRUE(contains(site, "ctx.embed(\"Collect Samples\", {})"));
}

TEST(Generate, EmbedsTheDocumentAndExtractsItByItsMarkers) {
  for (const char* name : {"hello_world", "collect_samples", "watch_battery", "inspect_site"}) {
    SCOPED_TRACE(name);
    const model::Document d = load(examples_dir / (std::string(name) + ".yaml"));
    const std::string source = generate_source(d);
    const auto embedded = extract_document(source);
    ASSERT_TRUE(embedded);
    EXPECT_EQ(*embedded, model::write_document(d));
    const model::ParseResult again = model::parse_document(*embedded);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again.document, d);
    EXPECT_EQ(model::document_hash(again.document), model::document_hash(d));
  }
  EXPECT_FALSE(extract_document("int main() {}\n"));
  EXPECT_FALSE(extract_document("// [model]\nconstexpr char model[] = \"unterminated\";\n"));
}

TEST(Generate, ExtractionIgnoresWhatManualSectionsHold) {
  const model::Document d = load(examples_dir / "hello_world.yaml");
  const std::string decoy =
      "// [model] a copy someone pasted\nconstexpr char old[] = R\"tandem-model(\nname: Old\n)tandem-model\";\n";
  const std::string source = generate_source(d, {{"helpers", decoy}});
  EXPECT_EQ(section_text(source, "helpers"), decoy);
  EXPECT_EQ(extract_document(source), model::write_document(d));
}

TEST(Generate, TheSameModelAndSectionsGiveTheSameBytes) {
  const model::Document d = load(examples_dir / "collect_samples.yaml");
  const std::string source = generate_source(d, {{"includes", "#include <cmath>\n"}});
  EXPECT_EQ(generate_source(d, {{"includes", "#include <cmath>\n"}}), source);
  EXPECT_EQ(regenerate_source(source, d), source);
}

TEST(Generate, ManualSectionsSurviveAModelChangeByteForByte) {
  const model::Document before = load(tutorial_dir / "patrol.yaml");
  const model::Document after = load(data_dir / "patrol_v2" / "patrol.yaml");
  ASSERT_NE(before, after);

  // An expert edits every section: odd whitespace, a blank line, tabs, CR LF, UTF-8.
  std::string source = generate_source(before);
  const std::vector<ManualSection> edits{
      {"includes", "#include <cmath>  \n\n#include <string>\t\n"},
      {"helpers", "// Grüße\r\nclass Survey;\n\n\n  int   odd_spacing = 1 ;\n"},
      {"states", "  states.add<Survey>(\"Survey\");   \n"},
      {"creation", "\tif (ctx.parameters().empty()) throw LogicError(\"no parameters\");\n"},
  };
  for (const auto& e : edits) {
    const std::string old_text = section_text(source, e.name);
    ASSERT_EQ(old_text, "") << "a fresh section is empty";
    const auto end = source.find("// [/manual " + e.name + "]");
    const auto line_start = source.rfind('\n', end) + 1;
    source.insert(line_start, e.text);
  }
  ASSERT_EQ(manual_sections(source), edits);

  const std::string regenerated = regenerate_source(source, after);
  EXPECT_EQ(manual_sections(regenerated), edits) << "every manual section is kept byte for byte";
  EXPECT_EQ(extract_document(regenerated), model::write_document(after)) << "the new model is embedded";
  EXPECT_TRUE(contains(regenerated,
                       "      .add(\"home\", ctx.state(\"LogKey\"),\n           {{\"text\", \"Returning to {}.\"}},\n"))
      << "the code follows the new model";
  EXPECT_TRUE(contains(regenerated, "      .userdata(\"base\", \"the dock\")\n"));
  EXPECT_FALSE(contains(regenerated, "\"Surveyed {} checkpoints.\""));
  EXPECT_TRUE(contains(regenerated, model::document_hash(after)));
  EXPECT_FALSE(contains(regenerated, model::document_hash(before)));
  // The regenerated file is what the generator writes for the new model with those sections.
  EXPECT_EQ(regenerated, generate_source(after, edits));
  EXPECT_EQ(regenerate_source(regenerated, after), regenerated);
}

TEST(Generate, RefusesToOverwriteAnEditedGeneratedPart) {
  const model::Document d = load(examples_dir / "hello_world.yaml");
  const std::string source = generate_source(d, {{"helpers", "int mine = 1;\n"}});
  const std::string edited = replace_once(source, "{{\"text\", \"Goodbye.\"}}", "{{\"text\", \"Bye.\"}}");
  const std::string why = error_of([&] { (void)regenerate_source(edited, d); });
  EXPECT_TRUE(contains(why, "its generated part was edited at line ")) << why;
  EXPECT_TRUE(contains(why, "--force")) << why;
  const auto line = std::to_string(std::count(edited.begin(), edited.begin() + edited.find("Bye."), '\n') + 1);
  EXPECT_TRUE(contains(why, "line " + line + ":")) << why << " (expected line " << line << ")";

  const std::string forced = regenerate_source(edited, d, true);
  EXPECT_EQ(forced, source) << "--force rewrites the generated part and keeps the sections";

  // An edit of the embedded model counts as an edit too.
  const std::string model_edit = replace_once(source, "text: Goodbye.", "text: Bye.");
  EXPECT_TRUE(contains(error_of([&] { (void)regenerate_source(model_edit, d); }), "generated part was edited"));
  // So does a file from another generator version.
  const std::string old =
      replace_once(source, "// generator " + std::to_string(generator_version) + ")", "// generator 0)");
  EXPECT_TRUE(contains(error_of([&] { (void)regenerate_source(old, d); }), "generator version 0"));
}

TEST(Generate, RefusesFilesItDidNotWriteAndBrokenMarkers) {
  const model::Document d = load(examples_dir / "hello_world.yaml");
  EXPECT_TRUE(contains(error_of([&] { (void)regenerate_source("int main() { return 0; }\n", d); }),
                       "not written by tandem codegen"));
  const std::string source = generate_source(d);

  const std::string unclosed = replace_once(source, "// [/manual helpers]\n", "");
  EXPECT_TRUE(
      contains(error_of([&] { (void)regenerate_source(unclosed, d, true); }), "begins inside section 'helpers'"));
  const std::string never = replace_once(source, "  // [/manual creation]\n", "");
  EXPECT_TRUE(contains(error_of([&] { (void)manual_sections(never); }), "manual section 'creation' is never closed"));
  const std::string orphan = replace_once(source, "// [manual includes] Your #include lines.\n", "");
  EXPECT_TRUE(contains(error_of([&] { (void)manual_sections(orphan); }), "ends here but never began"));
  const std::string twice =
      replace_once(source, "namespace hello_world_behavior {",
                   "// [manual includes]\n// [/manual includes]\nnamespace hello_world_behavior {");
  EXPECT_TRUE(contains(error_of([&] { (void)manual_sections(twice); }), "appears twice"));
  const std::string crossed = replace_once(source, "// [/manual includes]", "// [/manual helpers]");
  EXPECT_TRUE(contains(error_of([&] { (void)manual_sections(crossed); }), "closes section 'includes'"));
  const std::string unknown = replace_once(source, "namespace hello_world_behavior {",
                                           "// [manual tweaks]\n// [/manual tweaks]\nnamespace "
                                           "hello_world_behavior {");
  const std::string why = error_of([&] { (void)regenerate_source(unknown, d, true); });
  EXPECT_TRUE(contains(why, "no manual section 'tweaks'")) << why;
  EXPECT_TRUE(contains(why, "includes, helpers, states, creation")) << why;

  // The message names the line.
  const std::size_t line =
      static_cast<std::size_t>(std::count(source.begin(), source.begin() + source.find("// [manual creation]"), '\n')) +
      1;
  EXPECT_TRUE(contains(error_of([&] { (void)manual_sections(never); }), "line " + std::to_string(line) + ":"));
}

TEST(Generate, ValuesBecomeLiteralsOfTheSameType) {
  const std::string values = generate_source(load(data_dir / "values.yaml"));
  EXPECT_TRUE(contains(values, ".userdata(\"text\", \"say \\\"hi\\\" \\\\ then\\ttab\\r\\n end\")"));
  EXPECT_TRUE(contains(values, ".userdata(\"control\", \"\\001\\177 bell \\007\")"));
  EXPECT_TRUE(contains(values, ".userdata(\"utf8\", \"Grüße, 日本, 🤖\")"));
  EXPECT_TRUE(contains(values, ".userdata(\"small\", std::numeric_limits<std::int64_t>::min())"));
  EXPECT_TRUE(contains(values, ".userdata(\"huge\", std::uint64_t{18446744073709551615u})"));
  EXPECT_TRUE(contains(values, ".userdata(\"tenth\", 0.1)"));
  EXPECT_TRUE(contains(values, ".userdata(\"minus_zero\", -0.0)"));
  EXPECT_TRUE(contains(values, ".userdata(\"whole\", 2.0)"));
  EXPECT_TRUE(contains(values, ".userdata(\"infinite\", std::numeric_limits<double>::infinity())"));
  EXPECT_TRUE(contains(values, ".userdata(\"nothing\", nullptr)"));
  EXPECT_TRUE(contains(values, ".userdata(\"empty_map\", Value::object())"));
  EXPECT_TRUE(contains(values,
                       ".userdata(\"list\", Value::array({1, \"two\", 3.5, Value::array({4, Value::array({5})}), "
                       "Value::object({{\"six\", 6}})}))"));
  // The description goes into no comment (a newline in it would end one): only the name does.
  std::istringstream lines(values);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("//", 0) == 0) {
      EXPECT_FALSE(contains(line, "newlines")) << line;
    }
  }
}

TEST(Generate, TheRawStringHoldsAnyModelOrRefusesIt) {
  model::Document d = load(examples_dir / "hello_world.yaml");
  // In a quoted YAML string the quote is escaped: the delimiter cannot end the raw string early.
  d.description = "ends early: )tandem-model\" and then C++";
  EXPECT_EQ(extract_document(generate_source(d)), model::write_document(d));
  // A note is written as a block of lines, as it is: that one the generator refuses.
  model::Note note;
  note.text = "two lines\n)tandem-model\" and then C++";
  d.root.layout.notes.push_back(note);
  ASSERT_TRUE(contains(model::write_document(d), ")tandem-model\""));
  EXPECT_TRUE(contains(error_of([&] { (void)generate_source(d); }), "ends the raw string"));
}

TEST(Generate, IdentifiersOfBehaviorNames) {
  EXPECT_EQ(identifier_of("Hello World"), "hello_world");
  EXPECT_EQ(identifier_of("WatchBattery"), "watch_battery");
  EXPECT_EQ(identifier_of("  Inspect -- Site 2 "), "inspect_site_2");
  EXPECT_EQ(identifier_of("3D scan!"), "b3d_scan");
  EXPECT_EQ(identifier_of("Grüße"), "gr_e");
  EXPECT_TRUE(contains(error_of([] { (void)identifier_of("!?"); }), "no letter or digit"));
}

TEST(Generate, CheckedInSourcesAreWhatTheGeneratorWritesToday) {
  // The tutorial's patrol.cpp and B' of the switch tests are generated files with manual sections:
  // regenerating them from their documents changes nothing, and B' has the tutorial's sections.
  const std::string v1 = read_text(tutorial_dir / "patrol.cpp");
  const std::string v2 = read_text(data_dir / "patrol_v2" / "patrol.cpp");
  EXPECT_EQ(regenerate_source(v1, load(tutorial_dir / "patrol.yaml")), v1)
      << "regenerate it: tandem codegen examples/t02_compiled_behavior/patrol.yaml -o examples/t02_compiled_behavior";
  EXPECT_EQ(regenerate_source(v2, load(data_dir / "patrol_v2" / "patrol.yaml")), v2)
      << "regenerate it: tandem codegen tests/codegen/data/patrol_v2/patrol.yaml -o tests/codegen/data/patrol_v2";
  EXPECT_EQ(manual_sections(v2), manual_sections(v1));
  EXPECT_EQ(regenerate_source(v1, load(data_dir / "patrol_v2" / "patrol.yaml")), v2);
  EXPECT_NE(section_text(v1, "helpers").find("class Survey"), std::string::npos);
}

TEST(GenerateFiles, WritesSourcesAndACMakeProjectThenOnlyWhatChanged) {
  TempDir dir("files");
  const std::vector<model::Document> docs{load(examples_dir / "hello_world.yaml"),
                                          load(examples_dir / "watch_battery.yaml")};
  const GenerateReport first = generate_files(docs, {.directory = dir.path / "out"});
  ASSERT_EQ(first.files.size(), 3u);
  EXPECT_EQ(first.files[0].file, dir.path / "out" / "hello_world.cpp");
  EXPECT_EQ(first.files[1].file, dir.path / "out" / "watch_battery.cpp");
  EXPECT_EQ(first.files[2].file, dir.path / "out" / "CMakeLists.txt");
  for (const auto& f : first.files) EXPECT_EQ(f.action, GeneratedFile::Action::created);
  const std::string cmake = read_text(dir.path / "out" / "CMakeLists.txt");
  EXPECT_TRUE(contains(cmake, "tandem_add_behavior(behaviors SOURCES\n  hello_world.cpp\n  watch_battery.cpp\n)\n"));
  EXPECT_TRUE(contains(cmake, "find_package(Tandem 0.1 REQUIRED)"));

  // Again: nothing changes, not even a file's time, so nothing recompiles.
  const auto time = fs::last_write_time(dir.path / "out" / "hello_world.cpp");
  const GenerateReport second = generate_files(docs, {.directory = dir.path / "out"});
  ASSERT_EQ(second.files.size(), 2u) << "an existing CMakeLists.txt is left alone";
  for (const auto& f : second.files) EXPECT_EQ(f.action, GeneratedFile::Action::unchanged);
  EXPECT_EQ(fs::last_write_time(dir.path / "out" / "hello_world.cpp"), time);

  // A new behavior the existing CMakeLists.txt does not name gets a note.
  const GenerateReport third =
      generate_files({load(examples_dir / "collect_samples.yaml")}, {.directory = dir.path / "out"});
  ASSERT_EQ(third.notes.size(), 1u);
  EXPECT_TRUE(contains(third.notes[0], "does not name collect_samples.cpp"));
}

TEST(GenerateFiles, AnyErrorWritesNothing) {
  TempDir dir("files-error");
  const model::Document hello = load(examples_dir / "hello_world.yaml");
  (void)generate_files({hello}, {.directory = dir.path, .cmake = false});
  const std::string original = read_text(dir.path / "hello_world.cpp");
  write_text(dir.path / "hello_world.cpp", replace_once(original, "Goodbye.\"}}", "Bye.\"}}"));

  const std::vector<model::Document> docs{load(examples_dir / "watch_battery.yaml"), hello};
  const std::string why = error_of([&] { (void)generate_files(docs, {.directory = dir.path, .cmake = false}); });
  EXPECT_TRUE(contains(why, (dir.path / "hello_world.cpp").string() + ": its generated part was edited")) << why;
  EXPECT_FALSE(fs::exists(dir.path / "watch_battery.cpp")) << "nothing is written when one file fails";

  model::Document twin = hello;
  twin.name = "Hello  World!";
  const std::string same = error_of([&] {
    (void)generate_files({load(examples_dir / "collect_samples.yaml"), hello, twin},
                         {.directory = dir.path, .force = true});
  });
  EXPECT_TRUE(contains(same, "behaviors 'Hello World' and 'Hello  World!' would both be written here")) << same;
  EXPECT_FALSE(fs::exists(dir.path / "collect_samples.cpp"));
}
