// The clocks both sides of every benchmark ratio are timed with, and the benchmarks' main.
#pragma once

#include <benchmark/benchmark.h>
#include <time.h>

#include <chrono>
#include <string>
#include <vector>

// Under `valgrind --tool=callgrind --instr-atstart=no` only what lies between these is
// instrumented (benchmarks/callgrind_ratio.sh); elsewhere they do nothing.
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define DART_CALLGRIND_START() CALLGRIND_START_INSTRUMENTATION
#define DART_CALLGRIND_STOP() CALLGRIND_STOP_INSTRUMENTATION
#else
#define DART_CALLGRIND_START() ((void)0)
#define DART_CALLGRIND_STOP() ((void)0)
#endif

namespace dart::bench {

// CPU time of the calling thread (s): what both sides of every ratio are timed with. Unlike
// the wall clock it does not count the time other processes hold the core.
inline double ThreadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

inline double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Runs the registered benchmarks with 5 repetitions and only their aggregates (mean, median,
// stddev, cv) shown, unless the command line says otherwise (later flags win).
inline int RunBenchmarks(int argc, char** argv) {
  std::string reps = "--benchmark_repetitions=5";
  std::string aggregates = "--benchmark_display_aggregates_only=true";
  std::vector<char*> args;
  args.reserve(static_cast<size_t>(argc) + 3);
  args.push_back(argv[0]);
  args.push_back(reps.data());
  args.push_back(aggregates.data());
  for (int i = 1; i < argc; ++i) {
    args.push_back(argv[i]);
  }
  int count = static_cast<int>(args.size());
  args.push_back(nullptr);
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) {
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace dart::bench
