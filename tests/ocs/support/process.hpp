#pragma once
// Test support: the `tandem` program as separate processes (fork and exec), with their output in
// files, killed when the test ends.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace tandem::ocs::testing {

/// One running program; SIGTERM (then SIGKILL) when it goes.
class Process {
public:
  Process(const std::vector<std::string>& argv, const std::filesystem::path& output,
          const std::vector<std::pair<std::string, std::string>>& environment = {})
      : output_(output) {
    // Everything the child needs is made before fork: after it, only exec-safe calls.
    std::vector<std::string> env;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string entry = *e;
      bool replaced = false;
      for (const auto& [k, v] : environment) replaced = replaced || entry.rfind(k + "=", 0) == 0;
      if (!replaced) env.push_back(entry);
    }
    for (const auto& [k, v] : environment) env.push_back(k + "=" + v);
    std::vector<char*> args, envp;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);
    const int out = ::open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    pid_ = ::fork();
    if (pid_ == 0) {
      sigset_t none;
      sigemptyset(&none);
      ::sigprocmask(SIG_SETMASK, &none, nullptr);
      if (out >= 0) {
        ::dup2(out, 1);
        ::dup2(out, 2);
      }
      ::execve(args[0], args.data(), envp.data());
      ::_exit(127);
    }
    if (out >= 0) ::close(out);
  }
  ~Process() { stop(); }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  [[nodiscard]] bool started() const noexcept { return pid_ > 0; }
  /// SIGTERM, and SIGKILL if it has not ended after a while; returns its exit status.
  int stop(int sig = SIGTERM) {
    if (pid_ <= 0) return status_;
    ::kill(pid_, sig);
    for (int i = 0; i < 3000; ++i) {
      if (reap(false)) return status_;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid_, SIGKILL);
    reap(true);
    return status_;
  }
  /// Kills it at once (SIGKILL): what a crash looks like to the others.
  void kill() { stop(SIGKILL); }
  [[nodiscard]] bool running() { return pid_ > 0 && !reap(false); }
  [[nodiscard]] std::string output() const {
    std::ifstream in(output_);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

private:
  bool reap(bool wait) {
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, wait ? 0 : WNOHANG);
    if (r != pid_) return false;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    pid_ = -1;
    return true;
  }

  std::filesystem::path output_;
  pid_t pid_ = -1;
  int status_ = -1;
};

struct Ran {
  int status = -1;
  std::string output;
};

/// Runs a program to its end (at most `patience`), returning its exit status and output.
inline Ran run_program(const std::vector<std::string>& argv, const std::filesystem::path& output,
                       std::chrono::seconds patience = std::chrono::seconds(60),
                       const std::vector<std::pair<std::string, std::string>>& environment = {}) {
  Process p(argv, output, environment);
  const auto deadline = std::chrono::steady_clock::now() + patience;
  while (p.running() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  Ran r;
  r.status = p.stop();
  r.output = p.output();
  return r;
}

/// The number in `file` once a program wrote it there (its --port-file), nullopt after `patience`.
inline std::optional<std::uint16_t> wait_for_port(const std::filesystem::path& file,
                                                  std::chrono::seconds patience = std::chrono::seconds(60)) {
  const auto deadline = std::chrono::steady_clock::now() + patience;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(file);
    int port = 0;
    if (in >> port && port > 0) return static_cast<std::uint16_t>(port);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return std::nullopt;
}

}  // namespace tandem::ocs::testing
