#pragma once
// The operator at a terminal: prints what the behavior does and asks when it waits. Standard input
// answers the questions in order (so a script can be piped in); lines starting with ':' are
// commands (:autonomy LEVEL, :force OUTCOME [PATH], :lock [PATH], :unlock [PATH], :pause, :resume,
// :repeat [PATH], :preempt, :help).

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include "tandem/engine/executive.hpp"

namespace tandem::app {

class TerminalOperator final : public engine::Listener {
public:
  TerminalOperator(engine::Executive& executive, std::FILE* out);
  ~TerminalOperator() override;
  TerminalOperator(const TerminalOperator&) = delete;
  TerminalOperator& operator=(const TerminalOperator&) = delete;

  /// Starts reading standard input on a thread of its own.
  void read_input();

  void on_event(const Event& event) override;
  void on_status(const engine::StatusReport& report) override;

  /// How the behavior ended: set once it has.
  [[nodiscard]] std::optional<engine::StatusReport> result() const;

private:
  struct Question {
    enum class Kind { outcome, input } kind;
    std::string path;
    std::string outcome;   ///< outcome: what the robot suggests
    std::string text;      ///< what is printed
    CommandId answer = 0;  ///< the command that answered it, while its feedback is awaited
  };
  void reader();
  void answer(const Question& q, const std::string& line);
  void command(const std::string& line);
  void print(const std::string& line) const;

  engine::Executive& executive_;
  std::FILE* out_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Question> questions_;
  std::deque<std::string> lines_;
  bool eof_ = false;
  bool stopping_ = false;
  std::optional<engine::StatusReport> result_;
  CommandId next_id_ = 1;
  std::thread thread_;
};

}  // namespace tandem::app
