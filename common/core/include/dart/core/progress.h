// A progress bar on stderr for long work: "label [=====>    ] 42/100 1.2s eta 1.6s".
// Quiet when stderr is not a terminal unless forced; thread-safe Tick().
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
  bool finished_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace dart
