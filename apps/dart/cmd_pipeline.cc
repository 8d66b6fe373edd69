// dart pipeline pause|resume|stop [--run NAME]: a PipelineCommand to the running orchestrator
// (dart/pipeline/command), then its PipelineState once it shows the command took effect.
#include <fmt/format.h>

#include <thread>

#include "bus_options.h"
#include "cli_checks.h"
#include "commands.h"
#include "dart/core/error.h"
#include "dart/dds/participant.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/service.h"
#include "dart/dds/topics.h"
#include "dart/orchestrator/pipeline_watch.h"
#include "pipelinePubSubTypes.h"

namespace dart::cli {
namespace {

struct PipelineArgs {
  std::string run;
  int domain = -1;
  std::string profile = "loopback";
  double timeout_s = 15;
};

using Kind = dart::msg::PipelineCommandKind;
using Phase = dart::msg::PipelinePhase;

void Send(const PipelineArgs& a, Kind kind) {
  const int domain = a.domain >= 0 ? a.domain : dds::DomainIdFromEnv(0);
  auto participant = dds::Participant::Create(
      {.domain_id = domain, .profile = a.profile, .name = "dart pipeline"});
  orchestrator::PipelineWatcher watcher(participant, a.run);
  dds::Publisher<dart::msg::PipelineCommandPubSubType> writer(
      participant, dds::topics::kPipelineCommand, dds::TopicClass::kControl);
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(a.timeout_s * 1000));
  if (!writer.WaitForReaders(1, timeout)) {
    Fail("no orchestrator on domain {} ({} profile) within {:.0f} s", domain, a.profile,
         a.timeout_s);
  }
  dart::msg::PipelineCommand c;
  c.command_id(static_cast<uint64_t>(dds::NowNs()));
  c.command(kind);
  c.run_name(a.run);
  c.issuer("dart pipeline");
  c.issued_ns(dds::NowNs());
  writer.Write(c);
  writer.WaitForAcknowledgments(timeout);
  auto took_effect = [&](const dart::msg::PipelineState& s) {
    switch (kind) {
      case Kind::PIPELINE_PAUSE:
        return s.phase() == Phase::PHASE_PAUSED;
      case Kind::PIPELINE_RESUME:
        return s.phase() != Phase::PHASE_PAUSED;
      case Kind::PIPELINE_STOP:
        return s.phase() == Phase::PHASE_IDLE || orchestrator::Finished(s.phase());
      default:
        return true;
    }
  };
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < timeout) {
    const orchestrator::PipelineView view = watcher.View();
    if (view.state && view.state->last_command_id() == c.command_id() && took_effect(*view.state)) {
      fmt::print("{}\n", orchestrator::ProgressLine(view, 0));
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  Fail("the orchestrator did not confirm the command within {:.0f} s", a.timeout_s);
}

}  // namespace

void AddPipelineCommands(CLI::App& app) {
  auto* group = app.add_subcommand("pipeline", "Control a running loop: pause, resume, stop");
  group->require_subcommand(1);
  auto args = std::make_shared<PipelineArgs>();
  const std::vector<std::pair<std::string, Kind>> commands = {{"pause", Kind::PIPELINE_PAUSE},
                                                              {"resume", Kind::PIPELINE_RESUME},
                                                              {"stop", Kind::PIPELINE_STOP}};
  for (const auto& [name, kind] : commands) {
    auto* cmd = group->add_subcommand(
        name, name == "pause"    ? "Assign nothing new; jobs in flight finish"
              : name == "resume" ? "Go on after a pause"
                                 : "End the run now (dart run --resume continues it)");
    cmd->add_option("--run", args->run, "The run's name (default: any)");
    cmd->add_option("--domain", args->domain, "DDS domain id (default: $DART_DOMAIN or 0)")
        ->check(Between(0, dds::kMaxDomainId));
    cmd->add_option("--profile", args->profile, "DDS profile (the run's; default loopback)")
        ->capture_default_str();
    AddDiscoveryServerOption(cmd);
    cmd->add_option("--timeout", args->timeout_s, "Seconds to wait for the orchestrator")
        ->capture_default_str()
        ->check(Between(0.1, 3600, "s"));
    const Kind k = kind;
    cmd->callback([args, k] { Send(*args, k); });
  }
}

}  // namespace dart::cli
