// The world model: shortest paths, replanning around collapsed walkways, events at a time or on
// arrival, the arm and its damage, the flippers, and what the camera reads.
#include <gtest/gtest.h>

#include "tandem/sim/world.hpp"

using namespace tandem::sim;

namespace {

const std::string examples = TANDEM_SOURCE_DIR "/examples/sim/";

Site fig4(bool with_fig5_timeline = false) {
  Site site = load_site(examples + "earthquake_site.yaml");
  if (with_fig5_timeline) site.timeline = load_timeline(examples + "fig5_timeline.yaml", site);
  return site;
}

/// Advances in small steps until the robot stops driving (or `limit` seconds pass).
void drive(World& w, double limit = 1000) {
  const double end = w.time() + limit;
  while (w.driving() && w.time() < end) w.advance(w.time() + 0.1);
}

using Path = std::vector<std::string>;

}  // namespace

TEST(World, DrivesTheShortestPathAtItsSpeed) {
  World w(fig4());
  EXPECT_EQ(w.at(), "start");
  ASSERT_TRUE(w.drive_to("cp1"));
  EXPECT_EQ(w.path(), (Path{"a", "cp1"}));
  w.advance(5);
  EXPECT_EQ(w.at(), "");
  EXPECT_DOUBLE_EQ(w.robot_json()["x"].get<double>(), 5.0);
  w.advance(17.9);
  EXPECT_FALSE(w.arrived());
  w.advance(18.0);
  EXPECT_TRUE(w.arrived());
  EXPECT_EQ(w.at(), "cp1");
  EXPECT_FALSE(w.driving());
  // From cp1 to cp2 back through a and b (30 m), not round by cp4 and e (38 m).
  ASSERT_TRUE(w.drive_to("cp2"));
  EXPECT_EQ(w.path(), (Path{"a", "b", "cp2"}));
}

TEST(World, ReplansOnItsOwnWhenAWalkwayOnThePathCollapses) {
  // Fig. 5 a and b: from cp2 to cp3 by e and d; w7 collapses at e, then w9 at f.
  World w(fig4(true));
  ASSERT_TRUE(w.drive_to("cp2"));
  drive(w);
  ASSERT_TRUE(w.drive_to("cp3"));
  EXPECT_EQ(w.path(), (Path{"e", "d", "cp3"}));
  EXPECT_FALSE(w.replanned());
  w.advance(w.time() + 12.05);  // past e
  EXPECT_TRUE(w.blocked("w7"));
  EXPECT_TRUE(w.replanned());
  EXPECT_EQ(w.path(), (Path{"d", "c", "f", "cp3"}));
  const auto news = w.take_news();
  ASSERT_EQ(news.size(), 2u);
  EXPECT_EQ(news[0], "walkway w7 (d - cp3) collapsed: debris falls onto the walkway from d to CP 3");
  EXPECT_EQ(news[1], "the path to cp3 is blocked: replanned via d, c, f, cp3");
  drive(w);
  EXPECT_TRUE(w.unreachable());
  EXPECT_EQ(w.at(), "f");
  EXPECT_FALSE(w.drive_to("cp3"));
  EXPECT_EQ(w.take_news().back(), "cp3 is unreachable: no walkway leads there any more");
  // Elsewhere is still reachable.
  EXPECT_TRUE(w.drive_to("cp4"));
  EXPECT_EQ(w.path(), (Path{"c", "d", "e", "cp4"}));
}

TEST(World, TimedEventsHappenAtTheirTimeWhileTheRobotDrives) {
  Site site = fig4();
  site.timeline = parse_timeline("format: 1\ntimeline:\n  - {at: 4, collapse: w1}\n", site);
  World w(std::move(site));
  ASSERT_TRUE(w.drive_to("cp1"));
  w.advance(6);  // w1 collapsed at 4 s, under the robot: it turns back to start
  EXPECT_TRUE(w.blocked("w1"));
  EXPECT_TRUE(w.unreachable());
  EXPECT_FALSE(w.driving());
  EXPECT_DOUBLE_EQ(w.robot_json()["x"].get<double>(), 4.0);  // it stopped where it was at 4 s
  ASSERT_FALSE(w.drive_to("cp1"));
  ASSERT_TRUE(w.drive_to("start"));  // back along the broken walkway is allowed
  EXPECT_EQ(w.path(), (Path{"start"}));
  w.advance(w.time() + 4);
  EXPECT_EQ(w.at(), "start");
}

TEST(World, TheCameraReadsTheTruthOnlyWhenHighEnough) {
  World w(fig4());
  ASSERT_TRUE(w.drive_to("cp4"));
  drive(w);
  ASSERT_EQ(w.at(), "cp4");
  EXPECT_EQ(w.read("cp4", Device::gauge), std::nullopt);  // a lever, not a gauge
  EXPECT_EQ(w.read("cp1", Device::gauge), std::nullopt);  // not in view from here
  const auto low = w.read("cp4", Device::lever);
  ASSERT_TRUE(low);
  EXPECT_GE(*low, 0);
  EXPECT_LE(*low, 90);
  EXPECT_GT(std::abs(*low - 65), 0.25 * 90);
  EXPECT_EQ(w.read("cp4", Device::lever), low);  // the same garbage for the same place and height
  ASSERT_TRUE(w.lift_arm(1.6));
  w.advance(w.time() + 10);
  EXPECT_FALSE(w.arm_moving());
  EXPECT_DOUBLE_EQ(w.camera_height(), 1.6);
  EXPECT_EQ(w.read("cp4", Device::lever), 65);
  EXPECT_FALSE(w.lift_arm(2.0));  // beyond what the arm was built for: it knows
}

TEST(World, ADamagedArmStopsAtItsLimitWithoutNoticingAndTheFlippersHelp) {
  Site site = fig4();
  site.timeline = parse_timeline("format: 1\ntimeline:\n  - {at: 0, damage_arm: 1.2}\n", site);
  World w(std::move(site));
  EXPECT_TRUE(w.robot_json()["arm"]["damaged"].get<bool>());
  ASSERT_TRUE(w.drive_to("cp4"));
  drive(w);
  EXPECT_TRUE(w.lift_arm(1.6));  // "done": it does not notice
  w.advance(w.time() + 10);
  EXPECT_FALSE(w.arm_moving());
  EXPECT_DOUBLE_EQ(w.camera_height(), 1.2);
  EXPECT_NE(w.read("cp4", Device::lever), 65);
  // Deployed flippers raise the camera by their lift: 1.7 m reads the lever at 1.6 m.
  w.set_flippers(true);
  EXPECT_TRUE(w.flippers_moving());
  w.advance(w.time() + 3);
  EXPECT_FALSE(w.flippers_moving());
  EXPECT_DOUBLE_EQ(w.camera_height(), 1.7);
  EXPECT_EQ(w.read("cp4", Device::lever), 65);
  // Lifted on deployed flippers, the arm needs only 1.1 m of its own for the camera at 1.6 m.
  EXPECT_TRUE(w.lift_arm(1.6));
  w.advance(w.time() + 10);
  EXPECT_DOUBLE_EQ(w.camera_height(), 1.6);
  EXPECT_EQ(w.read("cp4", Device::lever), 65);
}

TEST(World, TelemetryHasTheAgreedFields) {
  World w(fig4(true));
  w.report("cp1", CheckpointStatus::measured, 4.2, false);
  w.report("cp4", CheckpointStatus::measured, 65, true);
  const auto site = w.site_json();
  EXPECT_EQ(site["name"], "earthquake site");
  EXPECT_EQ(site["nodes"][0], (tandem::Value{{"id", "start"}, {"x", 0.0}, {"y", 0.0}}));
  EXPECT_EQ(site["walkways"][6]["id"], "w7");
  EXPECT_EQ(site["walkways"][6]["blocked"], false);
  EXPECT_EQ(site["checkpoints"][0]["status"], "measured");
  EXPECT_EQ(site["checkpoints"][0]["reading"], 4.2);
  EXPECT_EQ(site["checkpoints"][1]["status"], "pending");
  EXPECT_TRUE(site["checkpoints"][1]["reading"].is_null());
  EXPECT_EQ(site["checkpoints"][3]["device"], "lever");
  EXPECT_EQ(site["shut_down"], (tandem::Value{"boiler 4"}));
  const auto robot = w.robot_json();
  for (const char* key : {"time", "x", "y", "at", "path", "arm", "flippers"}) EXPECT_TRUE(robot.contains(key)) << key;
  EXPECT_EQ(robot["at"], "start");
  EXPECT_EQ(robot["arm"]["max"], 1.8);
  EXPECT_EQ(robot["flippers"], false);
  const auto before = w.robot_revision();
  w.advance(1);
  EXPECT_EQ(w.robot_revision(), before);  // standing still changes nothing
  ASSERT_TRUE(w.drive_to("cp1"));
  w.advance(2);
  EXPECT_GT(w.robot_revision(), before);
}

TEST(World, HaltedBetweenTwoNodesItDrivesOnFromThere) {
  World w(fig4(true));
  ASSERT_TRUE(w.drive_to("cp2"));
  drive(w);
  ASSERT_TRUE(w.drive_to("cp3"));
  w.advance(w.time() + 12.05);  // just past e, where it replanned
  ASSERT_TRUE(w.replanned());
  w.halt();
  EXPECT_EQ(w.at(), "");
  ASSERT_TRUE(w.drive_to("cp3"));
  EXPECT_EQ(w.path(), (Path{"d", "c", "f", "cp3"}));
  drive(w);
  EXPECT_EQ(w.at(), "f");
  EXPECT_TRUE(w.unreachable());
}

TEST(World, ARobotOnACollapsingWalkwayGoesBackTheWayItCameAndRoundByAnother) {
  Site site = parse_site(R"(format: 1
nodes: {door: [0, 0], far: [10, 0], corridor: [5, 6]}
walkways:
  - {id: direct, from: door, to: far}
  - {id: round1, from: door, to: corridor}
  - {id: round2, from: corridor, to: far}
robot: {start: door, speed: 2}
timeline:
  - {at: 3, collapse: direct}
)");
  World w(std::move(site));
  ASSERT_TRUE(w.drive_to("far"));
  EXPECT_EQ(w.path(), (Path{"far"}));
  w.advance(3.5);  // collapsed at 6 m; it has turned back for half a second since
  EXPECT_TRUE(w.replanned());
  EXPECT_EQ(w.path(), (Path{"door", "corridor", "far"}));
  EXPECT_DOUBLE_EQ(w.robot_json()["x"].get<double>(), 5.0);
  w.halt();
  ASSERT_TRUE(w.drive_to("far"));  // again from there: still back first, never over the debris
  EXPECT_EQ(w.path(), (Path{"door", "corridor", "far"}));
  drive(w);
  EXPECT_EQ(w.at(), "far");
  EXPECT_NEAR(w.time(), 3.5 + 2.5 + 2 * std::hypot(5.0, 6.0) / 2, 0.1);
}
