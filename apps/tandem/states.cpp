// tandem states [NAME] : the state library.

#include <iostream>

#include "app.hpp"
#include "tandem/model/library.hpp"

namespace tandem::app {

namespace {

struct StatesArgs {
  std::string name;
  bool json = false;
};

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
      std::cout << model::implementation_to_json(*impl).dump(2) << "\n";
    } else {
      print_spec(*impl);
    }
    return 0;
  }
  if (args.json) {
    std::cout << model::library_to_json(*registry).dump(2) << "\n";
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
