// Writing behavior documents: canonical (same model, same bytes), minimal diffs, atomic saves, and
// round trips that keep every field, the editor's layout included.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "tandem/model/generate.hpp"
#include "tandem/model/yaml.hpp"

using namespace tandem;
using namespace tandem::model;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> example_files() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(TANDEM_SOURCE_DIR) / "examples" / "behaviors")) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// Lines of `b` that differ from `a` at the same position (for edits that keep the line count).
std::size_t changed_lines(const std::string& a, const std::string& b) {
  const auto la = lines_of(a), lb = lines_of(b);
  if (la.size() != lb.size()) return std::max(la.size(), lb.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < la.size(); ++i) n += la[i] != lb[i];
  return n;
}

Document round_trip(const Document& d) {
  const std::string text = write_document(d);
  ParseResult r = parse_document(text, "round-trip.yaml");
  EXPECT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : format(r.diagnostics.front())) << "\n" << text;
  return std::move(r.document);
}

fs::path temp_dir() {
  fs::path dir = fs::temp_directory_path() / ("tandem-model-write-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST(Writing, EveryExampleSurvivesTheRoundTrip) {
  const auto files = example_files();
  ASSERT_GE(files.size(), 4u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const ParseResult original = load_document(f);
    ASSERT_TRUE(original.ok()) << format(original.diagnostics.front());
    const Document again = round_trip(original.document);
    EXPECT_EQ(again, original.document);
    // The canonical text is a fixed point: writing what was read back gives the same bytes.
    EXPECT_EQ(write_document(again), write_document(original.document));
  }
}

TEST(Writing, TheLayoutSurvives) {
  const ParseResult r = load_document(fs::path(TANDEM_SOURCE_DIR) / "examples/behaviors/watch_battery.yaml");
  ASSERT_TRUE(r.ok());
  const Document again = round_trip(r.document);
  const model::State* inner = again.root.find("drive_and_watch");
  ASSERT_NE(inner, nullptr);
  ASSERT_EQ(inner->container.layout.notes.size(), 1u);
  EXPECT_EQ(inner->container.layout.notes[0].text,
            "The first condition that holds wins:\narriving ends the watch as well.");
  EXPECT_EQ(inner->container.layout.notes[0].size, (Position{260, 60}));
  EXPECT_EQ(inner->position, (Position{40, 40}));
}

TEST(Writing, AGeneratedModelSurvivesTheRoundTrip) {
  const Document d = generate_document(200);
  EXPECT_EQ(round_trip(d), d);
}

TEST(Writing, SameModelSameBytes) {
  const Document d = generate_document(100);
  const std::string a = write_document(d);
  const Document copy = d;
  EXPECT_EQ(write_document(copy), a);
  EXPECT_EQ(a.rfind("format: 1\nname: ", 0), 0u) << "the format version comes first";
}

TEST(Writing, ASmallEditGivesASmallDiff) {
  Document d = generate_document(100);
  const std::string before = write_document(d);
  d.root.states[3].container.states[4].transitions[0].target = "step7";
  EXPECT_EQ(changed_lines(before, write_document(d)), 1u);
  d.root.states[5].position = Position{1, 2};
  d.root.states[5].container.states[0].parameters[0].literal = 9.5;
  EXPECT_EQ(changed_lines(before, write_document(d)), 3u);
}

TEST(Writing, KeyOrderIsFixed) {
  const std::string text = write_document(generate_document(10));
  const std::vector<std::string_view> order{"format:", "name:",       "description:", "author:",   "date:",
                                            "tags:",   "parameters:", "interface:",   "userdata:", "root:"};
  std::size_t at = 0;
  for (auto key : order) {
    const std::size_t next = text.find("\n" + std::string(key));
    const std::size_t found = key == "format:" ? 0 : next;
    ASSERT_NE(found, std::string::npos) << key;
    EXPECT_GE(found, at) << key;
    at = found;
  }
}

TEST(Writing, AwkwardTextAndValuesReadBackTheSame) {
  std::mt19937 rng(7);
  const std::vector<std::string> pieces{"a",           " ",   ":",  "#",   "- ",   "\n",   "\t",       "\"",
                                        "'",           "\\",  "{",  "}",   "[",    "]",    ",",        "&x",
                                        "*y",          "!",   "%",  "@",   "`",    "|",    ">",        "?",
                                        "é",           "日",  "\r", "...", "---",  "~",    "null",     "true",
                                        "0x10",        "1e3", ".5", "-",   "\x01", "\x7f", "\xc2\x85", "\xe2\x80\xa8",
                                        "\xef\xbb\xbf"};
  std::uniform_int_distribution<std::size_t> piece(0, pieces.size() - 1), count(0, 6);
  const auto random_text = [&] {
    std::string s;
    for (std::size_t n = count(rng); n > 0; --n) s += pieces[piece(rng)];
    return s;
  };
  for (int round = 0; round < 300; ++round) {
    Document d;
    d.name = random_text();
    d.description = random_text();
    d.author = random_text();
    d.date = random_text();
    d.tags = {random_text(), random_text()};
    d.interface.outcomes = {{random_text()}};
    Value object = Value::object();
    object[random_text()] = random_text();
    object[random_text()] = Value::array({random_text(), 1, 2.5, nullptr, true, Value::object(), Value::array()});
    d.userdata = {{random_text() + "1", object}, {random_text() + "2", Value(random_text())}, {"n", Value(-0.0)}};
    d.root.initial = {random_text()};
    d.root.layout.notes.push_back({random_text(), {1.25, -3}, std::nullopt});
    model::State s;
    s.name = random_text();
    s.implementation = random_text();
    s.parameters = {{random_text(), Value(random_text()), "", {}}, {"r", Value(), random_text() + "x", {}}};
    s.transitions = {{random_text(), random_text()}};
    s.remapping = {{random_text(), random_text()}};
    s.autonomy = {{random_text(), Autonomy::full}};
    d.root.states.push_back(s);
    const Document again = round_trip(d);
    ASSERT_EQ(again, d) << write_document(d);
  }
}

TEST(Writing, NumbersKeepTheirType) {
  Document d;
  d.interface.outcomes = {{"done"}};
  d.userdata = {{"i", Value(3)},
                {"f", Value(3.0)},
                {"big", Value(18446744073709551615ull)},
                {"neg", Value(-12)},
                {"tiny", Value(1e-300)},
                {"third", Value(1.0 / 3.0)},
                {"inf", Value(std::numeric_limits<double>::infinity())}};
  const Document again = round_trip(d);
  EXPECT_TRUE(again.userdata[0].value.is_number_integer());
  EXPECT_TRUE(again.userdata[1].value.is_number_float());
  EXPECT_EQ(again.userdata[2].value.get<std::uint64_t>(), 18446744073709551615ull);
  EXPECT_EQ(again.userdata[5].value.get<double>(), 1.0 / 3.0);
  EXPECT_EQ(again, d);
}

TEST(Saving, WritesAtomicallyAndLeavesNoTemporaryFile) {
  const fs::path dir = temp_dir();
  const fs::path file = dir / "behavior.yaml";
  const Document d = generate_document(30);
  save_document(d, file);
  ParseResult r = load_document(file);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.document, d);
  // Overwrite with another model: the file holds the new one, whole.
  const Document e = generate_document(50);
  save_document(e, file);
  r = load_document(file);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.document, e);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u) << "a temporary file was left behind";
  fs::remove_all(dir);
}

TEST(Saving, AFailedSaveLeavesTheOldFileAsItWas) {
  EXPECT_THROW(save_document(generate_document(10), "/nonexistent/dir/behavior.yaml"), fs::filesystem_error);
  const fs::path dir = temp_dir();
  const fs::path target = dir / "occupied";
  fs::create_directories(target / "inside");  // a directory where the file should go: rename fails
  EXPECT_THROW(save_document(generate_document(10), target), fs::filesystem_error);
  EXPECT_TRUE(fs::is_directory(target / "inside"));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u) << "a temporary file was left behind";
  fs::remove_all(dir);
}
