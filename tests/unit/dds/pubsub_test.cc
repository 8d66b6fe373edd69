// Profiles, QoS and typed pub/sub over real Fast DDS participants (loopback, own domain).
#include "dart/dds/pubsub.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "dart/core/error.h"
#include "dart/dds/qos.h"
#include "dart/dds/topics.h"
#include "dart/test_support/test_domain.h"
#include "deployPubSubTypes.h"
#include "evalPubSubTypes.h"

namespace dart::dds {
namespace {

using std::chrono::milliseconds;
using testing::LoopbackParticipant;
using testing::TestDomain;

TEST(Profiles, ResolvesBuiltinNames) {
  EXPECT_EQ(ResolveProfile("loopback").participant_profile, "dart_loopback");
  EXPECT_EQ(ResolveProfile("default").participant_profile, "dart_default");
  EXPECT_EQ(ResolveProfile("discovery_server").participant_profile, "dart_discovery_client");
  EXPECT_EQ(ResolveProfile("discovery_server#dart_discovery_superclient").participant_profile,
            "dart_discovery_superclient");
}

TEST(Profiles, BadNamesAndFilesGiveClearErrors) {
  try {
    ResolveProfile("loopbak");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'loopback'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ResolveProfile("/nonexistent/profile.xml"), Error);
  EXPECT_THROW(ResolveProfile("loopback#nope"), Error);

  const auto bad =
      std::filesystem::temp_directory_path() / fmt::format("dart_bad_{}.xml", getpid());
  std::ofstream(bad) << "<dds><profiles><participant profile_name='x'>";
  try {
    ResolveProfile(bad.string());
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not valid XML"), std::string::npos) << e.what();
  }
  std::filesystem::remove(bad);
  EXPECT_THROW(Participant::Create({.domain_id = 300, .profile = "loopback"}), Error);
}

TEST(Profiles, DomainFromEnvironment) {
  ::setenv("DART_DOMAIN", "42", 1);
  EXPECT_EQ(DomainIdFromEnv(0), 42);
  ::setenv("DART_DOMAIN", "x", 1);
  EXPECT_THROW(DomainIdFromEnv(0), Error);
  ::unsetenv("DART_DOMAIN");
  EXPECT_EQ(DomainIdFromEnv(3), 3);
}

TEST(Qos, XmlProfilesAgreeWithCodeDefaults) {
  ASSERT_TRUE(LoadQosProfiles());
  auto participant = LoopbackParticipant("qos_test");
  for (TopicClass c : {TopicClass::kStatus, TopicClass::kControl, TopicClass::kGoals,
                       TopicClass::kWork, TopicClass::kModels, TopicClass::kRealtime}) {
    SCOPED_TRACE(ClassName(c));
    fdds::DataWriterQos xml_writer;
    ASSERT_EQ(
        participant->publisher()->get_datawriter_qos_from_profile(WriterProfileName(c), xml_writer),
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    const fdds::DataWriterQos code_writer = DefaultWriterQos(c);
    EXPECT_EQ(xml_writer.reliability().kind, code_writer.reliability().kind);
    EXPECT_EQ(xml_writer.durability().kind, code_writer.durability().kind);
    EXPECT_EQ(xml_writer.history().kind, code_writer.history().kind);
    if (code_writer.history().kind == fdds::KEEP_LAST_HISTORY_QOS) {
      EXPECT_EQ(xml_writer.history().depth, code_writer.history().depth);
    }
    EXPECT_EQ(xml_writer.liveliness().kind, code_writer.liveliness().kind);
    EXPECT_EQ(xml_writer.liveliness().lease_duration, code_writer.liveliness().lease_duration);
    EXPECT_EQ(xml_writer.publish_mode().kind, code_writer.publish_mode().kind);
    EXPECT_EQ(xml_writer.data_sharing().kind(), code_writer.data_sharing().kind());

    fdds::DataReaderQos xml_reader;
    ASSERT_EQ(participant->subscriber()->get_datareader_qos_from_profile(ReaderProfileName(c),
                                                                         xml_reader),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    const fdds::DataReaderQos code_reader = DefaultReaderQos(c);
    EXPECT_EQ(xml_reader.reliability().kind, code_reader.reliability().kind);
    EXPECT_EQ(xml_reader.durability().kind, code_reader.durability().kind);
    EXPECT_EQ(xml_reader.history().kind, code_reader.history().kind);
    EXPECT_EQ(xml_reader.data_sharing().kind(), code_reader.data_sharing().kind());
    EXPECT_EQ(xml_reader.liveliness().kind, code_reader.liveliness().kind);
    EXPECT_EQ(xml_reader.liveliness().lease_duration, code_reader.liveliness().lease_duration);
    EXPECT_EQ(xml_reader.resource_limits().max_instances,
              code_reader.resource_limits().max_instances);
    EXPECT_EQ(xml_writer.resource_limits().max_samples, code_writer.resource_limits().max_samples);
  }
  EXPECT_EQ(DefaultWriterQos(TopicClass::kStatus).liveliness().kind,
            fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
  EXPECT_EQ(DefaultWriterQos(TopicClass::kWork).history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(DefaultWriterQos(TopicClass::kModels).publish_mode().kind,
            fdds::ASYNCHRONOUS_PUBLISH_MODE);
}

// A bounded type (DeployTransition: bounded strings, 372 bytes) can be written on every class:
// on the keep-all work class with data sharing left to Fast DDS (AUTO) its first write failed
// with OUT_OF_RESOURCES.
TEST(Qos, EveryClassTakesABoundedType) {
  auto participant = LoopbackParticipant("bounded_test");
  for (TopicClass c : {TopicClass::kStatus, TopicClass::kControl, TopicClass::kGoals,
                       TopicClass::kWork, TopicClass::kModels, TopicClass::kRealtime}) {
    SCOPED_TRACE(ClassName(c));
    Publisher<dart::msg::DeployTransitionPubSubType> pub(participant,
                                                         "dart/test/bounded_" + ClassName(c), c);
    dart::msg::DeployTransition t;
    t.seq(1);
    t.from_state("hold");
    t.to_state("stream");
    t.reason("operator started");
    EXPECT_NO_THROW(pub.Write(t));
    EXPECT_NO_THROW(pub.Write(t));
  }
}

TEST(PubSub, CallbackSubscriberAndTopicReuse) {
  auto participant = LoopbackParticipant("self");
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::string> ids;
  Subscriber<dart::msg::EvalResultPubSubType>::Callbacks callbacks;
  callbacks.on_sample = [&](const dart::msg::EvalResult& r, const fdds::SampleInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    ids.emplace_back(r.job_id().c_str());
    cv.notify_all();
  };
  // Same participant, same topic twice: the topic is created once and shared.
  Subscriber<dart::msg::EvalResultPubSubType> sub(participant, topics::kEvalResults,
                                                  TopicClass::kWork, callbacks);
  Publisher<dart::msg::EvalResultPubSubType> pub(participant, topics::kEvalResults,
                                                 TopicClass::kWork);
  ASSERT_TRUE(pub.WaitForReaders(1, milliseconds(5000)));
  // 20 distinct keys: more than Fast DDS's default limit of 10 instances.
  for (int i = 0; i < 20; ++i) {
    dart::msg::EvalResult r;
    r.job_id(fmt::format("job-{}", i));
    r.fitness(0.5);
    pub.Write(r);
  }
  std::unique_lock<std::mutex> lock(mutex);
  ASSERT_TRUE(cv.wait_for(lock, milliseconds(5000), [&] { return ids.size() == 20; }));
  EXPECT_EQ(ids.front(), "job-0");
  EXPECT_EQ(ids.back(), "job-19");
  // A topic name bound to one type cannot be reused with another.
  EXPECT_THROW(
      Publisher<dart::msg::EvalJobPubSubType>(participant, topics::kEvalResults, TopicClass::kWork),
      Error);
}

}  // namespace
}  // namespace dart::dds
