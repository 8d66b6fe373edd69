// The security tests' outsider: a participant without credentials on the loop's domain that
// listens to the pipeline's jobs and statuses (counting what it hears) and writes forged
// EvalResults ("outsider", fitness 1) for the run's job ids.
#pragma once

#include <fmt/format.h>

#include <atomic>
#include <memory>
#include <string>

#include "dart/dds/participant.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/topics.h"
#include "evalPubSubTypes.h"
#include "statusPubSubTypes.h"

namespace dart::test_support {

class Outsider {
 public:
  Outsider(int domain, const std::string& profile)
      : participant_(dds::Participant::Create(
            {.domain_id = domain, .profile = profile, .name = "outsider"})),
        jobs_(participant_, dds::topics::kEvalJobs, dds::TopicClass::kWork,
              Count<dart::msg::EvalJobPubSubType>()),
        status_(participant_, dds::topics::kStatus, dds::TopicClass::kStatus,
                Count<dart::msg::ServiceStatusPubSubType>()),
        forged_(participant_, dds::topics::kEvalResults, dds::TopicClass::kWork) {}

  // Four forged results, for candidates 0..3 of generation 0, iteration `iteration`.
  void WriteForgedBatch(int iteration) {
    for (int c = 0; c < 4; ++c) {
      dart::msg::EvalResult r;
      r.job_id(fmt::format("ci/g0/i{}/e1/c{:04d}", iteration, c));
      r.worker_id("outsider");
      r.run_name("ci");
      r.task("kick");
      r.fitness(1.0);
      r.evaluated(true);
      forged_.Write(r);
    }
    ++batches_;
  }
  int heard() const { return heard_.load(); }
  // Writers its job reader matched, readers its forged-result writer matched.
  int jobs_matched() const { return jobs_.matched(); }
  int forged_matched() const { return forged_.matched(); }
  int batches() const { return batches_; }

 private:
  template <typename T>
  typename dds::Subscriber<T>::Callbacks Count() {
    typename dds::Subscriber<T>::Callbacks cb;
    cb.on_sample = [this](const auto&, const dds::fdds::SampleInfo&) { ++heard_; };
    return cb;
  }

  std::atomic<int> heard_{0};
  int batches_ = 0;
  std::shared_ptr<dds::Participant> participant_;
  dds::Subscriber<dart::msg::EvalJobPubSubType> jobs_;
  dds::Subscriber<dart::msg::ServiceStatusPubSubType> status_;
  dds::Publisher<dart::msg::EvalResultPubSubType> forged_;
};

}  // namespace dart::test_support
