// Compiled behaviors in the station's library (docs/codegen.md): a behavior plugin the robot has
// is listed beside the documents with its model, its manual-section states join the state
// library, and a start of it sends only its name and hash to a robot that has the same plugin,
// which runs the compiled code (Patrol's Survey state exists nowhere else).
#include <gtest/gtest.h>

#include "ocs/support/http.hpp"
#include "ocs/support/station.hpp"
#include "tandem/model/json.hpp"

namespace tandem::ocs::testing {
namespace {

const std::filesystem::path patrol_plugin = TANDEM_PATROL_V1;

[[nodiscard]] model::Document patrol_model() {
  model::ParseResult r = model::load_document(std::filesystem::path(TANDEM_SOURCE_DIR) / "examples" /
                                              "t02_compiled_behavior" / "patrol.yaml");
  EXPECT_TRUE(r.ok());
  return std::move(r.document);
}

TEST(CompiledBehaviors, AreListedWithTheirModelsAndTheirStatesWithNoRobot) {
  TempDir dir;
  StationOptions options = station_options(std::nullopt, dir / "library");
  options.behavior_path = {patrol_plugin};
  StationUnderTest station(std::move(options));

  const auto r = http(station.port(), "GET", "/api/library", kObserverToken);
  ASSERT_EQ(r.status, 200) << r.body;
  const Value compiled = r.json()["compiled"];
  ASSERT_EQ(compiled.size(), 1u) << r.body;
  EXPECT_EQ(compiled[0]["name"], "Patrol");
  EXPECT_EQ(compiled[0]["hash"], model::document_hash(patrol_model()));
  EXPECT_EQ(compiled[0]["document"], model::to_json(patrol_model()));
  EXPECT_EQ(compiled[0]["plugin"], patrol_plugin.string());

  const auto states = http(station.port(), "GET", "/api/states", kObserverToken);
  ASSERT_EQ(states.status, 200);
  EXPECT_NE(states.body.find("\"Survey\""), std::string::npos) << "the manual section's state is listed";

  // The model checks against the library with the plugin's states, as the editor checks it.
  const auto check =
      http_json(station.port(), "POST", "/api/check", kObserverToken, {{"document", model::to_json(patrol_model())}});
  ASSERT_EQ(check.status, 200) << check.body;
  EXPECT_EQ(check.json()["ok"], true) << check.body;
}

TEST(CompiledBehaviors, AStartSendsOnlyTheNameAndTheRobotRunsTheCompiledCode) {
  TempDir dir;
  std::filesystem::create_directories(dir / "robot");
  onboard::Options robot_options;
  robot_options.server.robot = "rescue-1";
  robot_options.server.tokens = test_tokens();
  robot_options.library = {dir / "robot"};
  robot_options.behavior_path = {patrol_plugin};
  robot_options.engine.heartbeat_period = std::chrono::milliseconds(200);
  Log robot_log;
  robot_options.log = [&](Severity s, const std::string& text) { robot_log.add(s, text); };
  SteadyClock clock;
  onboard::Onboard robot(clock, test_registry(), std::move(robot_options));
  robot.run_in_thread();

  StationOptions options = station_options(robot.port(), dir / "library");
  options.behavior_path = {patrol_plugin};
  StationUnderTest station(std::move(options));
  ASSERT_TRUE(eventually([&] { return station->connected(); }));

  EXPECT_EQ(http_json(station.port(), "POST", "/api/start", kSupervisorToken, {{"compiled", "Nothing"}}).status, 404);
  const auto r = http_json(station.port(), "POST", "/api/start", kSupervisorToken,
                           {{"compiled", "Patrol"}, {"parameters", {{"survey_ticks", 1000}}}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["accepted"], true) << r.body;
  EXPECT_EQ(r.json()["sent"], "name") << "the robot has the same model: nothing but its name crosses the link";
  ASSERT_TRUE(eventually([&] {
    const Value m = station->mirror();
    for (const auto& a : m["active"]) {
      if (a["path"] == "/survey") return true;
    }
    return false;
  })) << station->mirror().dump(2)
      << robot_log.text();
  EXPECT_EQ(station->mirror()["hash"], model::document_hash(patrol_model()));
  robot.stop();
  robot.executive().join();
}

}  // namespace
}  // namespace tandem::ocs::testing
