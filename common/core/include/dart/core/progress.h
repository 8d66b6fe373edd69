// Progress of long work on stderr: on a terminal a bar, "label [=====>    ] 42/100 1.2s eta 1.6s";
// otherwise (a log file) one line per tenth done, "label: 50/100 (50 %) 60.2 s, eta 60.1 s", so
// an hour of training in a log says how far it is. `enabled` false: silent. Thread-safe Tick().
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace dart {

class Progress {
 public:
  Progress(std::string label, int64_t total, bool enabled = true);
  ~Progress();
  void Tick(int64_t n = 1);
  void Set(int64_t done);
  void Done();

 private:
  void Draw(bool final);
  std::string label_;
  int64_t total_;
  std::atomic<int64_t> done_{0};
  bool enabled_;
  bool terminal_;
  int64_t logged_tenths_ = 0;  // not a terminal: the tenths already written
  bool finished_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace dart
