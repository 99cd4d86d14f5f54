#pragma once
// A behavior document as plain data (paper, Section VI.C: the model is the source). Everything the
// editor shows is here, the layout included, so that every round trip keeps it. The document says
// nothing about how states are implemented: the checker and the builder bring the state library.
//
// Every element remembers where it was read from (line and column) for diagnostics. Locations are
// not part of the model's value: two documents that differ only in where their elements were
// written compare equal, which is what round-trip tests need. Nor is the order of a mapping's
// entries (userdata, parameter values, transitions, autonomy, remapping, a condition's children,
// the layout of outcomes): the writer keeps it, for small diffs, but the JSON form sorts its
// objects and the document's hash does not see it.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tandem/core/autonomy.hpp"
#include "tandem/core/spec.hpp"
#include "tandem/core/value.hpp"

namespace tandem::model {

/// The newest format version this library reads and the one it writes.
inline constexpr int current_format = 1;

/// Line and column (both from 1) of an element in its file; 0 when the element was not read from
/// a file (built in code).
struct Location {
  std::uint32_t line = 0;
  std::uint32_t column = 0;

  [[nodiscard]] constexpr bool known() const noexcept { return line > 0; }
  /// Locations never make two models different (see the header comment).
  friend constexpr bool operator==(const Location&, const Location&) noexcept { return true; }
};

/// A name written in the document (an outcome, a key, the initial state) and where it was written.
struct Name {
  std::string text;
  Location where{};

  bool operator==(const Name&) const = default;
  friend bool operator==(const Name& name, std::string_view text) noexcept { return name.text == text; }
};

/// The type of a behavior parameter, as the behavior dashboard offers them.
enum class ParameterType : std::uint8_t { enumeration, number, integer, boolean, text, yaml };

/// "enum", "number", "integer", "bool", "text", "yaml".
[[nodiscard]] std::string_view to_string(ParameterType type) noexcept;
[[nodiscard]] std::optional<ParameterType> parse_parameter_type(std::string_view text) noexcept;
/// The core's parameter type a behavior parameter of `type` is checked as (yaml -> any).
[[nodiscard]] ParamType core_type(ParameterType type) noexcept;

/// A parameter of the whole behavior, set when it is started (or by an embedding state).
struct BehaviorParameter {
  std::string name;
  ParameterType type = ParameterType::text;
  std::string label;                   ///< what the dashboard shows; the name when empty
  std::string hint;                    ///< one sentence on what the parameter does
  std::optional<Value> default_value;  ///< none: every start must give a value
  std::optional<double> min;           ///< number and integer only
  std::optional<double> max;
  std::vector<std::string> options;  ///< enum only
  Location where{};

  bool operator==(const BehaviorParameter&) const = default;
  /// The declaration the core checks values against.
  [[nodiscard]] ParameterSpec spec() const;
};

/// The behavior's interface: what it looks like as a state (paper, Section IV).
struct Interface {
  std::vector<Name> outcomes;
  std::vector<Name> input_keys;
  std::vector<Name> output_keys;

  bool operator==(const Interface&) const = default;
};

/// A default userdata entry: the value `key` holds until a state writes it.
struct UserdataEntry {
  std::string key;
  Value value;
  Location where{};

  bool operator==(const UserdataEntry&) const = default;
};

/// The value of one parameter of a state instantiation or an embedded behavior: a literal, or a
/// reference to a parameter of the enclosing behavior (written `!param NAME` in YAML).
struct ParameterValue {
  std::string name;
  Value literal;          ///< used when `reference` is empty
  std::string reference;  ///< the behavior parameter's name, or empty
  Location where{};

  [[nodiscard]] bool is_reference() const noexcept { return !reference.empty(); }
  bool operator==(const ParameterValue&) const = default;
};

/// Where one outcome of a state leads: a sibling state or an outcome of the container.
struct Transition {
  std::string outcome;
  std::string target;
  Location where{};

  bool operator==(const Transition&) const = default;
};

/// The autonomy level one outcome requires (paper, Section V.A).
struct AutonomyGuard {
  std::string outcome;
  Autonomy level = Autonomy::off;
  Location where{};

  bool operator==(const AutonomyGuard&) const = default;
};

/// The state's own key `key` refers to the container's key `to`.
struct KeyRemap {
  std::string key;
  std::string to;
  Location where{};

  bool operator==(const KeyRemap&) const = default;
};

/// A point on the editor's canvas.
struct Position {
  double x = 0;
  double y = 0;

  bool operator==(const Position&) const = default;
};

/// A note the editor shows on a container's canvas.
struct Note {
  std::string text;
  Position position{};
  std::optional<Position> size;  ///< width and height, when the editor sized it
  Location where{};

  bool operator==(const Note&) const = default;
};

/// The editor's layout of one container's canvas (the states carry their own positions).
struct ContainerLayout {
  std::vector<std::pair<std::string, Position>> outcomes;  ///< where each container outcome is drawn
  std::vector<Note> notes;

  [[nodiscard]] bool empty() const noexcept { return outcomes.empty() && notes.empty(); }
  bool operator==(const ContainerLayout&) const;
};

/// A concurrency outcome condition: the container takes `outcome` once every (child, outcome of
/// the child) pair of `when` holds. Conditions are tried in document order; the first one wins.
struct ConcurrencyCondition {
  std::string outcome;
  std::vector<Transition> when;  ///< Transition::outcome: the child's name; Transition::target: its outcome
  Location where{};

  bool operator==(const ConcurrencyCondition&) const;
};

enum class ContainerKind : std::uint8_t { state_machine, concurrency, priority };
/// "state_machine", "concurrency", "priority".
[[nodiscard]] std::string_view to_string(ContainerKind kind) noexcept;
[[nodiscard]] std::optional<ContainerKind> parse_container_kind(std::string_view text) noexcept;

struct State;

/// A state machine, concurrency or priority container. The root container's interface and default
/// userdata are the behavior's (Document::interface, Document::userdata); its own stay empty.
struct Container {
  ContainerKind kind = ContainerKind::state_machine;
  std::vector<Name> outcomes;
  std::vector<Name> input_keys;
  std::vector<Name> output_keys;
  std::vector<UserdataEntry> userdata;  ///< defaults
  Name initial;                         ///< state machine and priority only
  std::vector<State> states;
  std::vector<ConcurrencyCondition> conditions;  ///< concurrency only
  ContainerLayout layout;
  Location where{};

  bool operator==(const Container&) const;
  /// The state called `name`, or nullptr.
  [[nodiscard]] const State* find(std::string_view name) const noexcept;
};

enum class StateKind : std::uint8_t { implementation, container, behavior };

/// A state instantiation (paper, Section IV: s in S_SM): a state implementation, a nested container
/// or an embedded behavior, with everything that connects it to its container.
struct State {
  std::string name;
  StateKind kind = StateKind::implementation;
  /// implementation: the state implementation's name; behavior: the embedded behavior's name.
  std::string implementation;
  std::vector<ParameterValue> parameters;  ///< implementation and behavior
  Container container;                     ///< container only
  std::vector<Transition> transitions;     ///< in a state machine or priority container
  std::vector<AutonomyGuard> autonomy;
  std::vector<KeyRemap> remapping;
  std::optional<double> rate_hz;  ///< implementation only; the engine's default when absent
  std::optional<Position> position;
  Location where{};

  bool operator==(const State&) const;
  [[nodiscard]] const ParameterValue* parameter(std::string_view parameter_name) const noexcept;
  [[nodiscard]] const Transition* transition(std::string_view outcome) const noexcept;
};

/// A whole behavior: the dashboard's fields, the interface and the root container.
struct Document {
  int format = current_format;
  std::string name;
  std::string description;
  std::string author;
  std::string date;
  std::vector<std::string> tags;
  std::vector<BehaviorParameter> parameters;
  Interface interface;
  std::vector<UserdataEntry> userdata;  ///< the root's default userdata
  Container root;
  /// The file it was read from ("" when built in code); used in diagnostics, not part of the value.
  std::string file;
  Location where{};

  /// Compares the model: everything but `file` and locations.
  bool operator==(const Document& other) const;
  [[nodiscard]] const BehaviorParameter* parameter(std::string_view parameter_name) const noexcept;
  /// The number of states (implementations, containers and embedded behaviors) in the tree.
  [[nodiscard]] std::size_t state_count() const noexcept;
};

/// Where a child of a container at `parent` lives: "/" + name at the root, else parent + "/" + name.
[[nodiscard]] std::string child_path(std::string_view parent, std::string_view name);

}  // namespace tandem::model
