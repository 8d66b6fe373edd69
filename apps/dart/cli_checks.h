// What every `dart` command shares in how it treats its command line: numeric flags are checked
// (no NaN or infinity anywhere, a range where the flag is declared), and one rule maps every
// outcome to an exit code (docs/architecture.md):
//   0  success, --help, --version
//   1  user and usage errors: a bad flag or value, a missing or bad file (dart::Error, CLI11)
//   2  internal errors: anything else (a bug; the message says "internal error")
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace dart::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitUserError = 1;
inline constexpr int kExitInternalError = 2;

// A validator for a number in [lo, hi]; `unit` (e.g. "kg") is printed after the range.
CLI::Validator Between(double lo, double hi, const std::string& unit = "");

// Adds a finiteness check to every floating-point option of `app` and of its subcommands, so
// that "nan" or "inf" is a usage error wherever a number is read. Call after every option is
// declared.
void RequireFiniteNumbers(CLI::App& app);

// Parses argv and runs the chosen command; prints errors as "dart: error: ..." (or CLI11's
// usage message) on stderr and returns the exit code of the rule above.
int RunCommandLine(CLI::App& app, int argc, const char* const* argv);

}  // namespace dart::cli
