// Compiled behaviors on the robot (docs/codegen.md): a behavior plugin deployed with the onboard
// joins its library with the model it embeds; a start by name runs the compiled code; an edited
// version runs interpreted with the plugin's own state classes; a recompiled B' deployed while B
// runs locked is found by its model's hash and switched to exactly as a document would be.
// The plugins are tutorial 2's Patrol (B) and its regenerated B', built with the code generation
// tests. Patrol's Survey state is a class of a manual section: nothing but the plugin has it.
#include "onboard/support.hpp"

namespace tandem::onboard::testing {
namespace {

namespace fs = std::filesystem;

const fs::path source_dir = TANDEM_SOURCE_DIR;

Value model_json(const fs::path& file) {
  const model::ParseResult r = model::load_document(file);
  EXPECT_TRUE(r.ok()) << file;
  return model::to_json(r.document);
}
Value patrol_b() {
  return model_json(source_dir / "examples" / "t02_compiled_behavior" / "patrol.yaml");
}
Value patrol_b2() {
  return model_json(source_dir / "tests" / "codegen" / "data" / "patrol_v2" / "patrol.yaml");
}

class CompiledTest : public OnboardTest {
protected:
  /// Puts a built plugin where the robot looks for behavior plugins (over the one there).
  void deploy(const fs::path& plugin) const {
    fs::copy_file(plugin, plugins.path() / ("patrol" + plugin.extension().string()),
                  fs::copy_options::overwrite_existing);
  }
  Robot& compiled_robot() {
    return robot([this](Options& o) { o.behavior_path = {plugins.path()}; });
  }
  /// Starts Patrol with a long survey and waits for the survey to run.
  void start_surveying(Operator& op, std::variant<std::monostate, link::Patch, link::Document> revision = {},
                       std::string hash = {}) {
    link::Start s;
    s.behavior = "Patrol";
    s.parameters = {{"survey_ticks", 1000}};
    s.revision = std::move(revision);
    s.hash = std::move(hash);
    const auto from = op.mark();
    const auto f = op.command(std::move(s));
    ASSERT_TRUE(f.accepted) << f.reason;
    ASSERT_TRUE(op.wait_for<link::Entered>(entered("/survey"), from)) << "the survey runs";
  }

  void TearDown() override { robot_.reset(); }  // the robot stops before its plugin directory goes

  TempDir plugins;
};

TEST_F(CompiledTest, APluginsBehaviorsJoinTheLibraryWithTheirModels) {
  deploy(TANDEM_PATROL_V1);
  compiled_robot();
  const auto library = robot_->onboard->library();
  const auto patrol = std::find_if(library.begin(), library.end(), [](const auto& e) { return e.first == "Patrol"; });
  ASSERT_NE(patrol, library.end());
  EXPECT_EQ(patrol->second, hash_of(patrol_b()));
  EXPECT_TRUE(robot_->log.contains("compiled behaviors from")) << robot_->log.text();
}

TEST_F(CompiledTest, AStartByNameRunsTheCompiledCode) {
  deploy(TANDEM_PATROL_V1);
  compiled_robot();
  auto op = connect();
  ASSERT_NO_FATAL_FAILURE(start_surveying(*op));
  const auto snap = op->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->hash, hash_of(patrol_b()));
  EXPECT_EQ(snap->behavior, model::behavior_id_of(hash_of(patrol_b())));
}

TEST_F(CompiledTest, AnEditedVersionRunsInterpretedWithThePluginsStates) {
  deploy(TANDEM_PATROL_V1);
  compiled_robot();
  auto op = connect();
  Value edited = patrol_b();
  edited["root"]["states"][0]["parameters"]["text"] = "An edited patrol starts.";
  const auto from = op->mark();
  ASSERT_NO_FATAL_FAILURE(start_surveying(*op, link::Patch{Value::diff(patrol_b(), edited)}, hash_of(edited)));
  EXPECT_TRUE(
      op->wait_for<link::LogLine>([](const link::LogLine& l) { return l.text == "An edited patrol starts."; }, from));
  const auto snap = op->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->hash, hash_of(edited));
}

TEST_F(CompiledTest, ALockedCompiledBehaviorSwitchesToItsRecompiledVersion) {
  deploy(TANDEM_PATROL_V1);
  compiled_robot();
  auto op = connect();
  ASSERT_NO_FATAL_FAILURE(start_surveying(*op));
  ASSERT_TRUE(op->command(link::Lock{0, {"/survey"}}).accepted);
  ASSERT_TRUE(op->wait_for<link::Locked>([](const link::Locked& l) { return l.state == state_id_of("/survey"); }));

  // B' is rebuilt and deployed over B's file while B keeps running.
  deploy(TANDEM_PATROL_V2);
  const Value b2 = patrol_b2();
  const auto from = op->mark();
  const auto f = op->command(link::Switch{0, model::behavior_id_of(hash_of(patrol_b())),
                                          link::Patch{Value::diff(patrol_b(), b2)}, hash_of(b2)});
  ASSERT_TRUE(f.accepted) << f.reason;
  ASSERT_TRUE(op->status(link::StatusKind::switched, from));
  const auto snap = op->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->behavior, model::behavior_id_of(hash_of(b2)));
  EXPECT_TRUE(is_active(*snap, "/survey")) << "the locked survey moved into B'";
  EXPECT_TRUE(op->all<link::Entered>(entered("/survey"), from).empty()) << "and was not entered again";
  // The changed plugin file was loaded again to find B''s hash: B' runs compiled.
  const std::string log = robot_->log.text();
  const auto first = log.find("compiled behaviors from");
  ASSERT_NE(first, std::string::npos) << log;
  EXPECT_NE(log.find("compiled behaviors from", first + 1), std::string::npos) << log;

  // Unlocked and ended, the survey leaves into B''s new states.
  ASSERT_TRUE(op->command(link::Unlock{0, {"/survey"}}).accepted);
  ASSERT_TRUE(op->command(link::Force{0, {"complete", "/survey"}}).accepted);
  EXPECT_TRUE(
      op->wait_for<link::LogLine>([](const link::LogLine& l) { return l.text == "Returning to the dock."; }, from));
  EXPECT_TRUE(op->status(link::StatusKind::finished, from));
}

}  // namespace
}  // namespace tandem::onboard::testing
