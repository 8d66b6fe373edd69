#include "dart/orchestrator/pipeline_watch.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "dart/dds/topics.h"

namespace dart::orchestrator {
namespace {

std::string Duration(double s) {
  if (s < 0) return "?";
  const auto total = static_cast<int64_t>(s + 0.5);
  if (total < 60) return fmt::format("{}s", total);
  if (total < 3600) return fmt::format("{}m{:02d}s", total / 60, total % 60);
  return fmt::format("{}h{:02d}m", total / 3600, (total % 3600) / 60);
}

}  // namespace

std::string PhaseName(dart::msg::PipelinePhase phase) {
  using P = dart::msg::PipelinePhase;
  switch (phase) {
    case P::PHASE_IDLE:
      return "idle";
    case P::PHASE_SEEDING:
      return "seeding";
    case P::PHASE_SAMPLING_GOALS:
      return "sampling goals";
    case P::PHASE_GENERATING:
      return "generating";
    case P::PHASE_EVALUATING:
      return "evaluating";
    case P::PHASE_TRAINING_GENERATOR:
      return "training the generator";
    case P::PHASE_TRAINING_TRACKER:
      return "tracker step";
    case P::PHASE_PAUSED:
      return "paused";
    case P::PHASE_DONE:
      return "done";
    case P::PHASE_FAILED:
      return "failed";
  }
  return "unknown";
}

bool Finished(dart::msg::PipelinePhase phase) {
  return phase == dart::msg::PipelinePhase::PHASE_DONE ||
         phase == dart::msg::PipelinePhase::PHASE_FAILED;
}

std::string ProgressLine(const PipelineView& view, double elapsed_s) {
  if (!view.state) return fmt::format("waiting for the orchestrator ({})", Duration(elapsed_s));
  const dart::msg::PipelineState& s = *view.state;
  std::string line = fmt::format(
      "g {}/{} i {}/{} | {} | cand {} | jobs {} queued {} running {} "
      "done {} failed",
      s.generation() + 1, s.generations(), s.iteration() + 1, s.iterations(), PhaseName(s.phase()),
      s.candidates(), s.queued(), s.in_flight(), s.retired(), s.failed());
  std::string workers;
  for (const auto& w : s.workers()) {
    if (!w.alive()) continue;
    workers += fmt::format("{}{}/{}", workers.empty() ? "" : " ", w.in_flight(), w.capacity());
  }
  if (!workers.empty()) line += " | workers " + workers;
  if (view.stats) {
    line += fmt::format(" | elites {} | coverage {:.2f}%", view.stats->elites(),
                        100 * view.stats->coverage());
  }
  line += fmt::format(" | {} eta {}", Duration(elapsed_s), Duration(s.eta_s()));
  return line;
}

std::string ProgressText(const PipelineView& view, double elapsed_s) {
  std::string text = ProgressLine(view, elapsed_s) + "\n";
  if (!view.state) return text;
  if (!view.state->message().empty()) text += "  " + view.state->message() + "\n";
  for (const auto& w : view.state->workers()) {
    text += fmt::format("  {:<40} {:>5} {:>3}/{:<3} jobs, {} results, oldest job {:.1f} s\n",
                        w.worker_id().to_string(), w.alive() ? "alive" : "lost", w.in_flight(),
                        w.capacity(), w.results(), w.oldest_job_s());
  }
  return text;
}

PipelineWatcher::PipelineWatcher(std::shared_ptr<dds::Participant> participant, std::string run)
    : run_(std::move(run)) {
  dds::Subscriber<dart::msg::PipelineStatePubSubType>::Callbacks scb;
  scb.on_sample = [this](const dart::msg::PipelineState& s, const dds::fdds::SampleInfo&) {
    if (!run_.empty() && s.run_name() != run_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    view_.state = s;
  };
  state_ = std::make_unique<dds::Subscriber<dart::msg::PipelineStatePubSubType>>(
      participant, dds::topics::kPipelineState, dds::TopicClass::kControl, scb);
  dds::Subscriber<dart::msg::ArchiveStatsPubSubType>::Callbacks acb;
  acb.on_sample = [this](const dart::msg::ArchiveStats& s, const dds::fdds::SampleInfo&) {
    if (!run_.empty() && s.run_name() != run_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (view_.state && s.task() != view_.state->task()) return;
    view_.stats = s;
  };
  stats_ = std::make_unique<dds::Subscriber<dart::msg::ArchiveStatsPubSubType>>(
      participant, dds::topics::kArchiveStats, dds::TopicClass::kControl, acb);
}

PipelineView PipelineWatcher::View() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return view_;
}

}  // namespace dart::orchestrator
