// Which BLAS the process uses. libtorch on Debian links the generic libblas.so.3; with the
// reference BLAS behind it training is ~13x slower than with OpenBLAS (facts.md).
#pragma once

#include <string>

namespace dart {

struct BlasInfo {
  std::string path;  // resolved file of the loaded (or, if none is loaded yet, the selected) BLAS
  bool loaded = false;
  bool openblas = false;
};

BlasInfo DetectBlas();
// Logs a warning (once) when the BLAS is not OpenBLAS. Returns true when it is.
bool WarnIfSlowBlas();

// OpenBLAS's own thread count (openblas_set_num_threads, looked up in the loaded libraries):
// returns the count before, or 0 when no loaded BLAS has it (nothing changed). OpenBLAS's
// threads spin after each call and take the cores from worker threads of our own.
int SetBlasThreads(int threads);

// Sets OpenBLAS to `threads` for its lifetime, then back (the trainers of the tracking policy
// run their physics on worker threads and their small networks on one: policy_train_bench).
class ScopedBlasThreads {
 public:
  explicit ScopedBlasThreads(int threads) : before_(SetBlasThreads(threads)) {}
  ~ScopedBlasThreads() {
    if (before_ > 0) SetBlasThreads(before_);
  }
  ScopedBlasThreads(const ScopedBlasThreads&) = delete;
  ScopedBlasThreads& operator=(const ScopedBlasThreads&) = delete;

 private:
  int before_;
};

}  // namespace dart
