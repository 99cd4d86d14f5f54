// tandem states [NAME] : the state library.

#include <iostream>

#include "app.hpp"

namespace tandem::app {

namespace {

struct StatesArgs {
  std::string name;
  bool json = false;
};

Value spec_json(const Implementation& impl) {
  Value j;
  j["name"] = impl.name;
  j["description"] = impl.spec.description;
  j["outcomes"] = impl.spec.outcomes;
  j["origin"] = impl.origin;
  for (const auto& k : impl.spec.input_keys) j["input_keys"].push_back({{"name", k.name}, {"doc", k.doc}});
  for (const auto& k : impl.spec.output_keys) j["output_keys"].push_back({{"name", k.name}, {"doc", k.doc}});
  for (const auto& p : impl.spec.parameters) {
    Value pj{{"name", p.name}, {"type", to_string(p.type)}, {"doc", p.doc}};
    if (p.default_value) pj["default"] = *p.default_value;
    if (p.min) pj["min"] = *p.min;
    if (p.max) pj["max"] = *p.max;
    if (!p.options.empty()) pj["options"] = p.options;
    j["parameters"].push_back(pj);
  }
  return j;
}

void print_spec(const Implementation& impl) {
  const StateSpec& s = impl.spec;
  std::cout << impl.name << " (" << impl.origin << ")\n  " << s.description << "\n";
  std::cout << "  outcomes:";
  for (const auto& o : s.outcomes) std::cout << " " << o;
  std::cout << "\n";
  for (const auto& k : s.input_keys)
    std::cout << "  input key  " << k.name << (k.doc.empty() ? "" : ": " + k.doc) << "\n";
  for (const auto& k : s.output_keys)
    std::cout << "  output key " << k.name << (k.doc.empty() ? "" : ": " + k.doc) << "\n";
  for (const auto& p : s.parameters) {
    std::cout << "  parameter  " << p.name << " (" << to_string(p.type);
    if (p.default_value) std::cout << ", default " << p.default_value->dump();
    if (p.min) std::cout << ", min " << *p.min;
    if (p.max) std::cout << ", max " << *p.max;
    if (!p.options.empty()) {
      std::cout << ", one of";
      for (const auto& o : p.options) std::cout << " " << o;
    }
    std::cout << ")" << (p.doc.empty() ? "" : ": " + p.doc) << "\n";
  }
}

int run_states(const StatesArgs& args, const Shared& shared) {
  const auto registry = load_library(shared, args.json);
  if (!args.name.empty()) {
    const auto impl = registry->find(args.name);
    if (!impl) {
      try {
        (void)registry->at(args.name);
      } catch (const std::exception& e) {
        std::cerr << "tandem states: " << e.what() << "\n";
      }
      return 1;
    }
    if (args.json) {
      std::cout << spec_json(*impl).dump(2) << "\n";
    } else {
      print_spec(*impl);
    }
    return 0;
  }
  if (args.json) {
    Value all = Value::array();
    for (const auto& name : registry->names()) all.push_back(spec_json(*registry->find(name)));
    std::cout << all.dump(2) << "\n";
    return 0;
  }
  for (const auto& name : registry->names()) {
    const auto impl = registry->find(name);
    std::cout << name << "  " << impl->spec.description << "\n";
  }
  return 0;
}

}  // namespace

void add_states(CLI::App& app, Shared& shared) {
  auto args = std::make_shared<StatesArgs>();
  auto* cmd = app.add_subcommand("states", "List the state library, or show one state implementation in full");
  cmd->add_option("name", args->name, "A state implementation's name");
  cmd->add_flag("--json", args->json, "Print as JSON (what the editor reads)");
  cmd->callback([args, &shared] { shared.exit_code = run_states(*args, shared); });
}

}  // namespace tandem::app
