#include "dart/generator/cpu_shards.h"

#include <ATen/Parallel.h>
#include <torch/torch.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <thread>
#include <vector>

namespace dart::generator {

SingleThreadedMath::SingleThreadedMath() : torch_before_(at::get_num_threads()) {
  // New threads take torch's count from this setting (at their first parallel op).
  at::set_num_threads(1);
}

SingleThreadedMath::~SingleThreadedMath() { at::set_num_threads(std::max(1, torch_before_)); }

int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  if (const char* env = std::getenv("OMP_NUM_THREADS")) {
    const int n = std::atoi(env);
    if (n > 0) return n;
  }
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

CpuShards::CpuShards(int threads, int64_t items)
    : items_(std::max<int64_t>(0, items)),
      count_(static_cast<int>(std::clamp<int64_t>(items_, 1, std::max(1, threads)))) {}

int64_t CpuShards::begin(int shard) const { return items_ * shard / count_; }

void CpuShards::Run(const std::function<void(int)>& fn) const {
  std::vector<std::exception_ptr> errors(static_cast<size_t>(count_));
  const bool grad = torch::GradMode::is_enabled();
  const auto run = [&](int s) {
    try {
      const torch::AutoGradMode mode(grad);
      fn(s);
    } catch (...) {
      errors[static_cast<size_t>(s)] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(static_cast<size_t>(count_ - 1));
  for (int s = 1; s < count_; ++s) threads.emplace_back(run, s);
  run(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace dart::generator
