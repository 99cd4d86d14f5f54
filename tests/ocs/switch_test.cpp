// A switch from the station's HTTP API as the browser sends it: the new version as JSON, which
// cannot write 1.0 (JavaScript has one number type). JSON compares 1 and 1.0 equal, so the patch
// carries no such difference, and the station must announce the hash of what the robot builds from
// its version and the patch.
#include <gtest/gtest.h>

#include "ocs/support/http.hpp"
#include "ocs/support/station.hpp"
#include "tandem/model/json.hpp"

namespace tandem::ocs::testing {
namespace {

const std::string kHolding = R"(format: 1
name: Holding
description: Holds, then says goodbye.
interface:
  outcomes: [finished]
root:
  container: state_machine
  initial: hold
  states:
    - name: hold
      implementation: Wait
      parameters:
        seconds: 1000.0
      transitions: {done: bye}
    - name: bye
      implementation: Log
      parameters:
        text: Goodbye.
      transitions: {done: finished}
)";

TEST(SwitchOverHttp, AnIntegralFloatWrittenAsAnIntegerIsNoDifference) {
  TempDir dir;
  write_text(dir / "robot/holding.yaml", kHolding);
  Robot robot(dir / "robot");
  start_on_robot(robot.port(), "Holding");
  StationUnderTest station(station_options(robot.port(), dir / "station"));
  ASSERT_TRUE(eventually([&] { return station.active_paths() == std::vector<std::string>{"/", "/hold"}; }));
  ASSERT_EQ(
      http_json(station.port(), "POST", "/api/command", kSupervisorToken, {{"type", "lock"}, {"path", "/hold"}}).status,
      200);

  // The browser's B': a new goodbye, and 1000.0 as it can write it.
  Value next = model::to_json(model::parse_document(kHolding).document);
  next["root"]["states"][0]["parameters"]["seconds"] = 1000;
  next["root"]["states"][1]["parameters"]["text"] = "Goodbye from B'.";
  const auto r = http_json(station.port(), "POST", "/api/switch", kSupervisorToken, {{"document", next}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["accepted"], true) << r.body;
  const std::string hash = r.json()["hash"];
  Value built = model::to_json(model::parse_document(kHolding).document);
  built["root"]["states"][1]["parameters"]["text"] = "Goodbye from B'.";
  EXPECT_EQ(hash, model::document_hash(model::document_from_json(built, "expected").document))
      << "the hash of the robot's version with the patch: seconds stays 1000.0";
  ASSERT_TRUE(eventually([&] { return station->mirror()["hash"] == hash && station->in_sync(); }))
      << station->mirror().dump(2);
}

}  // namespace
}  // namespace tandem::ocs::testing
