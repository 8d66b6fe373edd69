#pragma once

namespace dart {
const char* Version();
// "dart 0.1.0 (git describe, build type, compiler)".
const char* BuildDescription();
}  // namespace dart
