#include "tandem/engine/executive.hpp"

#include <algorithm>
#include <sstream>

namespace tandem::engine {

std::string_view to_string(Status status) noexcept {
  switch (status) {
    case Status::ready: return "ready";
    case Status::started: return "started";
    case Status::running: return "running";
    case Status::finished: return "finished";
    case Status::failed: return "failed";
    case Status::switching: return "switching";
    case Status::switched: return "switched";
    case Status::error: return "error";
  }
  return "error";
}

/// Forwards the events of whichever behavior runs to the executive's listeners.
class Executive::Relay final : public Observer {
public:
  explicit Relay(Executive& e) : e_(e) {}
  void on_event(const Event& event) override { e_.on_behavior_event(event); }

private:
  Executive& e_;
};

Executive::Executive(Clock& clock, Options options)
    : clock_(clock), options_(options), relay_(std::make_unique<Relay>(*this)) {
  next_beat_ = clock_.now();
  last_heard_ = clock_.now();
  worker_ = std::thread([this] { worker_loop(); });
}

Executive::~Executive() {
  stop();
  if (loop_.joinable()) loop_.join();
  {
    const std::lock_guard lock(work_mutex_);
    work_stopping_ = true;
  }
  work_wake_.notify_all();
  worker_.join();
  if (behavior_) {
    behavior_->remove_observer(*relay_);
    behavior_->stop();
  }
}

void Executive::add_listener(Listener& listener) {
  listeners_.push_back(&listener);
}

void Executive::enqueue(Task task) {
  {
    const std::lock_guard lock(mutex_);
    inbox_.push_back(std::move(task));
  }
  wake_.notify_one();
}

void Executive::enqueue_work(Task task) {
  {
    const std::lock_guard lock(work_mutex_);
    work_.push_back(std::move(task));
  }
  work_wake_.notify_one();
}

void Executive::worker_loop() {
  for (;;) {
    Task task;
    {
      std::unique_lock lock(work_mutex_);
      work_wake_.wait(lock, [&] { return work_stopping_ || !work_.empty(); });
      if (work_.empty()) return;
      task = std::move(work_.front());
      work_.pop_front();
    }
    task();
  }
}

void Executive::heard() {
  last_heard_ = clock_.now();
  if (link_lost_) {
    link_lost_ = false;
    if (behavior_) behavior_->log(Severity::info, "", "operator link restored");
  }
}

void Executive::heard_operator() {
  enqueue([this] { heard(); });
}

void Executive::set_operator_connected(bool connected) {
  enqueue([this, connected] {
    operator_connected_ = connected;
    heard();
  });
}

void Executive::submit(Command command) {
  enqueue([this, command = std::move(command)]() mutable {
    if (behavior_ && behavior_->running()) {
      behavior_->submit(std::move(command));
      return;
    }
    Event e;
    e.kind = EventKind::feedback;
    e.time = clock_.now();
    e.command = command.id;
    e.accepted = false;
    e.message = "no behavior is running";
    e.outcome_name = name_of(command);
    for (Listener* l : listeners_) l->on_event(e);
  });
}

void Executive::start(Preparation prepare, CommandId command, std::optional<Autonomy> autonomy) {
  enqueue_work([this, prepare = std::move(prepare), command, autonomy] {
    std::shared_ptr<Prepared> ready;
    std::string error;
    try {
      ready = std::make_shared<Prepared>(prepare());
      if (!ready->behavior) error = "the preparation produced no behavior";
    } catch (const std::exception& e) {
      error = e.what();
    }
    enqueue([this, ready, error, command, autonomy] {
      if (!error.empty()) return report(Status::error, "cannot start: " + error, command, Refusal::preparation);
      if (behavior_ && behavior_->running()) {
        return report(Status::error, "cannot start '" + ready->name + "': '" + name_ + "' is running; preempt it first",
                      command, Refusal::busy);
      }
      if (behavior_) behavior_->remove_observer(*relay_);
      behavior_ = std::move(ready->behavior);
      name_ = ready->name;
      id_ = ready->id;
      reported_end_ = false;
      if (autonomy) behavior_->set_initial_autonomy(*autonomy);
      behavior_->add_observer(*relay_);
      report(Status::started, {}, command, Refusal::none, behavior_->autonomy());
      behavior_->start(clock_.now());
      if (behavior_->running()) report(Status::running);
    });
  });
}

void Executive::switch_to(Preparation prepare, CommandId command) {
  enqueue([this, command] {
    switch_pending_ = true;
    report(Status::switching, {}, command);
  });
  enqueue_work([this, prepare = std::move(prepare), command] {
    std::shared_ptr<Prepared> ready;
    std::string error;
    try {
      ready = std::make_shared<Prepared>(prepare());
      if (!ready->behavior) error = "the preparation produced no behavior";
    } catch (const std::exception& e) {
      error = e.what();
    }
    enqueue([this, ready, error, command] {
      switch_pending_ = false;
      if (!error.empty())
        return report(Status::error, "switch refused: the new version " + error, command, Refusal::preparation);
      if (!behavior_ || !behavior_->running())
        return report(Status::error, "switch refused: no behavior is running", command, Refusal::not_running);
      // At the tick boundary: B has just finished a tick and will not tick again until this returns.
      if (auto refusal = switch_behavior(*behavior_, *ready->behavior)) {
        return report(Status::error,
                      "switch refused [" + refusal->condition + "]" +
                          (refusal->path.empty() ? "" : " at " + refusal->path) + ": " + refusal->message,
                      command, Refusal::switch_condition);
      }
      std::unique_ptr<Behavior> old = std::exchange(behavior_, std::move(ready->behavior));
      old->remove_observer(*relay_);
      name_ = ready->name;
      id_ = ready->id;
      report(Status::switched, {}, command);
      release(std::shared_ptr<const Behavior>(std::move(old)));  // B' ticks meanwhile
    });
  });
}

void Executive::release(std::shared_ptr<const void> garbage) {
  if (!garbage) return;
  enqueue_work([garbage = std::move(garbage)]() mutable { garbage.reset(); });
}

void Executive::post(std::function<void(const Behavior*)> fn) {
  enqueue([this, fn = std::move(fn)] { fn(behavior_.get()); });
}

std::future<Snapshot> Executive::snapshot() {
  auto promise = std::make_shared<std::promise<Snapshot>>();
  auto future = promise->get_future();
  enqueue([this, promise] { promise->set_value(take_snapshot()); });
  return future;
}

Snapshot Executive::take_snapshot() const {
  Snapshot s;
  s.behavior = name_;
  s.behavior_id = id_;
  if (!behavior_) return s;
  s.status = behavior_->status();
  s.autonomy = behavior_->autonomy();
  s.paused = behavior_->paused();
  if (!behavior_->running()) return s;
  for (const Node* n : behavior_->active_nodes()) {
    s.active.push_back({n->id(), n->path(), n->requested().wire_index(), n->held().wire_index(), n->locked()});
  }
  return s;
}

void Executive::report(Status status, std::string detail, CommandId command, Refusal refusal,
                       std::optional<Autonomy> autonomy) {
  const StatusReport r{status, name_, id_, std::move(detail), command, refusal, autonomy};
  for (Listener* l : listeners_) l->on_status(r);
}

void Executive::on_behavior_event(const Event& e) {
  for (Listener* l : listeners_) l->on_event(e);
}

void Executive::drain() {
  std::deque<Task> tasks;
  {
    const std::lock_guard lock(mutex_);
    tasks.swap(inbox_);
  }
  for (auto& t : tasks) t();
}

void Executive::tick() {
  if (!behavior_ || !behavior_->running()) return;
  behavior_->tick(clock_.now());
  if (behavior_->running() || reported_end_) return;
  reported_end_ = true;
  switch (behavior_->status()) {
    case BehaviorStatus::finished: report(Status::finished, behavior_->outcome()); break;
    case BehaviorStatus::failed: report(Status::failed, behavior_->failure()); break;
    case BehaviorStatus::preempted: report(Status::finished, std::string(preempted_outcome)); break;
    default: break;
  }
}

void Executive::beat() {
  const Time now = clock_.now();
  if (now < next_beat_) return;
  next_beat_ += options_.heartbeat_period;
  if (next_beat_ <= now) next_beat_ = now + options_.heartbeat_period;
  Heartbeat h;
  h.behavior_id = id_;
  if (behavior_ && behavior_->running()) {
    for (const Node* n : behavior_->active_nodes()) h.active.push_back(n->id());
    h.autonomy = behavior_->autonomy();
    h.running = true;
  }
  for (Listener* l : listeners_) l->on_heartbeat(h);
}

void Executive::check_link() {
  if (operator_connected_ || link_lost_ || clock_.now() - last_heard_ < options_.link_loss.timeout) return;
  link_lost_ = true;
  if (!behavior_ || !behavior_->running()) return;
  std::ostringstream timeout;  // "10", "0.5"
  timeout << std::chrono::duration<double>(options_.link_loss.timeout).count();
  const std::string seconds = timeout.str();
  const auto drop = options_.link_loss.drop_to;
  if (drop && static_cast<int>(behavior_->autonomy()) > static_cast<int>(*drop)) {
    behavior_->log(Severity::warning, "",
                   "no operator heard for " + seconds + " s: autonomy dropped to '" + std::string(to_string(*drop)) +
                       "'; waiting transitions keep waiting");
    behavior_->submit({.id = 0, .action = command::SetAutonomy{*drop}});
  } else {
    behavior_->log(Severity::warning, "",
                   "no operator heard for " + seconds + " s: keeping autonomy '" +
                       std::string(to_string(behavior_->autonomy())) + "'; waiting transitions keep waiting");
  }
}

Time Executive::wake_time() const {
  Time t = next_beat_;
  if (behavior_ && behavior_->running()) t = std::min(t, behavior_->next_due());
  if (!link_lost_ && !operator_connected_) t = std::min(t, last_heard_ + options_.link_loss.timeout);
  return t;
}

void Executive::spin_once() {
  drain();
  tick();
  beat();
  check_link();
}

void Executive::run() {
  for (;;) {
    spin_once();
    const Time wake = wake_time();
    std::unique_lock lock(mutex_);
    if (stopping_) return;
    if (!inbox_.empty()) continue;
    if (clock_.real_time()) {
      const auto delay = wake - clock_.now();
      wake_.wait_for(lock, std::max(delay, Duration::zero()), [&] { return stopping_ || !inbox_.empty(); });
    } else if (!behavior_ || !behavior_->running() || behavior_->next_due() == Time::max()) {
      // Simulated time moves only while a behavior has something to do: waiting for a start, a
      // preparation or the operator takes no simulated time.
      wake_.wait(lock, [&] { return stopping_ || !inbox_.empty(); });
    } else {
      lock.unlock();
      clock_.sleep_until(wake);
    }
  }
}

void Executive::run_in_thread() {
  loop_ = std::thread([this] { run(); });
}

void Executive::join() {
  if (loop_.joinable() && loop_.get_id() != std::this_thread::get_id()) loop_.join();
}

void Executive::stop() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
}

}  // namespace tandem::engine
