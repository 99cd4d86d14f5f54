// Reading site and timeline files (docs/sim.md). libfyaml's event stream is read into a small tree
// that remembers where each value was, then the tree is read by the format's rules; every mistake
// is a SiteError at the value's line and column that says what to write instead.

#include "tandem/sim/site.hpp"

#include "tandem/sim/yaml.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <set>
#include <sstream>

namespace tandem::sim {

std::string Place::str() const {
  std::string out = file;
  if (line > 0) {
    out.push_back(':');
    out.append(std::to_string(line));
    out.push_back(':');
    out.append(std::to_string(column));
  }
  return out;
}

std::string_view to_string(Device device) noexcept {
  return device == Device::gauge ? "gauge" : "lever";
}

const SiteNode* Site::node(std::string_view id) const noexcept {
  for (const auto& n : nodes) {
    if (n.id == id) return &n;
  }
  return nullptr;
}
const Walkway* Site::walkway(std::string_view id) const noexcept {
  for (const auto& w : walkways) {
    if (w.id == id) return &w;
  }
  return nullptr;
}
const Checkpoint* Site::checkpoint(std::string_view id) const noexcept {
  for (const auto& c : checkpoints) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

namespace {

using namespace yaml;

std::string node_ref(const Yaml& y, const Site& site, const std::string& what) {
  std::string id = name(y, what);
  if (!site.node(id)) {
    std::string known;
    for (const auto& n : site.nodes) known += (known.empty() ? "" : ", ") + n.id;
    fail(y.place, what + " '" + id + "' is not a node of the site (nodes: " + known + ")");
  }
  return id;
}

std::vector<TimelineEvent> read_timeline(const Yaml& list, const Site& site) {
  std::vector<TimelineEvent> events;
  for (const Yaml& item : sequence(list, "'timeline'").items) {
    const Yaml& e = mapping(item, "a timeline event");
    only(e, {"at", "reached", "collapse", "damage_arm", "note"}, "a timeline event");
    TimelineEvent ev;
    ev.place = e.place;
    const Yaml* at = field(e, "at");
    const Yaml* reached = field(e, "reached");
    if ((at != nullptr) == (reached != nullptr)) {
      fail(e.place, "a timeline event happens either 'at' a time (seconds) or when the robot has 'reached' a node");
    }
    if (at) {
      ev.at = number(*at, "'at'");
      if (*ev.at < 0) fail(at->place, "'at' must be 0 or more seconds, not " + at->text);
    }
    if (reached) ev.reached = node_ref(*reached, site, "'reached'");
    const Yaml* collapse = field(e, "collapse");
    const Yaml* damage = field(e, "damage_arm");
    if ((collapse != nullptr) == (damage != nullptr)) {
      fail(e.place, "a timeline event does one thing: 'collapse: WALKWAY' or 'damage_arm: HEIGHT'");
    }
    if (collapse) {
      ev.collapse = name(*collapse, "'collapse'");
      if (!site.walkway(ev.collapse)) fail(collapse->place, "'" + ev.collapse + "' is not a walkway of the site");
    }
    if (damage) {
      ev.damage_arm = number(*damage, "'damage_arm'");
      if (*ev.damage_arm < 0) fail(damage->place, "'damage_arm' is a height in metres, 0 or more");
    }
    if (const Yaml* note = field(e, "note")) ev.note = text_of(*note, "'note'");
    events.push_back(std::move(ev));
  }
  return events;
}

}  // namespace

Site parse_site(std::string_view text, const std::string& file) {
  const Yaml root = read_yaml(text, file);
  mapping(root, "a site");
  only(root, {"format", "name", "nodes", "walkways", "robot", "checkpoints", "timeline"}, "a site");
  check_format(root, "a site");
  Site site;
  site.file = file;
  site.name = field(root, "name") ? text_of(*field(root, "name"), "'name'") : file;

  for (const auto& [key, value] : mapping(required(root, "nodes", "a site"), "'nodes'").fields) {
    const std::string id = name(key, "a node's id");
    if (site.node(id)) fail(key.place, "node '" + id + "' is given twice");
    const Yaml& xy = sequence(value, "node '" + id + "'");
    if (xy.items.size() != 2) fail(value.place, "node '" + id + "' is a point [x, y] in metres");
    site.nodes.push_back({id, number(xy.items[0], "x"), number(xy.items[1], "y")});
  }
  if (site.nodes.empty()) fail(root.place, "a site needs at least one node");

  for (const Yaml& item : sequence(required(root, "walkways", "a site"), "'walkways'").items) {
    const Yaml& w = mapping(item, "a walkway");
    only(w, {"id", "from", "to", "length"}, "a walkway");
    Walkway way;
    way.id = name(required(w, "id", "a walkway"), "a walkway's id");
    if (site.walkway(way.id)) fail(w.place, "walkway '" + way.id + "' is given twice");
    way.from = node_ref(required(w, "from", "walkway '" + way.id + "'"), site, "'from'");
    way.to = node_ref(required(w, "to", "walkway '" + way.id + "'"), site, "'to'");
    if (way.from == way.to) fail(w.place, "walkway '" + way.id + "' leads from '" + way.from + "' to itself");
    const SiteNode& a = *site.node(way.from);
    const SiteNode& b = *site.node(way.to);
    way.length = positive(w, "length", std::max(std::hypot(a.x - b.x, a.y - b.y), 0.01), "walkway '" + way.id + "'");
    site.walkways.push_back(std::move(way));
  }

  const Yaml& robot = mapping(required(root, "robot", "a site"), "'robot'");
  only(robot, {"start", "speed", "arm", "flippers", "camera"}, "'robot'");
  RobotSpec& r = site.robot;
  r.start = node_ref(required(robot, "start", "'robot'"), site, "'start'");
  r.speed = positive(robot, "speed", r.speed, "the robot's");
  if (const Yaml* arm = field(robot, "arm")) {
    only(mapping(*arm, "'arm'"), {"max", "speed", "height"}, "'arm'");
    r.arm_max = positive(*arm, "max", r.arm_max, "the arm's");
    r.arm_speed = positive(*arm, "speed", r.arm_speed, "the arm's");
    r.arm_height = number(*arm, "height", r.arm_height, "the arm's");
    if (r.arm_height < 0 || r.arm_height > r.arm_max) {
      fail(arm->place, "the arm's 'height' (where the camera starts) must be between 0 and its 'max'");
    }
  }
  if (const Yaml* flippers = field(robot, "flippers")) {
    only(mapping(*flippers, "'flippers'"), {"lift", "seconds"}, "'flippers'");
    r.flipper_lift = number(*flippers, "lift", r.flipper_lift, "the flippers'");
    if (r.flipper_lift < 0) fail(flippers->place, "the flippers' 'lift' is a height in metres, 0 or more");
    r.flipper_seconds = positive(*flippers, "seconds", r.flipper_seconds, "the flippers'");
  }
  if (const Yaml* camera = field(robot, "camera")) {
    only(mapping(*camera, "'camera'"), {"seconds", "tolerance"}, "'camera'");
    r.camera_seconds = positive(*camera, "seconds", r.camera_seconds, "the camera's");
    r.camera_tolerance = number(*camera, "tolerance", r.camera_tolerance, "the camera's");
  }

  if (const Yaml* cps = field(root, "checkpoints")) {
    for (const Yaml& item : sequence(*cps, "'checkpoints'").items) {
      const Yaml& c = mapping(item, "a checkpoint");
      only(c, {"id", "node", "device", "height", "reading", "scale", "unit", "machine"}, "a checkpoint");
      Checkpoint cp;
      cp.id = name(required(c, "id", "a checkpoint"), "a checkpoint's id");
      if (site.checkpoint(cp.id)) fail(c.place, "checkpoint '" + cp.id + "' is given twice");
      const std::string what = "checkpoint '" + cp.id + "'";
      cp.node = node_ref(required(c, "node", what), site, "'node'");
      const Yaml& device = required(c, "device", what);
      const std::string d = text_of(device, "'device'");
      if (d != "gauge" && d != "lever")
        fail(device.place, "'device' is 'gauge' (a dial gauge) or 'lever' (a valve lever), not '" + d + "'");
      cp.device = d == "gauge" ? Device::gauge : Device::lever;
      cp.height = number(required(c, "height", what), "'height'");
      cp.reading = number(required(c, "reading", what), "'reading'");
      cp.max = cp.device == Device::gauge ? 100 : 90;
      if (const Yaml* scale = field(c, "scale")) {
        const Yaml& s = sequence(*scale, "'scale'");
        if (s.items.size() != 2) fail(scale->place, "'scale' is [lowest, highest] of the device");
        cp.min = number(s.items[0], "the scale's lowest");
        cp.max = number(s.items[1], "the scale's highest");
        if (cp.max <= cp.min) fail(scale->place, "'scale' is [lowest, highest]: highest must be above lowest");
      }
      if (cp.reading < cp.min || cp.reading > cp.max) {
        fail(required(c, "reading", what).place, "the reading lies outside the device's scale");
      }
      if (const Yaml* unit = field(c, "unit")) cp.unit = text_of(*unit, "'unit'");
      cp.machine = field(c, "machine") ? text_of(*field(c, "machine"), "'machine'") : cp.id;
      site.checkpoints.push_back(std::move(cp));
    }
  }
  if (const Yaml* timeline = field(root, "timeline")) site.timeline = read_timeline(*timeline, site);
  return site;
}

Site load_site(const std::filesystem::path& file) {
  return parse_site(read_text_file(file), file.string());
}

std::vector<TimelineEvent> parse_timeline(std::string_view text, const Site& site, const std::string& file) {
  const Yaml root = read_yaml(text, file);
  mapping(root, "a timeline");
  only(root, {"format", "name", "timeline"}, "a timeline file");
  check_format(root, "a timeline file");
  return read_timeline(required(root, "timeline", "a timeline file"), site);
}

std::vector<TimelineEvent> load_timeline(const std::filesystem::path& file, const Site& site) {
  return parse_timeline(read_text_file(file), site, file.string());
}

Site site_from_environment() {
  const char* site_file = std::getenv(site_variable);
  if (!site_file || !*site_file) {
    throw SiteError(std::string("no site: set ") + site_variable +
                    " to a site file (examples/sim/earthquake_site.yaml; docs/sim.md) before starting the robot");
  }
  Site site = load_site(site_file);
  if (const char* timeline = std::getenv(timeline_variable); timeline && *timeline) {
    site.timeline = load_timeline(timeline, site);
  }
  return site;
}

}  // namespace tandem::sim
