#pragma once
// Runs a child process with its output captured to a file, with bounded waits (tests never hang).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tabv/testing/dds_isolation.hpp"

extern char** environ;

namespace tabv::test {

class Process {
 public:
  /// Starts `args` (args[0] is the program); stdout and stderr both go to a temporary file.
  explicit Process(const std::vector<std::string>& args) {
    static int counter = 0;
    output_path_ = "/tmp/tabv_test_out_" + std::to_string(getpid()) + "_" + std::to_string(counter++);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, output_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Process() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    std::remove(output_path_.c_str());
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  bool started() const { return pid_ > 0; }
  void signal(int sig) { kill(pid_, sig); }

  /// Waits up to `timeout` for the exit. Returns false on timeout (the process is then killed,
  /// unless `kill_on_timeout` is false).
  bool wait(std::chrono::milliseconds timeout, bool kill_on_timeout = true) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      int status = 0;
      pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exited_ = true;
        status_ = status;
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!kill_on_timeout) return false;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    exited_ = true;
    status_ = -1;
    return false;
  }
  /// Exit code; -1 if it was killed by a signal or timed out.
  int exit_code() const { return (status_ >= 0 && WIFEXITED(status_)) ? WEXITSTATUS(status_) : -1; }
  bool dumped_core() const { return status_ >= 0 && WIFSIGNALED(status_); }
  /// Waits up to `timeout` until the output has `text`; false if it has not (the process runs on).
  bool wait_for_output(const std::string& text, std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (output().find(text) == std::string::npos) {
      if (std::chrono::steady_clock::now() >= until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }
  std::string output() const {
    std::ifstream in(output_path_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = -1;
  std::string output_path_;
};

using testing::isolate_dds;

/// What a finished child returned and printed; hung = it was still running after the timeout (then
/// killed, code -1).
struct ProcessResult {
  int code = -1;
  std::string out;
  bool core = false;
  bool hung = false;
};

/// Runs `args` to its end, at most `timeout`.
inline ProcessResult run_process(const std::vector<std::string>& args, std::chrono::milliseconds timeout) {
  Process p(args);
  ProcessResult r;
  r.hung = !p.wait(timeout);
  r.code = r.hung ? -1 : p.exit_code();
  r.out = p.output();
  r.core = !r.hung && p.dumped_core();
  return r;
}

inline int count_lines_with(const std::string& text, const std::string& needle) {
  int n = 0;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) n += line.find(needle) != std::string::npos ? 1 : 0;
  return n;
}

}  // namespace tabv::test
