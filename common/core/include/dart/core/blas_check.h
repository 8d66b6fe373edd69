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

}  // namespace dart
