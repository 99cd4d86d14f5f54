#include "tandem/sim/world.hpp"

#include <utility>

#include "tandem/core/event.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace tandem::sim {

namespace {

constexpr double eps = 1e-9;

[[nodiscard]] double round_to(double v, double step) {
  return std::round(v / step) * step;
}

}  // namespace

std::string_view to_string(CheckpointStatus status) noexcept {
  switch (status) {
    case CheckpointStatus::pending: return "pending";
    case CheckpointStatus::measured: return "measured";
    case CheckpointStatus::skipped: return "skipped";
    case CheckpointStatus::failed: return "failed";
  }
  return "pending";
}

World::World(Site site)
    : site_(std::move(site)),
      blocked_(site_.walkways.size(), false),
      done_(site_.timeline.size(), false),
      reports_(site_.checkpoints.size()) {
  node_ = index_of(site_.robot.start);
  arm_ = arm_target_ = site_.robot.arm_height;
  advance(0);
  arrive(node_);
}

int World::index_of(const std::string& node) const {
  for (std::size_t i = 0; i < site_.nodes.size(); ++i) {
    if (site_.nodes[i].id == node) return static_cast<int>(i);
  }
  return -1;
}

std::string World::at() const {
  return node_ >= 0 ? site_.nodes[static_cast<std::size_t>(node_)].id : std::string();
}

bool World::arrived() const {
  return goal_ >= 0 && node_ == goal_;
}

bool World::blocked(const std::string& walkway) const {
  for (std::size_t i = 0; i < site_.walkways.size(); ++i) {
    if (site_.walkways[i].id == walkway) return blocked_[i];
  }
  return false;
}

std::vector<std::string> World::path() const {
  std::vector<std::string> out;
  for (const Leg& l : legs_) out.push_back(site_.nodes[static_cast<std::size_t>(l.to)].id);
  return out;
}

// ---- time ----

void World::advance(double t) {
  for (;;) {
    // The world moves up to the next timed event that is due, then it happens.
    std::optional<std::size_t> next;
    for (std::size_t i = 0; i < site_.timeline.size(); ++i) {
      const auto& at = site_.timeline[i].at;
      if (!done_[i] && at && *at <= t && (!next || *at < *site_.timeline[*next].at)) next = i;
    }
    const double until = next ? std::max(*site_.timeline[*next].at, time_) : t;
    move(until);
    time_ = std::max(time_, until);
    if (!next) return;
    happen(*next);
  }
}

void World::move(double until) {
  const double dt = until - time_;
  if (dt <= 0) return;
  const RobotSpec& r = site_.robot;
  // The arm and the flippers move at their own pace.
  if (std::abs(arm_ - arm_target_) > eps) {
    const double step = r.arm_speed * dt;
    arm_ = arm_ < arm_target_ ? std::min(arm_target_, arm_ + step) : std::max(arm_target_, arm_ - step);
    ++robot_revision_;
  }
  const double want = flippers_target_ ? 1.0 : 0.0;
  if (std::abs(flippers_ - want) > eps) {
    const double step = dt / r.flipper_seconds;
    flippers_ = flippers_ < want ? std::min(want, flippers_ + step) : std::max(want, flippers_ - step);
    ++robot_revision_;
  }
  // Driving: leg after leg; each node reached on the way is an arrival at its own time.
  double left = r.speed * dt;
  double clock = time_;
  while (left > eps && !legs_.empty()) {
    const Leg leg = legs_.front();
    const Walkway& w = site_.walkways[static_cast<std::size_t>(leg.walkway)];
    if (node_ >= 0) {  // leaving a node
      walkway_ = leg.walkway;
      from_ = node_;
      along_ = 0;
      node_ = -1;
    } else if (walkway_ == leg.walkway && leg.to == from_) {  // turning back
      from_ = index_of(from_ == index_of(w.from) ? w.to : w.from);
      along_ = w.length - along_;
    }
    const double rest = w.length - along_;
    ++robot_revision_;
    if (left + eps < rest) {
      along_ += left;
      break;
    }
    left -= rest;
    clock += rest / r.speed;
    legs_.erase(legs_.begin());
    node_ = leg.to;
    walkway_ = from_ = escape_ = -1;
    along_ = 0;
    const double saved = time_;
    time_ = clock;
    arrive(node_);
    time_ = saved;
  }
}

void World::arrive(int node) {
  const std::string& id = site_.nodes[static_cast<std::size_t>(node)].id;
  for (std::size_t i = 0; i < site_.timeline.size(); ++i) {
    if (!done_[i] && site_.timeline[i].reached == id) happen(i);
  }
}

void World::happen(std::size_t index) {
  done_[index] = true;
  const TimelineEvent& e = site_.timeline[index];
  const std::string note = e.note.empty() ? std::string() : ": " + e.note;
  if (!e.collapse.empty()) {
    const Walkway* w = site_.walkway(e.collapse);
    const auto i = static_cast<std::size_t>(w - site_.walkways.data());
    if (blocked_[i]) return;
    blocked_[i] = true;
    if (node_ < 0 && walkway_ == static_cast<int>(i)) escape_ = from_;  // the debris is ahead of it
    ++site_revision_;
    news_.push_back("walkway " + w->id + " (" + w->from + " - " + w->to + ") collapsed" + note);
    const bool on_path =
        std::any_of(legs_.begin(), legs_.end(), [&](const Leg& l) { return l.walkway == static_cast<int>(i); });
    if (on_path) plan();
  } else if (e.damage_arm) {
    arm_limit_ = arm_limit_ ? std::min(*arm_limit_, *e.damage_arm) : *e.damage_arm;
    arm_ = std::min(arm_, *arm_limit_);
    arm_target_ = std::min(arm_target_, *arm_limit_);
    ++robot_revision_;
    news_.push_back("the sensor arm was hit and cannot lift the camera above " +
                    std::to_string(*arm_limit_).substr(0, 4) + " m any more" + note);
  }
}

// ---- driving ----

std::optional<std::vector<World::Leg>> World::shortest_path(int goal) const {
  const std::size_t n = site_.nodes.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<Leg> via(n);  // how each node is reached: the walkway and the node it comes from (in `to`)
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  const auto offer = [&](int node, double d, int walkway, int from) {
    const auto u = static_cast<std::size_t>(node);
    if (d + eps < dist[u]) {
      dist[u] = d;
      via[u] = {walkway, from};
      queue.emplace(d, node);
    }
  };
  if (node_ >= 0) {
    offer(node_, 0, -1, -1);
  } else {
    // On a walkway: back to where it came from, or on to its other end unless that collapsed.
    const Walkway& w = site_.walkways[static_cast<std::size_t>(walkway_)];
    const int other = index_of(from_ == index_of(w.from) ? w.to : w.from);
    // On a walkway that collapsed under it, only the way it can escape by is open.
    const bool broken = blocked_[static_cast<std::size_t>(walkway_)];
    if (!broken || escape_ == from_) offer(from_, along_, walkway_, -1);
    if (!broken || escape_ == other) offer(other, w.length - along_, walkway_, -1);
  }
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > dist[static_cast<std::size_t>(u)] + eps) continue;
    if (u == goal) break;
    for (std::size_t i = 0; i < site_.walkways.size(); ++i) {
      if (blocked_[i]) continue;
      const Walkway& w = site_.walkways[i];
      const int a = index_of(w.from), b = index_of(w.to);
      if (a == u) offer(b, d + w.length, static_cast<int>(i), u);
      if (b == u) offer(a, d + w.length, static_cast<int>(i), u);
    }
  }
  if (!std::isfinite(dist[static_cast<std::size_t>(goal)])) return std::nullopt;
  std::vector<Leg> legs;
  for (int v = goal; via[static_cast<std::size_t>(v)].walkway >= 0;) {
    const Leg step = via[static_cast<std::size_t>(v)];
    legs.push_back({step.walkway, v});
    if (step.to < 0) break;  // the first leg, from the robot's place on a walkway
    v = step.to;
  }
  std::reverse(legs.begin(), legs.end());
  return legs;
}

std::string World::describe(const std::vector<Leg>& legs) const {
  std::string out;
  for (const Leg& l : legs) out += (out.empty() ? "" : ", ") + site_.nodes[static_cast<std::size_t>(l.to)].id;
  return out.empty() ? "nowhere" : out;
}

void World::plan() {
  const std::string goal = site_.nodes[static_cast<std::size_t>(goal_)].id;
  if (auto legs = shortest_path(goal_)) {
    legs_ = std::move(*legs);
    replanned_ = true;
    news_.push_back("the path to " + goal + " is blocked: replanned via " + describe(legs_));
  } else {
    legs_.clear();
    unreachable_ = true;
    news_.push_back(goal + " is unreachable: no walkway leads there any more");
  }
  ++robot_revision_;
}

bool World::drive_to(const std::string& node) {
  goal_ = index_of(node);
  replanned_ = unreachable_ = false;
  legs_.clear();
  ++robot_revision_;
  if (goal_ < 0) {
    unreachable_ = true;
    return false;
  }
  auto legs = shortest_path(goal_);
  if (!legs) {
    unreachable_ = true;
    return false;
  }
  legs_ = std::move(*legs);
  return true;
}

void World::halt() {
  if (!legs_.empty()) ++robot_revision_;
  legs_.clear();
}

// ---- arm, flippers, camera ----

double World::lift() const noexcept {
  return flippers_ * site_.robot.flipper_lift;
}

double World::arm_reach() const noexcept {
  return arm_limit_ ? std::min(*arm_limit_, site_.robot.arm_max) : site_.robot.arm_max;
}

bool World::lift_arm(double height) {
  // The arm's own share of the height, with the flippers as they will be.
  const double share = height - (flippers_target_ ? site_.robot.flipper_lift : 0.0);
  if (share > site_.robot.arm_max + eps) return false;
  arm_target_ = std::clamp(share, 0.0, arm_reach());
  ++robot_revision_;
  return true;
}

bool World::arm_moving() const noexcept {
  return std::abs(arm_ - arm_target_) > eps;
}

void World::set_flippers(bool deployed) {
  flippers_target_ = deployed;
  ++robot_revision_;
}

bool World::flippers_moving() const noexcept {
  return std::abs(flippers_ - (flippers_target_ ? 1.0 : 0.0)) > eps;
}

double World::camera_height() const noexcept {
  return arm_ + lift();
}

std::optional<double> World::read(const std::string& checkpoint, Device device) const {
  const Checkpoint* cp = site_.checkpoint(checkpoint);
  if (!cp || cp->device != device || at() != cp->node) return std::nullopt;
  if (camera_height() + site_.robot.camera_tolerance + eps >= cp->height) return cp->reading;
  // Too low: the camera sees the device at a slant and reads a wrong value on its scale, the same
  // for the same place and height, and never close to the truth.
  std::uint32_t h = state_id_of(cp->id) ^ static_cast<std::uint32_t>(std::lround(camera_height() * 1000));
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  const double span = cp->max - cp->min;
  double v = cp->min + span * (static_cast<double>(h % 10000) / 10000.0);
  if (std::abs(v - cp->reading) < 0.25 * span) v = v + 0.5 * span > cp->max ? v - 0.5 * span : v + 0.5 * span;
  return round_to(v, span / 1000);
}

// ---- the report ----

void World::report(const std::string& checkpoint, CheckpointStatus status, std::optional<double> reading,
                   bool shut_down) {
  for (std::size_t i = 0; i < site_.checkpoints.size(); ++i) {
    if (site_.checkpoints[i].id == checkpoint) {
      reports_[i] = {status, reading, shut_down};
      ++site_revision_;
      return;
    }
  }
}

CheckpointStatus World::status(const std::string& checkpoint) const {
  for (std::size_t i = 0; i < site_.checkpoints.size(); ++i) {
    if (site_.checkpoints[i].id == checkpoint) return reports_[i].status;
  }
  return CheckpointStatus::pending;
}

std::optional<double> World::reported_reading(const std::string& checkpoint) const {
  for (std::size_t i = 0; i < site_.checkpoints.size(); ++i) {
    if (site_.checkpoints[i].id == checkpoint) return reports_[i].reading;
  }
  return std::nullopt;
}

std::vector<std::string> World::shut_down() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < site_.checkpoints.size(); ++i) {
    if (reports_[i].shut_down) out.push_back(site_.checkpoints[i].machine);
  }
  return out;
}

std::vector<std::string> World::take_news() {
  return std::exchange(news_, {});
}

// ---- telemetry ----

Value World::site_json() const {
  Value nodes = Value::array();
  for (const auto& n : site_.nodes) nodes.push_back({{"id", n.id}, {"x", n.x}, {"y", n.y}});
  Value walkways = Value::array();
  for (std::size_t i = 0; i < site_.walkways.size(); ++i) {
    const auto& w = site_.walkways[i];
    walkways.push_back({{"id", w.id}, {"from", w.from}, {"to", w.to}, {"length", w.length}, {"blocked", blocked_[i]}});
  }
  Value checkpoints = Value::array();
  for (std::size_t i = 0; i < site_.checkpoints.size(); ++i) {
    const auto& c = site_.checkpoints[i];
    const Report& r = reports_[i];
    checkpoints.push_back({{"id", c.id},
                           {"node", c.node},
                           {"device", std::string(to_string(c.device))},
                           {"height", c.height},
                           {"status", std::string(to_string(r.status))},
                           {"reading", r.reading ? Value(*r.reading) : Value()},
                           {"unit", c.unit},
                           {"machine", c.machine},
                           {"shut_down", r.shut_down}});
  }
  return {{"name", site_.name},         {"time", time_},           {"nodes", nodes}, {"walkways", walkways},
          {"checkpoints", checkpoints}, {"shut_down", shut_down()}};
}

Value World::robot_json() const {
  double x = 0, y = 0;
  if (node_ >= 0) {
    x = site_.nodes[static_cast<std::size_t>(node_)].x;
    y = site_.nodes[static_cast<std::size_t>(node_)].y;
  } else {
    const Walkway& w = site_.walkways[static_cast<std::size_t>(walkway_)];
    const SiteNode& a = site_.nodes[static_cast<std::size_t>(from_)];
    const SiteNode& b = *site_.node(a.id == w.from ? w.to : w.from);
    const double f = std::clamp(along_ / w.length, 0.0, 1.0);
    x = a.x + (b.x - a.x) * f;
    y = a.y + (b.y - a.y) * f;
  }
  const RobotSpec& r = site_.robot;
  return {{"time", time_},
          {"x", x},
          {"y", y},
          {"at", node_ >= 0 ? Value(at()) : Value()},
          {"path", path()},
          {"goal", goal_ >= 0 ? Value(site_.nodes[static_cast<std::size_t>(goal_)].id) : Value()},
          {"arm",
           {{"height", camera_height()},
            {"max", r.arm_max + lift()},
            {"damaged", arm_limit_.has_value()},
            {"limit", arm_limit_ ? Value(*arm_limit_) : Value()}}},
          {"flippers", flippers_target_},
          {"flipper_lift", lift()}};
}

}  // namespace tandem::sim
