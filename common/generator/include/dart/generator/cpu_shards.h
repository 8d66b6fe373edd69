// A batch split over CPU threads. At the generator's CPU sizes (measured at width 64: matrices
// 16-256 wide) one thread of OpenBLAS and torch per call is faster than both cores inside every
// call (OpenBLAS's
// threads wait by sched_yield between the many small products; docs/generator.md "Speed"), so
// the batch is cut into one shard per thread instead, each shard's products single-threaded.
#pragma once

#include <cstdint>
#include <functional>

#include "dart/core/blas_check.h"

namespace dart::generator {

// While alive: OpenBLAS and torch's intra-op pool at one thread each (both restored after).
class SingleThreadedMath {
 public:
  SingleThreadedMath();
  ~SingleThreadedMath();
  SingleThreadedMath(const SingleThreadedMath&) = delete;
  SingleThreadedMath& operator=(const SingleThreadedMath&) = delete;

 private:
  ScopedBlasThreads blas_{1};
  int torch_before_;
};

// `threads`, or for 0: OMP_NUM_THREADS when it is set (to a positive count), else the machine's
// cores.
int ResolveThreads(int threads);

// `items` rows cut into min(threads, items) contiguous shards of near-equal size (at least one).
class CpuShards {
 public:
  CpuShards(int threads, int64_t items);
  int count() const { return count_; }
  int64_t begin(int shard) const;
  int64_t size(int shard) const { return begin(shard + 1) - begin(shard); }
  // fn(shard) for every shard: shard 0 on the calling thread, the others on threads of their
  // own with the caller's autograd mode. After all have returned, the first exception (by
  // shard) is rethrown.
  void Run(const std::function<void(int)>& fn) const;

 private:
  int64_t items_;
  int count_;
};

}  // namespace dart::generator
