// Garbage in: random bytes, truncated documents, wrong types everywhere, absurd nesting. Reading
// never crashes and never accepts garbage silently; what reads and checks clean also builds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "stand_ins.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/yaml.hpp"

using namespace tandem;
using namespace tandem::model;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> example_texts() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(fs::path(TANDEM_SOURCE_DIR) / "examples" / "behaviors")) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path());
    std::stringstream s;
    s << in.rdbuf();
    out.push_back(s.str());
  }
  return out;
}

/// Every diagnostic names a place when the text was not empty, says something, and is valid
/// UTF-8 (dumping it as JSON would throw otherwise).
void expect_sane(const ParseResult& r, const std::string& text) {
  EXPECT_NO_THROW((void)to_json(r.diagnostics).dump());
  for (const auto& d : r.diagnostics) {
    EXPECT_FALSE(d.message.empty());
    EXPECT_FALSE(d.code.empty());
    if (!text.empty() && d.code != "encoding-invalid") {
      EXPECT_TRUE(d.where.known()) << format(d);
    }
  }
}

/// Whatever reads and checks without errors must build; nothing may crash on the way.
void check_and_build(const ParseResult& r, const StateRegistry& registry) {
  if (!r.ok()) return;
  const auto diagnostics = check(r.document, registry);
  if (has_errors(diagnostics)) return;
  EXPECT_NO_THROW({ auto b = build_behavior(r.document, registry); }) << write_document(r.document);
}

}  // namespace

TEST(Garbage, RandomBytesNeverCrashTheReader) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 400);
  for (int i = 0; i < 3000; ++i) {
    std::string text(static_cast<std::size_t>(len(rng)), '\0');
    for (auto& c : text) c = static_cast<char>(byte(rng));
    const ParseResult r = parse_document(text, "random.yaml");
    EXPECT_FALSE(r.ok() && text.empty());
    expect_sane(r, text);
  }
}

TEST(Garbage, RandomYamlishTextNeverCrashesAndIsNeverAcceptedSilently) {
  // Tokens of the format shuffled into documents: mostly wrong, sometimes right.
  const std::vector<std::string> tokens{"format: 1\n",
                                        "root:\n",
                                        "  container: state_machine\n",
                                        "  states:\n",
                                        "    - name: a\n",
                                        "      implementation: Log\n",
                                        "      parameters:\n",
                                        "        text: hi\n",
                                        "      transitions: {done: finished}\n",
                                        "interface:\n",
                                        "  outcomes: [finished]\n",
                                        "  initial: a\n",
                                        "- x\n",
                                        "{",
                                        "}",
                                        "[",
                                        "]",
                                        ": ",
                                        "!param p\n",
                                        "&a ",
                                        "*a\n",
                                        "  ",
                                        "\t",
                                        "'",
                                        "\"",
                                        "#c\n",
                                        "---\n",
                                        "      container: concurrency\n",
                                        "      conditions:\n",
                                        "        - outcome: finished\n",
                                        "          when: {a: done}\n"};
  const StateRegistry registry = fixtures::generic_stand_ins();
  std::mt19937 rng(1);
  std::uniform_int_distribution<std::size_t> pick(0, tokens.size() - 1), count(1, 25);
  for (int i = 0; i < 3000; ++i) {
    std::string text;
    for (std::size_t n = count(rng); n > 0; --n) text += tokens[pick(rng)];
    const ParseResult r = parse_document(text, "shuffled.yaml");
    expect_sane(r, text);
    check_and_build(r, registry);
  }
}

TEST(Garbage, EveryTruncationOfEveryExample) {
  const StateRegistry registry = fixtures::generic_stand_ins();
  std::size_t accepted = 0, total = 0;
  for (const auto& text : example_texts()) {
    for (std::size_t cut = 0; cut < text.size(); cut += 3) {
      const std::string part = text.substr(0, cut);
      const ParseResult r = parse_document(part, "cut.yaml");
      expect_sane(r, part);
      accepted += r.ok();
      ++total;
      if (cut % 30 == 0) check_and_build(r, registry);
    }
  }
  EXPECT_LT(accepted, total / 2) << "most truncated documents must be refused";
}

TEST(Garbage, WrongTypesEverywhere) {
  // Replace every value of every "key: value" line by a mapping, a list and a text in turn.
  const std::vector<std::string> replacements{"{x: 1}", "[1, [2]]", "some text", "", "-1.5", "!param nothing"};
  const StateRegistry registry = fixtures::generic_stand_ins();
  for (const auto& text : example_texts()) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto colon = lines[i].find(": ");
      if (colon == std::string::npos || lines[i].find('#') != std::string::npos) continue;
      for (const auto& replacement : replacements) {
        std::string mutated;
        for (std::size_t j = 0; j < lines.size(); ++j) {
          mutated += j == i ? lines[j].substr(0, colon + 2) + replacement : lines[j];
          mutated += '\n';
        }
        const ParseResult r = parse_document(mutated, "mutated.yaml");
        expect_sane(r, mutated);
        check_and_build(r, registry);
      }
    }
  }
}

TEST(Garbage, AbsurdNestingIsRefusedWithoutOverflowingTheStack) {
  const std::string deep_list =
      "format: 1\nuserdata:\n  x: " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  EXPECT_FALSE(parse_document(deep_list).ok());
  std::string deep_states = "format: 1\nroot:\n";
  std::string indent = "  ";
  for (int i = 0; i < 300; ++i) {
    deep_states += indent + "container: state_machine\n" + indent + "states:\n" + indent + "  - name: s\n";
    indent += "    ";
  }
  const ParseResult r = parse_document(deep_states);
  EXPECT_FALSE(r.ok());
}

TEST(Garbage, LongTextInMessagesIsClippedOnACharacterBoundary) {
  const std::string text =
      "format: 1\nroot:\n  container: state_machine\n  states:\n    - name: a\n"
      "      implementation: X\n      rate: " +
      std::string(39, 'x') + "\xc3\xa9\xc3\xa9\n";
  const ParseResult r = parse_document(text);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_NO_THROW((void)to_json(r.diagnostics).dump());
}

TEST(Garbage, NulBytesAndControlCharacters) {
  const std::string text = std::string("format: 1\nname: a\0b\nroot:\n  container: state_machine\n  states: []\n", 60);
  const ParseResult r = parse_document(text);
  EXPECT_FALSE(r.ok());
  expect_sane(r, text);
}
