#include "dart/dds/shutdown_signal.h"

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <mutex>

namespace dart::dds {
namespace {

std::atomic<int> g_signal{0};
std::atomic<bool> g_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

std::mutex g_mutex;
std::condition_variable g_cv;

extern "C" void HandleSignal(int signal) {
  g_signal.store(signal);
  g_requested.store(true);
}

}  // namespace

void ShutdownSignal::Install() {
  g_requested = false;
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = HandleSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

void ShutdownSignal::Request() {
  g_requested = true;
  g_cv.notify_all();
}

bool ShutdownSignal::Requested() { return g_requested.load(); }

int ShutdownSignal::Signal() { return g_signal.load(); }

bool ShutdownSignal::WaitFor(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock<std::mutex> lock(g_mutex);
  while (!g_requested.load()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    g_cv.wait_for(lock, std::min<std::chrono::steady_clock::duration>(
                            deadline - now, std::chrono::milliseconds(50)));
  }
  return true;
}

}  // namespace dart::dds
