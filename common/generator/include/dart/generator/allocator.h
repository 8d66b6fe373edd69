// glibc malloc settings for libtorch on a CPU (issue 16, docs/generator.md "Speed"). By default
// glibc serves every block above a (dynamic) threshold with fresh mmap'd pages and returns the
// top of the heap to the kernel as soon as 128 KiB are free, so each training step maps, faults in
// and unmaps its large temporaries again: on the 2-core machine a third of the training time was
// spent in the kernel. These settings keep freed memory in the process instead:
// M_MMAP_THRESHOLD 1 GiB (glibc may refuse a value this high; the others still apply),
// M_TRIM_THRESHOLD 1 GiB and M_TOP_PAD 256 MiB, the values MALLOC_MMAP_THRESHOLD_,
// MALLOC_TRIM_THRESHOLD_ and MALLOC_TOP_PAD_ were measured with.
#pragma once

#include <string>

namespace dart::generator {

// Applies the settings once per process, each one unless the user set its environment variable
// (which then wins). Returns what was applied, e.g. "trim_threshold=1073741824 top_pad=...", or
// "" when nothing was (not glibc, or every variable set). Call it before the first tensor.
std::string TuneMallocForTensors();

}  // namespace dart::generator
