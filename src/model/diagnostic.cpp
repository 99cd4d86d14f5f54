#include "tandem/model/diagnostic.hpp"

#include <algorithm>
#include <array>

namespace tandem::model {

std::string format(const Diagnostic& d) {
  std::string out;
  if (!d.file.empty()) out += d.file + ":";
  if (!d.pointer.empty()) {
    if (!out.empty()) out.pop_back();  // "source#/root/states/3: "
    out += "#" + d.pointer + ":";
  }
  if (d.where.known()) out += std::to_string(d.where.line) + ":" + std::to_string(d.where.column) + ":";
  if (!out.empty()) out += ' ';
  out += to_string(d.severity);
  out += ": ";
  if (!d.path.empty()) out += d.path + ": ";
  out += d.message;
  out += " [" + d.code + "]";
  return out;
}

Value to_json(std::span<const Diagnostic> diagnostics) {
  Value out = Value::array();
  for (const auto& d : diagnostics) {
    Value item = Value::object();
    item["severity"] = std::string(to_string(d.severity));
    item["code"] = d.code;
    item["message"] = d.message;
    item["path"] = d.path;
    item["file"] = d.file;
    item["line"] = d.where.line;
    item["column"] = d.where.column;
    item["pointer"] = d.pointer;
    out.push_back(std::move(item));
  }
  return out;
}

bool has_errors(std::span<const Diagnostic> diagnostics) noexcept {
  return std::any_of(diagnostics.begin(), diagnostics.end(),
                     [](const Diagnostic& d) { return d.severity == Severity::error; });
}

std::size_t count(std::span<const Diagnostic> diagnostics, Severity severity) noexcept {
  return static_cast<std::size_t>(std::count_if(diagnostics.begin(), diagnostics.end(),
                                                [&](const Diagnostic& d) { return d.severity == severity; }));
}

namespace {

constexpr Severity E = Severity::error;
constexpr Severity W = Severity::warning;

constexpr std::array codes{
    // Reading
    CodeInfo{"file-unreadable", E, "the file cannot be opened or read"},
    CodeInfo{"encoding-invalid", E, "the text is not valid UTF-8"},
    CodeInfo{"yaml-syntax", E, "the text is not well-formed YAML"},
    CodeInfo{"yaml-unsupported", E, "anchors, aliases, tags other than !param, or several documents in one file"},
    CodeInfo{"format-missing", E, "the document does not say which format version it is written in"},
    CodeInfo{"format-unsupported", E, "the format version is newer than this Tandem reads, or not a version"},
    CodeInfo{"unknown-key", E, "a key the format does not have at this place"},
    CodeInfo{"key-not-allowed", E, "a key of the format that does not apply to this kind of state or container"},
    CodeInfo{"duplicate-key", E, "a key written twice in one mapping"},
    CodeInfo{"wrong-type", E, "a mapping, list or scalar where the format expects another"},
    CodeInfo{"missing-field", E, "a key the format requires is absent"},
    CodeInfo{"bad-value", E, "a value outside what the field allows (kind, type, autonomy level, number)"},
    CodeInfo{"state-kind", E, "a state that is not exactly one of implementation, container or behavior"},
    // Behavior
    CodeInfo{"name-missing", E, "the behavior has no name"},
    CodeInfo{"name-invalid", E, "the behavior name has characters other than letters, digits, spaces, '_', '-'"},
    CodeInfo{"description-missing", W, "the behavior has no description"},
    CodeInfo{"author-missing", W, "the behavior has no author"},
    // Behavior parameters
    CodeInfo{"parameter-name-missing", E, "a behavior parameter without a name"},
    CodeInfo{"parameter-duplicate", E, "two behavior parameters with one name"},
    CodeInfo{"parameter-enum-without-options", E, "an enum parameter that lists no options"},
    CodeInfo{"parameter-default-invalid", E, "a default of the wrong type, outside min/max or not an option"},
    CodeInfo{"parameter-limits-invalid", E, "min above max, limits on a non-numeric type, options on a non-enum"},
    // Interface and names
    CodeInfo{"interface-no-outcome", E, "the behavior declares no outcome"},
    CodeInfo{"interface-key-without-default", W, "an input key of the behavior without default userdata"},
    CodeInfo{"identifier-invalid", E, "a state, outcome, key or parameter name that is not an identifier"},
    CodeInfo{"outcome-reserved", E, "an outcome called 'preempted', which is reserved"},
    CodeInfo{"duplicate-name", E, "one name declared twice: an outcome, key, default, transition, guard"},
    CodeInfo{"state-duplicate", E, "two states with one name in one container"},
    // Containers
    CodeInfo{"container-empty", E, "a container without states"},
    CodeInfo{"container-no-outcome", E, "a nested container that declares no outcome"},
    CodeInfo{"initial-missing", E, "a state machine or priority container without an initial state"},
    CodeInfo{"initial-unknown", E, "the initial state names no state of the container"},
    CodeInfo{"concurrency-no-condition", E, "a concurrency container without outcome conditions"},
    CodeInfo{"condition-empty", E, "a concurrency condition that names no (child, outcome) pair"},
    CodeInfo{"condition-outcome-unknown", E, "a concurrency condition leading to an outcome the container lacks"},
    CodeInfo{"condition-child-unknown", E, "a concurrency condition naming a child the container lacks"},
    CodeInfo{"condition-child-outcome-unknown", E, "a concurrency condition naming an outcome the child lacks"},
    CodeInfo{"concurrency-transition", E, "a child of a concurrency container with transitions"},
    CodeInfo{"outcome-unused", W, "a container outcome that no transition or condition leads to"},
    CodeInfo{"concurrency-outcome-unused", W, "a child outcome of a concurrency container in no condition"},
    // States
    CodeInfo{"implementation-unknown", E, "a state implementation the state library does not have"},
    CodeInfo{"parameter-unknown", E, "a parameter value for a parameter the state does not declare"},
    CodeInfo{"parameter-mismatch", E, "a parameter value of the wrong type, outside min/max or not an option"},
    CodeInfo{"parameter-missing", E, "a parameter without value and without default"},
    CodeInfo{"parameter-reference-unknown", E, "a !param reference to a behavior parameter that does not exist"},
    CodeInfo{"parameter-reference-mismatch", E, "a !param reference to a behavior parameter that does not fit"},
    CodeInfo{"instance-rejected", E, "the implementation rejects this combination of parameter values"},
    CodeInfo{"outcome-unconnected", E, "an outcome of a state in a state machine without a transition"},
    CodeInfo{"transition-outcome-unknown", E, "a transition from an outcome the state does not have"},
    CodeInfo{"transition-target-unknown", E, "a transition to neither a sibling state nor a container outcome"},
    CodeInfo{"transition-ambiguous", E, "a transition target that names both a state and a container outcome"},
    CodeInfo{"autonomy-outcome-unknown", E, "an autonomy level for an outcome the state does not have"},
    CodeInfo{"remapping-invalid", E, "a remapping of a key the state does not have, or to an invalid key"},
    CodeInfo{"rate-invalid", E, "a tick rate that is not a positive number"},
    CodeInfo{"state-unreachable", W, "a state no path from the initial state reaches"},
    CodeInfo{"key-may-be-undefined", E, "a key a state reads that some path leaves unwritten and without default"},
    CodeInfo{"output-may-be-undefined", W,
             "an output key of a container that some path to an outcome leaves unwritten"},
    // Embedded behaviors
    CodeInfo{"behavior-unknown", E, "an embedded behavior that cannot be found"},
    CodeInfo{"behavior-cycle", E, "behaviors that embed each other, directly or through others"},
    CodeInfo{"behavior-duplicate", E, "two documents of one behavior name in one directory"},
};

}  // namespace

std::span<const CodeInfo> diagnostic_codes() noexcept {
  return codes;
}

}  // namespace tandem::model
