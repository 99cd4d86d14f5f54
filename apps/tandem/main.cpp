// tandem: the behavior engine's command-line program. `tandem --help` lists the sub-commands.

#include <iostream>

#include "app.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Tandem: behaviors for robots that work together with a human operator"};
  app.require_subcommand(1);
  tandem::app::Shared shared;
  app.add_option("--plugin-path", shared.plugin_paths,
                 "Directory with state plugins (repeatable; searched before TANDEM_PLUGIN_PATH)");
  tandem::app::add_check(app, shared);
  tandem::app::add_states(app, shared);
  tandem::app::add_run(app, shared);
  tandem::app::add_fmt(app, shared);
  tandem::app::add_onboard(app, shared);
  tandem::app::add_op(app, shared);
  tandem::app::add_ocs(app, shared);
  tandem::app::add_codegen(app, shared);
  tandem::app::add_test_command(app, shared);
  tandem::app::add_demo(app, shared);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "tandem: " << e.what() << "\n";
    return 2;
  }
  return shared.exit_code;
}
