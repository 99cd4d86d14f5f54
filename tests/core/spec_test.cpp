// State declarations (issue 2): an implementation declares outcomes, keys and typed parameters;
// registering one that declares nonsense fails with a message that says what to fix. Parameter
// values of an instantiation are checked against the declaration and completed with defaults.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

/// The message of the LogicError that `f` throws, or "no error".
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const LogicError& e) {
    return e.what();
  }
  return "no error";
}

StateSpec valid() {
  StateSpec s;
  s.description = "drives to a pose";
  s.outcomes = {"reached", "blocked"};
  s.input_keys = {{"pose", "where to go"}};
  s.output_keys = {{"pose", "where it stopped"}, {"distance", "metres driven"}};
  s.parameters = {
      {.name = "speed", .type = ParamType::number, .default_value = 0.5, .doc = "m/s", .min = 0.0, .max = 2.0},
      {.name = "mode", .type = ParamType::enumeration, .default_value = "drive", .options = {"drive", "walk"}},
      {.name = "target", .type = ParamType::text},
      {.name = "retries", .type = ParamType::integer, .default_value = 3, .min = 0},
      {.name = "careful", .type = ParamType::boolean, .default_value = false},
      {.name = "extra", .type = ParamType::any, .default_value = Value::array({1, 2})}};
  return s;
}

std::string validation(const StateSpec& spec, const std::string& name = "Drive") {
  return error_of([&] { validate_spec(name, spec); });
}

struct Navigate final : State {
  static StateSpec spec() { return valid(); }
  Outcome execute(Context& ctx) override { return ctx.outcome("reached"); }
};

struct Nameless final : State {
  static StateSpec spec() { return {.description = "declares nothing"}; }
  Outcome execute(Context&) override { return Outcome::none(); }
};

struct NotAState {
  static StateSpec spec() { return valid(); }
};
static_assert(StateImplementation<Navigate>);
static_assert(!StateImplementation<NotAState>);

}  // namespace

TEST(Spec, AValidDeclarationPasses) {
  EXPECT_EQ(validation(valid()), "no error");
  const StateSpec s = valid();
  EXPECT_EQ(s.outcome_index("blocked"), 1u);
  EXPECT_EQ(s.outcome_index("preempted"), std::nullopt);
  ASSERT_NE(s.parameter("mode"), nullptr);
  EXPECT_EQ(s.parameter("mode")->type, ParamType::enumeration);
  EXPECT_EQ(s.parameter("nope"), nullptr);
  EXPECT_TRUE(s.has_input_key("pose"));
  EXPECT_TRUE(s.has_output_key("distance"));
  EXPECT_FALSE(s.has_input_key("distance"));  // a key may be both, but distance is output only
}

TEST(Spec, NoOutcomeIsRefused) {
  StateSpec s = valid();
  s.outcomes.clear();
  EXPECT_EQ(validation(s),
            "state implementation 'Drive' declares no outcome: a state must end with at least one outcome");
}

TEST(Spec, TheReservedOutcomePreemptedIsRefused) {
  StateSpec s = valid();
  s.outcomes.push_back("preempted");
  EXPECT_EQ(
      validation(s),
      "state implementation 'Drive' declares the outcome 'preempted', which is reserved for preemption: rename it");
}

TEST(Spec, DuplicateNamesAreRefusedSayingWhichAndWhere) {
  const std::string fix = "twice: give each one a distinct name";
  {
    StateSpec s = valid();
    s.outcomes.push_back("reached");
    EXPECT_EQ(validation(s), "state implementation 'Drive' declares the outcome 'reached' " + fix);
  }
  {
    StateSpec s = valid();
    s.input_keys.push_back({"pose", "again"});
    EXPECT_EQ(validation(s), "state implementation 'Drive' declares the input key 'pose' " + fix);
  }
  {
    StateSpec s = valid();
    s.output_keys.push_back({"distance", ""});
    EXPECT_EQ(validation(s), "state implementation 'Drive' declares the output key 'distance' " + fix);
  }
  {
    StateSpec s = valid();
    s.parameters.push_back({.name = "speed", .type = ParamType::number});
    EXPECT_EQ(validation(s), "state implementation 'Drive' declares the parameter 'speed' " + fix);
  }
}

TEST(Spec, NamesMustBeIdentifiers) {
  const std::string fix = "which is not an identifier: use letters, digits and '_', not starting with a digit";
  {
    StateSpec s = valid();
    s.outcomes.push_back("not ok");
    EXPECT_EQ(validation(s), "state implementation 'Drive' declares the outcome 'not ok', " + fix);
  }
  {
    StateSpec s = valid();
    s.input_keys.push_back({"", ""});
    EXPECT_EQ(validation(s), "state implementation 'Drive' declares the input key '', " + fix);
  }
  {
    StateSpec s = valid();
    s.parameters.push_back({.name = "2fast", .type = ParamType::number});
    EXPECT_EQ(validation(s), "state implementation 'Drive' declares the parameter '2fast', " + fix);
  }
  EXPECT_EQ(validation(valid(), "my drive"),
            "state implementation 'my drive' has a name that is not an identifier: use letters, digits and '_'");
  EXPECT_TRUE(is_identifier("_a1"));
  EXPECT_FALSE(is_identifier("1a"));
  EXPECT_FALSE(is_identifier("a-b"));
  EXPECT_FALSE(is_identifier(""));
}

TEST(Spec, AnEnumWithoutOptionsIsRefused) {
  StateSpec s = valid();
  s.parameters.push_back({.name = "gait", .type = ParamType::enumeration});
  EXPECT_EQ(validation(s),
            "state implementation 'Drive', parameter 'gait' is an enum without options: list the values it may take");
}

TEST(Spec, ADefaultOutsideMinAndMaxIsRefused) {
  {
    StateSpec s = valid();
    s.parameters[0].default_value = 5;
    EXPECT_EQ(validation(s), "state implementation 'Drive', parameter 'speed': default 5 is above the maximum 2.0");
  }
  {
    StateSpec s = valid();
    s.parameters[0].default_value = -1;
    EXPECT_EQ(validation(s), "state implementation 'Drive', parameter 'speed': default -1 is below the minimum 0.0");
  }
}

TEST(Spec, ADefaultOfTheWrongTypeOrNotAnOptionIsRefused) {
  {
    StateSpec s = valid();
    s.parameters[0].default_value = "fast";
    EXPECT_EQ(validation(s),
              "state implementation 'Drive', parameter 'speed': default expects a number, got a text \"fast\"");
  }
  {
    StateSpec s = valid();
    s.parameters[1].default_value = "fly";
    EXPECT_EQ(
        validation(s),
        "state implementation 'Drive', parameter 'mode': default \"fly\" is not one of its options (drive, walk)");
  }
  {
    StateSpec s = valid();
    s.parameters[3].default_value = 2.5;
    EXPECT_EQ(validation(s),
              "state implementation 'Drive', parameter 'retries': default expects an integer, got a number 2.5");
  }
  {
    StateSpec s = valid();
    s.parameters[4].default_value = 1;
    EXPECT_EQ(validation(s),
              "state implementation 'Drive', parameter 'careful': default expects true or false, got an integer 1");
  }
}

TEST(Spec, MinAboveMaxIsRefused) {
  StateSpec s = valid();
  s.parameters[0].min = 3.0;
  const std::string e = validation(s);
  EXPECT_NE(e.find("parameter 'speed'"), std::string::npos) << e;
  EXPECT_NE(e.find("min 3"), std::string::npos) << e;
  EXPECT_NE(e.find("above max 2"), std::string::npos) << e;
}

TEST(Spec, TheRegistryValidatesEveryImplementationItIsGiven) {
  StateRegistry registry;
  auto bad = std::make_shared<Implementation>();
  bad->name = "Bad";
  bad->spec.outcomes = {"preempted"};
  bad->create = [](const Parameters&) { return std::make_unique<Navigate>(); };
  EXPECT_EQ(error_of([&] { registry.add(bad); }),
            "state implementation 'Bad' declares the outcome 'preempted', which is reserved for preemption: rename it");
  EXPECT_EQ(registry.size(), 0u);

  auto no_factory = std::make_shared<Implementation>();
  no_factory->name = "Lazy";
  no_factory->spec = valid();
  EXPECT_EQ(error_of([&] { registry.add(no_factory); }),
            "state implementation 'Lazy' has no factory: it cannot be created");
  EXPECT_EQ(error_of([&] { registry.add(nullptr); }), "cannot register a null state implementation");
  EXPECT_EQ(error_of([&] { registry.add<Nameless>("Nameless"); }),
            "state implementation 'Nameless' declares no outcome: a state must end with at least one outcome");
}

TEST(Spec, ANameIsRegisteredOnceAndLookupsSuggestTheClosestName) {
  StateRegistry registry;
  registry.add<Navigate>("Navigate");
  auto again = std::make_shared<Implementation>(*implementation_of<Navigate>("Navigate"));
  again->origin = "libextra.so";
  EXPECT_EQ(error_of([&] { registry.add(again); }),
            "state implementation 'Navigate' from libextra.so is already registered from built-in: rename one of them");
  EXPECT_EQ(registry.names(), (std::vector<std::string>{"Navigate"}));
  ASSERT_NE(registry.find("Navigate"), nullptr);
  EXPECT_EQ(registry.find("Navigate")->spec.outcomes, valid().outcomes);
  EXPECT_EQ(registry.find("Navgate"), nullptr);
  EXPECT_EQ(error_of([&] { (void)registry.at("Navgate"); }),
            "unknown state implementation 'Navgate': did you mean 'Navigate'?");
  EXPECT_EQ(error_of([&] { (void)registry.at("Gripper"); }),
            "unknown state implementation 'Gripper': is the plugin that provides it loaded?");
}

TEST(Spec, ParametersAreCheckedAndCompletedWithDefaults) {
  const StateSpec s = valid();
  const Parameters p = Parameters::resolve("state 'go' (Drive)", s, {{"target", "cp1"}, {"speed", 1.5}});
  EXPECT_EQ(p.get<double>("speed"), 1.5);
  EXPECT_EQ(p.get<std::string>("mode"), "drive");
  EXPECT_EQ(p.get<std::string>("target"), "cp1");
  EXPECT_EQ(p.get<int>("retries"), 3);
  EXPECT_EQ(p.get<bool>("careful"), false);
  EXPECT_EQ(p.at("extra"), Value::array({1, 2}));
  // in declaration order, whatever order they were given in
  std::vector<std::string> names;
  for (const auto& [name, value] : p.items()) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"speed", "mode", "target", "retries", "careful", "extra"}));
  EXPECT_EQ(error_of([&] { (void)p.at("nope"); }), "there is no parameter 'nope'");
}

TEST(Spec, WrongParameterValuesAreRefusedNamingStateAndParameter) {
  const StateSpec s = valid();
  const auto resolve = [&](Parameters given) {
    return error_of([&] { (void)Parameters::resolve("state 'go' (Drive)", s, given); });
  };
  EXPECT_EQ(resolve({{"target", "cp1"}, {"sped", 1}}),
            "state 'go' (Drive): unknown parameter 'sped' (known: speed, mode, target, retries, careful, extra)");
  EXPECT_EQ(resolve({}), "state 'go' (Drive): parameter 'target' has no value and no default: give it a value");
  EXPECT_EQ(resolve({{"target", 7}}), "state 'go' (Drive): parameter 'target' expects a text, got an integer 7");
  EXPECT_EQ(resolve({{"target", "x"}, {"speed", 9}}),
            "state 'go' (Drive): parameter 'speed' 9 is above the maximum 2.0");
  EXPECT_EQ(resolve({{"target", "x"}, {"retries", -2}}),
            "state 'go' (Drive): parameter 'retries' -2 is below the minimum 0.0");
  EXPECT_EQ(resolve({{"target", "x"}, {"mode", "fly"}}),
            "state 'go' (Drive): parameter 'mode' \"fly\" is not one of its options (drive, walk)");
  EXPECT_EQ(error_of([&] {
              (void)Parameters::resolve("state 'w' (Wait)", Scripted::spec_with({"done"}), {{"time", 1}});
            }),
            "state 'w' (Wait): unknown parameter 'time': this state takes no parameters");
}

TEST(Spec, ParameterTypesHaveTheirDocumentNames) {
  for (const ParamType t : {ParamType::number, ParamType::integer, ParamType::boolean, ParamType::text,
                            ParamType::enumeration, ParamType::any}) {
    EXPECT_EQ(parse_param_type(to_string(t)), t);
  }
  EXPECT_EQ(to_string(ParamType::boolean), "bool");
  EXPECT_EQ(to_string(ParamType::enumeration), "enum");
  EXPECT_EQ(parse_param_type("float"), std::nullopt);
}

TEST(Spec, AnInterfaceSpecializedFromParametersIsValidatedToo) {
  // A decision state: its outcomes are its parameter "outcomes".
  auto decision = std::make_shared<Implementation>();
  decision->name = "Decision";
  decision->spec = Scripted::spec_with({"any"});
  decision->spec.parameters = {{.name = "outcomes", .type = ParamType::any}};
  auto log = std::make_shared<CallLog>();
  decision->create = [log](const Parameters&) {
    return std::make_unique<Scripted>("D", log, std::vector<std::string>{"right"});
  };
  decision->specialize = [](const Parameters& p) {
    StateSpec s = Scripted::spec_with(p.get<std::vector<std::string>>("outcomes"));
    return s;
  };
  auto ok = StateMachineBuilder()
                .outcomes({"finished"})
                .add("d", decision, {{"outcomes", Value::array({"left", "right"})}},
                     {.transitions = {{"left", "finished"}, {"right", "finished"}}})
                .build();
  EXPECT_EQ(ok->child(0).outcomes(), (std::vector<std::string>{"left", "right"}));
  EXPECT_EQ(
      error_of([&] {
        (void)StateMachineBuilder()
            .outcomes({"finished"})
            .add("d", decision, {{"outcomes", Value::array({"preempted"})}});
      }),
      "state implementation 'Decision' declares the outcome 'preempted', which is reserved for preemption: rename it");
}
