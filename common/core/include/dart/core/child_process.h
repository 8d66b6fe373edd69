// A child process with stdout and stderr in a log file (posix_spawn), for the services that
// `dart run --processes` starts and for tests that kill real processes. The destructor kills
// and reaps a child that is still running.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace dart {

class ChildProcess {
 public:
  // Starts argv[0] (a path) with the arguments; throws dart::Error when it cannot be started.
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& log);
  ~ChildProcess();
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool Running();
  // The exit code (128 + signal when killed by one) once it has exited, -1 while it runs.
  int exit_code() const { return exit_code_; }
  // Waits for the exit; -1 on timeout.
  int Wait(std::chrono::milliseconds timeout);
  void Signal(int signal);  // no-op once it has exited
  // SIGTERM, then SIGKILL after `grace`; returns the exit code.
  int Terminate(std::chrono::milliseconds grace);
  std::string Log() const;
  const std::filesystem::path& log_path() const { return log_; }

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
  std::filesystem::path log_;
};

}  // namespace dart
