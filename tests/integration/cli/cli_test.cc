// One exit-code rule for every command (docs/architecture.md): 0 for success, --help and
// --version; 1 for user and usage errors (bad flags and values, missing or bad files); 2 for
// internal errors. Checked on the real binary, and on the rule itself with a command that fails
// the way a bug would. Numeric flags reject NaN, infinities and values outside their range.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "dart/core/error.h"
#include "dart/test_support/domain_id.h"
#include "dart/test_support/run_dart.h"
#include "dart/test_support/shared_data.h"
#include "dart/test_support/temp_dir.h"

namespace {

namespace fs = std::filesystem;

using Result = dart::test_support::DartResult;

const fs::path& Dir() {
  static const fs::path dir = dart::test_support::MakeTempDir("cli_test");
  return dir;
}

// `dart ARGS` with `env` prepended (e.g. "DART_DOMAIN=x"), in Dir().
Result Dart(const std::string& args, const std::string& env = "") {
  return dart::test_support::RunDart(DART_BIN, args, Dir(), env);
}

void ExpectExit(const std::string& args, int code, const std::vector<std::string>& fragments,
                const std::string& env = "") {
  const Result r = Dart(args, env);
  EXPECT_EQ(r.code, code) << "dart " << args << "\nstdout: " << r.out << "\nstderr: " << r.err;
  for (const auto& f : fragments) {
    EXPECT_NE((r.out + r.err).find(f), std::string::npos)
        << "dart " << args << ": output lacks '" << f << "':\n"
        << r.out << r.err;
  }
}

TEST(CliExitCodes, HelpAndVersionExitZero) {
  ExpectExit("--help", 0, {"Subcommands:", "eval"});
  ExpectExit("--version", 0, {"dart"});
  ExpectExit("eval --help", 0, {"--box-mass"});
  ExpectExit("tasks list", 0, {"pick_place"});
}

TEST(CliExitCodes, UsageErrorsExitOne) {
  ExpectExit("", 1, {"A subcommand is required"});
  ExpectExit("no-such-command", 1, {"no-such-command"});
  ExpectExit("eval", 1, {"clip is required"});
  ExpectExit("tasks show push --bogus-flag", 1, {"--bogus-flag"});
  ExpectExit("--log-level shouting tasks list", 1, {"shouting"});
}

TEST(CliExitCodes, MissingAndBadFilesExitOne) {
  // Once CLI11's own code (105): a missing file is a user error like any other.
  ExpectExit("inspect /nonexistent/clip.npz", 1, {"/nonexistent/clip.npz"});
  ExpectExit("import /nonexistent/walk.csv -o out.npz", 1, {"/nonexistent/walk.csv"});
  ExpectExit("eval /nonexistent/clip.npz", 1, {"dart: error:", "/nonexistent/clip.npz"});
  std::ofstream(Dir() / "junk.npz") << "not a zip";
  ExpectExit("inspect junk.npz", 1, {"dart: error:", "junk.npz", "not a valid .npz"});
  std::ofstream(Dir() / "bad.yaml") << "a: [1, 2\n";
  ExpectExit("config check bad.yaml", 1, {"dart: error:", "bad.yaml", "YAML syntax error"});
}

// Every floating-point flag refuses NaN and infinities; flags with a range refuse values
// outside it. Once `--box-mass nan` and `-3` were ignored (2 kg used, exit 0) and
// `--box-size nan ...` reached MuJoCo with a message about the robot XML.
// dart eval --picture: the top view is written beside the report; anything but .png is an error
// before any work.
TEST(CliEval, PictureIsWrittenAndItsFormatChecked) {
  const std::string demo = dart::test_support::DemoNpz().string();
  fs::remove(Dir() / "top.png");
  ExpectExit("eval " + demo + " --task pick_place --max-frames 20 --no-progress --picture top.png",
             0, {"picture written to top.png"});
  EXPECT_GT(fs::file_size(Dir() / "top.png"), 5000U);
  ExpectExit("eval " + demo + " --task pick_place --picture top.jpg", 1,
             {"--picture top.jpg", ".png"});
}

TEST(CliFlags, NumbersAreCheckedBeforeAnyWork) {
  const std::string demo = dart::test_support::DemoNpz().string();
  for (const std::string flags :
       {"--box-mass nan", "--box-mass -3", "--box-mass 0", "--box-mass inf", "--box-mass 1e9",
        "--box-friction nan", "--box-friction -0.5", "--box-size nan 0.3 0.3",
        "--box-size 0.3 0.3 -1", "--start-frame -4"}) {
    ExpectExit("eval " + demo + " --task pick_place " + flags, 1, {flags.substr(0, 10)});
  }
  ExpectExit("eval " + demo + " --task pick_place --box-mass nan", 1, {"not a finite number"});
  ExpectExit("eval " + demo + " --task pick_place --box-mass -3", 1,
             {"outside the accepted range [0.01, 100] kg"});
  ExpectExit("import " + demo + " -o out.npz --fps-in 1e-7", 1, {"--fps-in", "[1, 1000] fps"});
  ExpectExit("import " + demo + " -o out.npz --fps-in 1e300", 1, {"--fps-in"});
  ExpectExit("import " + demo + " -o out.npz --fps nan", 1, {"--fps"});
  ExpectExit("import " + demo + " -o out.npz --start -1", 1, {"--start"});
  ExpectExit("feasibility " + demo + " --mu nan", 1, {"--mu"});
  ExpectExit("render " + demo + " -o x.png --width 0", 1, {"--width"});
  ExpectExit("monitor --once --window nan", 1, {"--window"});
  ExpectExit("monitor --watch --once", 1, {"--watch"});
  ExpectExit("serve echo --domain 300 --duration 0.1", 1, {"--domain"});
  ExpectExit("seeds panel --task kick --angles=0,nan", 1, {"--angles"});
  ExpectExit("seeds make --task kick --goal 1.0,nan -o sm", 1, {"--goal", "not a finite number"});
  ExpectExit("seeds make --task kick --goal 99,0 -o sm", 1,
             {"--goal", "outside task kick's range"});
  EXPECT_FALSE(fs::exists(Dir() / "out.npz"));
}

TEST(CliFlags, DomainFromTheEnvironmentIsCheckedBeforeAnyWork) {
  const std::string run = "run --set run.dir=runs_domain --set run.name=never";
  ExpectExit(run, 1, {"DART_DOMAIN='abc'"}, "DART_DOMAIN=abc");
  ExpectExit(run, 1, {"DART_DOMAIN='300'", "0..232"}, "DART_DOMAIN=300");
  ExpectExit(run, 1, {"DART_DOMAIN='7x'"}, "DART_DOMAIN=7x");
  EXPECT_FALSE(fs::exists(Dir() / "runs_domain"));  // refused before the run folder existed
  ExpectExit("monitor --once --window 0.1", 1, {"DART_DOMAIN='abc'"}, "DART_DOMAIN=abc");
}

// `dart monitor --watch`: the live view, redrawn (the terminal cleared) every second until
// --duration, on this test's own domain where nothing runs.
TEST(CliMonitor, WatchRedrawsTheLiveViewUntilTheDuration) {
  const std::string env = "DART_DOMAIN=" + std::to_string(dart::dds::testing::TestDomain());
  for (const char* view : {"", " --pipeline"}) {
    const Result r = Dart(std::string("monitor --watch --duration 2.5") + view, env);
    EXPECT_EQ(r.code, 0) << view << r.err;
    size_t redraws = 0;
    for (size_t at = r.out.find("\033[2J"); at != std::string::npos;
         at = r.out.find("\033[2J", at + 1)) {
      ++redraws;
    }
    EXPECT_GE(redraws, 2u) << view << r.out;
  }
}

// The rule itself, in-process: a command that throws what a bug throws exits 2.
TEST(CliFlags, DiscoveryServerListsAreCheckedBeforeAnyWork) {
  // The flag on every command that joins the bus, the variable, and the server's own flags.
  for (const char* cmd : {"serve echo", "monitor --once", "run", "pipeline stop",
                          "launch " DART_SOURCE_DIR "/configs/hosts/local.yaml"}) {
    ExpectExit(std::string(cmd) + " --discovery-server '10.0.0.1:x'", 1,
               {"--discovery-server: server 0 '10.0.0.1:x': the port 'x' is not a number"});
  }
  ExpectExit("monitor --once --window 0.1", 1, {"$ROS_DISCOVERY_SERVER: server 1 'a b'"},
             "ROS_DISCOVERY_SERVER='127.0.0.1;a b'");
  ExpectExit("discovery -i 256", 1, {"--id"});
  ExpectExit("discovery --peers ';;'", 1, {"--peers: ';;' names no server"});
  ExpectExit("launch /nonexistent/hosts.yaml", 1, {"/nonexistent/hosts.yaml"});
  ExpectExit("launch " DART_SOURCE_DIR "/configs/hosts/three_hosts.yaml --host gpu-z --dry-run", 1,
             {"no host 'gpu-z'"});
}

TEST(CliLaunch, DryRunPrintsEveryHostsCommandLines) {
  const Result r = Dart("launch " DART_SOURCE_DIR
                        "/configs/hosts/three_hosts.yaml --dry-run --discovery-server "
                        "'10.9.9.9:11811;10.9.9.8'");
  ASSERT_EQ(r.code, 0) << r.err;
  // The server, archive, trainer, generator, four evaluators, the orchestrator.
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 9) << r.out;
  EXPECT_NE(r.out.find("gpu-b evaluator-3: ssh -tt dart@gpu-b "), std::string::npos) << r.out;
  // The flag wins over the file's servers, and two servers make the server peer the other.
  EXPECT_NE(r.out.find("--discovery-server '\\''10.9.9.9:11811;10.9.9.8:11811'\\''"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("--peers '10.9.9.9:11811;10.9.9.8:11811'"), std::string::npos) << r.out;
}

TEST(CliSecurity, InitListsIdentitiesAndFlagsComeInPairs) {
  const std::string pki = (Dir() / "pki").string();
  ExpectExit("security init " + pki + " archive evaluator-0", 0, {"archive, evaluator-0"});
  ExpectExit("security init " + pki + " host-c", 0, {"archive, evaluator-0, host-c"});
  ExpectExit("security list " + pki, 0, {"archive\nevaluator-0\nhost-c\n"});
  ExpectExit("security init " + pki + " 'bad name'", 1, {"identity 'bad name'"});
  ExpectExit("monitor --once --security " + pki, 1, {"--identity"});
  ExpectExit("monitor --once --identity archive", 1, {"--security"});
}

TEST(CliExitCodes, InternalErrorsExitTwo) {
  for (int kind = 0; kind < 3; ++kind) {
    CLI::App app{"test", "dart"};
    app.require_subcommand(1);
    double value = 0;
    auto* cmd = app.add_subcommand("go", "");
    cmd->add_option("--value", value);
    cmd->callback([kind] {
      if (kind == 0) throw std::out_of_range("vector::at");
      if (kind == 1) throw dart::Error("a user error");
      throw 42;  // not even an exception
    });
    dart::cli::RequireFiniteNumbers(app);
    const char* argv[] = {"dart", "go"};
    EXPECT_EQ(dart::cli::RunCommandLine(app, 2, argv), kind == 1 ? 1 : 2) << kind;
  }
  CLI::App app{"test", "dart"};
  double value = 0;
  app.add_option("--value", value);
  dart::cli::RequireFiniteNumbers(app);
  const char* nan_argv[] = {"dart", "--value", "nan"};
  EXPECT_EQ(dart::cli::RunCommandLine(app, 3, nan_argv), 1);
  const char* ok_argv[] = {"dart", "--value", "2.5"};
  EXPECT_EQ(dart::cli::RunCommandLine(app, 3, ok_argv), 0);
  EXPECT_EQ(value, 2.5);
}

}  // namespace
