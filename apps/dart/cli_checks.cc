#include "cli_checks.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <optional>

#include "dart/core/error.h"

namespace dart::cli {
namespace {

// The number CLI11 would read from `text`, or nullopt when it is not one.
std::optional<double> ParseNumber(const std::string& text) {
  if (text.empty()) {
    return std::nullopt;
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) {
    return std::nullopt;
  }
  return v;
}

void AddFiniteCheck(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    // CLI11 names a floating-point option "FLOAT", followed by its validators' descriptions.
    if (!option->get_type_name().starts_with("FLOAT")) {
      continue;
    }
    option->check(CLI::Validator(
        [](std::string& text) -> std::string {
          const std::optional<double> v = ParseNumber(text);
          if (v && !std::isfinite(*v)) {
            return fmt::format("{} is not a finite number", text);
          }
          return {};
        },
        "", "FINITE"));
  }
  for (CLI::App* sub : app.get_subcommands(std::function<bool(CLI::App*)>{})) {
    AddFiniteCheck(*sub);
  }
}

}  // namespace

CLI::Validator Between(double lo, double hi, const std::string& unit) {
  const std::string range = fmt::format("[{}, {}]{}", lo, hi, unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const std::optional<double> v = ParseNumber(text);
        if (!v) {
          return fmt::format("'{}' is not a number", text);
        }
        if (!std::isfinite(*v)) {
          return fmt::format("{} is not a finite number", text);
        }
        if (*v < lo || *v > hi) {
          return fmt::format("{} is outside the accepted range {}", text, range);
        }
        return {};
      },
      "in " + range, "BETWEEN");
}

void RequireFiniteNumbers(CLI::App& app) { AddFiniteCheck(app); }

int RunCommandLine(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // A word that names no command: say so (CLI11 would only say that one is required).
    if (app.get_subcommands().empty() && !app.remaining().empty() &&
        dynamic_cast<const CLI::RequiredError*>(&e) != nullptr) {
      std::fprintf(stderr, "dart: error: '%s' is not a dart command (dart --help lists them)\n",
                   app.remaining().front().c_str());
      return kExitUserError;
    }
    // CLI11 prints help and version on stdout (code 0) and usage errors on stderr.
    return app.exit(e) == 0 ? kExitOk : kExitUserError;
  } catch (const dart::Error& e) {
    std::fprintf(stderr, "dart: error: %s\n", e.what());
    return kExitUserError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dart: internal error: %s\n", e.what());
    return kExitInternalError;
  } catch (...) {
    std::fprintf(stderr, "dart: internal error: unknown exception\n");
    return kExitInternalError;
  }
  return kExitOk;
}

}  // namespace dart::cli
