#include "terminal.hpp"

#include <poll.h>
#include <unistd.h>

#include <sstream>

#include "tandem/core/autonomy.hpp"

namespace tandem::app {

namespace {

std::string stamp(Time t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "[%8.2f s] ", std::chrono::duration<double>(t).count());
  return buf;
}

/// An answer typed at the terminal: JSON when it parses (numbers, lists, objects), else text.
Value typed(const std::string& text) {
  Value v = Value::parse(text, nullptr, false);
  return v.is_discarded() ? Value(text) : v;
}

}  // namespace

TerminalOperator::TerminalOperator(engine::Executive& executive, std::FILE* out) : executive_(executive), out_(out) {}

TerminalOperator::~TerminalOperator() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void TerminalOperator::print(const std::string& line) const {
  std::fputs(line.c_str(), out_);
  std::fputc('\n', out_);
  std::fflush(out_);
}

void TerminalOperator::read_input() {
  thread_ = std::thread([this] { reader(); });
}

std::optional<engine::StatusReport> TerminalOperator::result() const {
  const std::lock_guard lock(mutex_);
  return result_;
}

void TerminalOperator::on_event(const Event& e) {
  const std::string at = stamp(e.time);
  const std::string path(e.path);
  switch (e.kind) {
    case EventKind::entered: print(at + "-> " + path); break;
    case EventKind::exited: {
      if (e.outcome >= 0) print(at + "   " + path + " : " + std::string(e.outcome_name));
      const std::lock_guard lock(mutex_);
      std::erase_if(questions_, [&](const Question& o) { return o.path == path; });
      break;
    }
    case EventKind::outcome_requested: {
      Question q{Question::Kind::outcome, path, std::string(e.outcome_name),
                 path + " suggests '" + std::string(e.outcome_name) + "', which requires autonomy above '" +
                     std::string(to_string(e.autonomy)) + "'. Enter confirms; or type another outcome."};
      print(at + "?  " + q.text);
      const std::lock_guard lock(mutex_);
      std::erase_if(questions_, [&](const Question& o) { return o.path == path; });
      questions_.push_back(std::move(q));
      changed_.notify_all();
      break;
    }
    case EventKind::request_withdrawn: {
      print(at + "   " + path + " no longer suggests an outcome");
      const std::lock_guard lock(mutex_);
      std::erase_if(questions_, [&](const Question& o) { return o.path == path && o.kind == Question::Kind::outcome; });
      break;
    }
    case EventKind::input_requested: {
      const Value& r = e.data ? *e.data : Value();
      std::string text = path + " asks for " + r.value("type", std::string("a value"));
      if (r.contains("prompt")) text += ": " + r["prompt"].get<std::string>();
      if (r.contains("format")) text += " (" + r["format"].get<std::string>() + ")";
      if (r.contains("error")) text += " — " + r["error"].get<std::string>();
      print(at + "?  " + text);
      const std::lock_guard lock(mutex_);
      questions_.push_back({Question::Kind::input, path, "", text});
      changed_.notify_all();
      break;
    }
    case EventKind::outcome_held:
      print(at + "   " + path + " : '" + std::string(e.outcome_name) + "' held by the lock");
      break;
    case EventKind::locked: print(at + "   locked " + path); break;
    case EventKind::unlocked: print(at + "   unlocked " + path); break;
    case EventKind::paused: print(at + "   paused"); break;
    case EventKind::resumed: print(at + "   resumed"); break;
    case EventKind::autonomy_changed: print(at + "   autonomy " + std::string(to_string(e.autonomy))); break;
    case EventKind::log:
      print(at + "   [" + std::string(to_string(e.severity)) + "] " + (path.empty() ? "" : path + ": ") +
            std::string(e.message));
      break;
    case EventKind::feedback: {
      if (!e.accepted) print(at + "!  " + std::string(e.outcome_name) + " refused: " + std::string(e.message));
      // A refused answer leaves its question open for the next line; an accepted one closes it.
      const std::lock_guard lock(mutex_);
      for (auto it = questions_.begin(); it != questions_.end(); ++it) {
        if (it->answer != e.command) continue;
        if (e.accepted) {
          questions_.erase(it);
        } else {
          it->answer = 0;
          changed_.notify_all();
        }
        break;
      }
      break;
    }
    default: break;
  }
}

void TerminalOperator::on_status(const engine::StatusReport& r) {
  switch (r.status) {
    case engine::Status::finished:
    case engine::Status::failed:
    case engine::Status::error: {
      print(std::string(to_string(r.status)) + (r.detail.empty() ? "" : ": " + r.detail));
      {
        const std::lock_guard lock(mutex_);
        result_ = r;
        stopping_ = true;
      }
      changed_.notify_all();
      executive_.stop();
      break;
    }
    default: break;
  }
}

void TerminalOperator::command(const std::string& line) {
  std::istringstream in(line.substr(1));
  std::string verb, a, b;
  in >> verb >> a >> b;
  Command c{.id = next_id_++, .action = command::Pause{}};
  if (verb == "autonomy") {
    const auto level = parse_autonomy(a);
    if (!level) return print("!  autonomy takes off, low, high or full");
    c.action = command::SetAutonomy{*level};
  } else if (verb == "force") {
    c.action = command::Force{a, b};
  } else if (verb == "lock") {
    c.action = command::Lock{a};
  } else if (verb == "unlock") {
    c.action = command::Unlock{a};
  } else if (verb == "pause") {
    c.action = command::Pause{};
  } else if (verb == "resume") {
    c.action = command::Resume{};
  } else if (verb == "repeat") {
    c.action = command::Repeat{a};
  } else if (verb == "preempt") {
    c.action = command::Preempt{};
  } else {
    return print(
        "   commands: :autonomy LEVEL, :force OUTCOME [PATH], :lock [PATH], :unlock [PATH], :pause, :resume, "
        ":repeat [PATH], :preempt");
  }
  executive_.submit(std::move(c));
}

void TerminalOperator::answer(const Question& q, const std::string& line) {
  if (q.kind == Question::Kind::input) {
    executive_.submit({.id = q.answer, .action = command::AnswerInput{q.path, typed(line)}});
  } else if (line.empty() || line == "y" || line == "yes") {
    executive_.submit({.id = q.answer, .action = command::Confirm{q.path, q.outcome}});
  } else {
    executive_.submit({.id = q.answer, .action = command::Force{line, q.path}});
  }
}

void TerminalOperator::reader() {
  std::string partial;
  for (;;) {
    // Pair pending questions with typed lines; commands apply at once.
    {
      std::unique_lock lock(mutex_);
      if (stopping_) return;
      const auto open = [&] {
        return std::find_if(questions_.begin(), questions_.end(), [](const Question& q) { return q.answer == 0; });
      };
      while (!lines_.empty() && (lines_.front().starts_with(":") || open() != questions_.end())) {
        std::string line = std::move(lines_.front());
        lines_.pop_front();
        if (line.starts_with(":")) {
          lock.unlock();
          command(line);
          lock.lock();
          continue;
        }
        auto q = open();
        q->answer = next_id_++;
        const Question asked = *q;
        lock.unlock();
        answer(asked, line);
        lock.lock();
      }
      if (eof_) {
        if (open() != questions_.end()) {
          questions_.clear();
          lock.unlock();
          print("!  no answer on standard input: preempting");
          executive_.submit({.id = next_id_++, .action = command::Preempt{}});
          lock.lock();
        }
        changed_.wait_for(lock, std::chrono::milliseconds(100));
        continue;
      }
    }
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
    const std::lock_guard lock(mutex_);
    if (n <= 0) {
      if (!partial.empty()) lines_.push_back(std::exchange(partial, {}));
      eof_ = true;
      continue;
    }
    partial.append(buf, static_cast<std::size_t>(n));
    for (std::size_t nl; (nl = partial.find('\n')) != std::string::npos;) {
      std::string line = partial.substr(0, nl);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(std::move(line));
      partial.erase(0, nl + 1);
    }
  }
}

}  // namespace tandem::app
