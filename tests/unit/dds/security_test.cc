// DDS Security with the files `dart security init` makes (InitSecurity): two participants with
// identities of the folder exchange EvalResults on dart/eval/results (authenticated, encrypted);
// a participant without credentials on the same domain receives nothing from them and its
// EvalResult reaches no secure reader; nor does one whose certificate another CA signed.
// Real Fast DDS participants on loopback, the test's own domain.
#include "dart/dds/security.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <thread>

#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/dds/participant.h"
#include "dart/dds/topics.h"
#include "dart/test_support/temp_dir.h"
#include "dart/test_support/test_domain.h"
#include "evalPubSubTypes.h"

namespace dart::dds {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;
using std::chrono::milliseconds;

class Counter : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    dart::msg::EvalResult r;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&r, &info) == ReturnCode_t::RETCODE_OK) {
      // Only what the secure writers send: a participant also hears its own writer.
      if (info.valid_data && r.job_id() == "secure") ++count;
      if (info.valid_data && r.job_id() == "injected") ++injected;
    }
  }
  std::atomic<int> count{0};
  std::atomic<int> injected{0};
};

// A raw participant of the loopback profile with (or without) an identity, a writer and a reader
// on dart/eval/results.
struct Node {
  fdds::DomainParticipant* participant = nullptr;
  fdds::DataWriter* writer = nullptr;
  Counter counter;
  explicit Node(const std::optional<SecurityIdentity>& identity) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    const ProfileRef ref = ResolveProfile("loopback");
    EXPECT_EQ(factory->load_XML_profiles_file(ref.file.string()), ReturnCode_t::RETCODE_OK);
    fdds::DomainParticipantQos qos;
    EXPECT_EQ(factory->get_participant_qos_from_profile(ref.participant_profile, qos),
              ReturnCode_t::RETCODE_OK);
    if (identity) ApplySecurity(*identity, qos);
    participant = factory->create_participant(testing::TestDomain(), qos);
    if (participant == nullptr) return;
    fdds::TypeSupport type(new dart::msg::EvalResultPubSubType());
    type.register_type(participant);
    auto* topic = participant->create_topic(topics::kEvalResults, type.get_type_name(),
                                            fdds::TOPIC_QOS_DEFAULT);
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    writer =
        participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)->create_datawriter(topic, wq);
    fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)
        ->create_datareader(topic, rq, &counter);
  }
  ~Node() {
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
  void Write(const std::string& job) {
    dart::msg::EvalResult r;
    r.job_id(job);
    r.fitness(0.5);
    writer->write(&r);
  }
};

TEST(Security, OnlyParticipantsWithCredentialsExchangeData) {
  const auto dir = test_support::MakeTempDir("security");
  InitSecurity(dir / "pki", {"archive", "evaluator-0"});
  InitSecurity(dir / "other", {"intruder"});
  EXPECT_EQ(SecurityIdentities(dir / "pki"), (std::vector<std::string>{"archive", "evaluator-0"}));
  EXPECT_THROW(InitSecurity(dir / "pki", {"bad name"}), Error);
  EXPECT_THROW(
      ApplySecurity({dir / "pki", "nobody"}, *std::make_unique<fdds::DomainParticipantQos>()),
      Error);

  Node archive(SecurityIdentity{dir / "pki", "archive"});
  Node evaluator(SecurityIdentity{dir / "pki", "evaluator-0"});
  Node plain(std::nullopt);
  Node intruder(SecurityIdentity{dir / "other", "intruder"});
  ASSERT_NE(archive.participant, nullptr);
  ASSERT_NE(evaluator.participant, nullptr);
  ASSERT_NE(plain.participant, nullptr);

  // Authentication and key exchange take a moment; then the two secure ones talk.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (archive.counter.count == 0 && std::chrono::steady_clock::now() < end) {
    evaluator.Write("secure");
    std::this_thread::sleep_for(milliseconds(200));
  }
  EXPECT_GT(archive.counter.count.load(), 0);
  // The outsiders write for 3 s and read whatever the secure ones write meanwhile.
  const int before = archive.counter.count.load();
  for (int i = 0; i < 15; ++i) {
    plain.Write("injected");
    if (intruder.writer != nullptr) intruder.Write("injected");
    evaluator.Write("secure");
    std::this_thread::sleep_for(milliseconds(200));
  }
  const int secure_received = archive.counter.count.load() - before;
  std::printf(
      "secure reader: %d secure samples (15 written), %d injected; plain reader %d secure, "
      "intruder %d secure\n",
      secure_received, archive.counter.injected.load(), plain.counter.count.load(),
      intruder.counter.count.load());
  EXPECT_GE(secure_received, 10);
  // Nothing the outsiders wrote reached a secure reader.
  EXPECT_EQ(archive.counter.injected.load(), 0);
  EXPECT_EQ(evaluator.counter.injected.load(), 0);
  EXPECT_EQ(plain.counter.count.load(), 0);
  EXPECT_EQ(intruder.counter.count.load(), 0);
}

}  // namespace
}  // namespace dart::dds
