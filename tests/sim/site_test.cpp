// Site and timeline files: the examples read, and every mistake is an error at its line and column
// that says what to write instead.
#include <gtest/gtest.h>

#include <cstdlib>

#include "tandem/sim/site.hpp"

using namespace tandem::sim;

namespace {

const std::string examples = TANDEM_SOURCE_DIR "/examples/sim/";

/// The message of the SiteError that parsing `text` throws ("" when it parses).
std::string error_of(const std::string& text) {
  try {
    (void)parse_site(text, "bad.yaml");
  } catch (const SiteError& e) {
    return e.what();
  }
  return "";
}

const std::string minimal = R"(format: 1
name: two rooms
nodes:
  a: [0, 0]
  b: [3, 4]
walkways:
  - {id: w1, from: a, to: b}
robot: {start: a}
)";

}  // namespace

TEST(Site, TheEarthquakeSiteOfFig4Reads) {
  const Site site = load_site(examples + "earthquake_site.yaml");
  EXPECT_EQ(site.name, "earthquake site");
  EXPECT_EQ(site.nodes.size(), 11u);
  EXPECT_EQ(site.walkways.size(), 13u);
  ASSERT_EQ(site.checkpoints.size(), 4u);
  EXPECT_EQ(site.checkpoints[3].id, "cp4");
  EXPECT_EQ(site.checkpoints[3].device, Device::lever);
  EXPECT_DOUBLE_EQ(site.checkpoints[3].height, 1.6);
  EXPECT_DOUBLE_EQ(site.checkpoints[3].reading, 65);
  EXPECT_EQ(site.checkpoints[3].machine, "boiler 4");
  EXPECT_DOUBLE_EQ(site.robot.flipper_lift, 0.5);
  EXPECT_TRUE(site.timeline.empty());
  // A length not given is the distance between the walkway's ends.
  EXPECT_NEAR(site.walkway("w7")->length, 12.806, 1e-3);

  const auto timeline = load_timeline(examples + "fig5_timeline.yaml", site);
  ASSERT_EQ(timeline.size(), 3u);
  EXPECT_EQ(timeline[0].reached, "e");
  EXPECT_EQ(timeline[0].collapse, "w7");
  EXPECT_EQ(timeline[2].damage_arm, 1.2);
  EXPECT_EQ(timeline[2].place.line, 11);
}

TEST(Site, DefaultsFillWhatIsNotGiven) {
  const Site site = parse_site(minimal);
  EXPECT_DOUBLE_EQ(site.walkways[0].length, 5.0);
  EXPECT_DOUBLE_EQ(site.robot.speed, 1.0);
  EXPECT_TRUE(site.checkpoints.empty());
}

TEST(Site, MistakesSayWhereAndWhat) {
  EXPECT_EQ(error_of(""), "bad.yaml:1:1: the file is empty: a site starts with 'format: 1'");
  EXPECT_EQ(error_of("name: x\n"), "bad.yaml:1:1: a site needs 'format: 1' (the version of the site format)");
  EXPECT_EQ(error_of("format: 2\n"), "bad.yaml:1:9: format 2 is not known: this Tandem reads format 1");
  EXPECT_EQ(error_of(minimal + "colour: red\n"),
            "bad.yaml:9:1: unknown key 'colour' in a site (expected: format, name, nodes, walkways, robot, "
            "checkpoints, timeline)");
  std::string text = minimal;
  text.replace(text.find("to: b"), 5, "to: c");
  EXPECT_EQ(error_of(text), "bad.yaml:7:27: 'to' 'c' is not a node of the site (nodes: a, b)");
  text = minimal;
  text.replace(text.find("[3, 4]"), 6, "[3, four]");
  EXPECT_EQ(error_of(text), "bad.yaml:5:10: y must be a number, not 'four'");
  EXPECT_EQ(error_of(minimal + "timeline:\n  - {at: 5, collapse: w9}\n"),
            "bad.yaml:10:23: 'w9' is not a walkway of the site");
  EXPECT_EQ(error_of(minimal + "timeline:\n  - {at: 5}\n"),
            "bad.yaml:10:5: a timeline event does one thing: 'collapse: WALKWAY' or 'damage_arm: HEIGHT'");
  EXPECT_EQ(error_of(minimal + "timeline:\n  - {at: 5, reached: b, collapse: w1}\n"),
            "bad.yaml:10:5: a timeline event happens either 'at' a time (seconds) or when the robot has 'reached' a "
            "node");
  EXPECT_EQ(error_of(minimal + "checkpoints:\n  - {id: k, node: b, device: dial, height: 1, reading: 3}\n"),
            "bad.yaml:10:30: 'device' is 'gauge' (a dial gauge) or 'lever' (a valve lever), not 'dial'");
  EXPECT_EQ(error_of(minimal + "checkpoints:\n  - {id: k, node: b, device: gauge, height: 1, reading: 300}\n"),
            "bad.yaml:10:57: the reading lies outside the device's scale");
  const std::string broken = error_of("format: 1\nnodes: [a\n");
  EXPECT_EQ(broken.rfind("bad.yaml:", 0), 0u) << broken;
  EXPECT_NE(broken.find("the YAML is malformed"), std::string::npos) << broken;
}

TEST(Site, TimelineFilesAreCheckedAgainstTheirSite) {
  const Site site = parse_site(minimal);
  try {
    (void)parse_timeline("format: 1\ntimeline:\n  - {reached: z, collapse: w1}\n", site, "t.yaml");
    FAIL() << "an unknown node was accepted";
  } catch (const SiteError& e) {
    EXPECT_EQ(std::string(e.what()), "t.yaml:3:15: 'reached' 'z' is not a node of the site (nodes: a, b)");
  }
}

TEST(Site, TheEnvironmentNamesTheSiteAndTheTimeline) {
  ::unsetenv(site_variable);
  ::unsetenv(timeline_variable);
  EXPECT_THROW((void)site_from_environment(), SiteError);
  ::setenv(site_variable, (examples + "earthquake_site.yaml").c_str(), 1);
  EXPECT_TRUE(site_from_environment().timeline.empty());
  ::setenv(timeline_variable, (examples + "fig5_timeline.yaml").c_str(), 1);
  EXPECT_EQ(site_from_environment().timeline.size(), 3u);
  ::setenv(site_variable, "/nonexistent/site.yaml", 1);
  try {
    (void)site_from_environment();
    FAIL();
  } catch (const SiteError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/site.yaml: cannot read the file (does it exist?)");
  }
  ::unsetenv(site_variable);
  ::unsetenv(timeline_variable);
}
