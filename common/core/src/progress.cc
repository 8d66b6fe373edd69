#include "dart/core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace dart {

Progress::Progress(std::string label, int64_t total, bool enabled)
    : label_(std::move(label)),
      total_(std::max<int64_t>(total, 1)),
      enabled_(enabled),
      terminal_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { Done(); }

void Progress::Tick(int64_t n) {
  done_ += n;
  Draw(false);
}

void Progress::Set(int64_t done) {
  done_ = done;
  Draw(false);
}

void Progress::Done() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (finished_) return;
    finished_ = true;
  }
  Draw(true);
}

void Progress::Draw(bool final) {
  if (!enabled_) return;
  std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
  if (final) {
    lock.lock();
  } else if (!lock.try_lock() || finished_) {
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  const int64_t done = std::min(done_.load(), total_);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = static_cast<double>(done) / static_cast<double>(total_);
  const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
  if (!terminal_) {
    const int64_t tenths = done * 10 / total_;
    if (tenths <= logged_tenths_) return;
    logged_tenths_ = tenths;
    std::fprintf(stderr, "%s: %lld/%lld (%.0f %%) %.1f s, eta %.1f s\n", label_.c_str(),
                 static_cast<long long>(done), static_cast<long long>(total_), 100.0 * fraction,
                 elapsed, eta);
    std::fflush(stderr);
    return;
  }
  if (!final && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<size_t>(filled), '=');
  if (filled < kWidth) bar += '>';
  bar.resize(kWidth, ' ');
  std::fprintf(stderr, "\r%s [%s] %lld/%lld %.1fs eta %.1fs%s", label_.c_str(), bar.c_str(),
               static_cast<long long>(done), static_cast<long long>(total_), elapsed, eta,
               final ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace dart
