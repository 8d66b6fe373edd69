// Typed DDS endpoints over a generated PubSubType: Publisher<T>::Write and Subscriber<T> with
// callbacks (run on a Fast DDS listener thread) or Take. Entities are created in the
// constructor, which throws dart::Error on failure, and deleted in the destructor.
//   auto participant = Participant::Create({.domain_id = 7, .profile = "loopback"});
//   Publisher<dart::msg::EvalJobPubSubType> jobs(participant, topics::kEvalJobs,
//   TopicClass::kWork); jobs.Write(job);
#pragma once

#include <chrono>
#include <condition_variable>
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>

#include "dart/core/error.h"
#include "dart/dds/participant.h"
#include "dart/dds/qos.h"

namespace dart::dds {

namespace detail {
using eprosima::fastrtps::types::ReturnCode_t;

// Waits until `count()` reaches `n` or the timeout passes.
template <typename Count>
bool WaitForCount(std::mutex& mutex, std::condition_variable& cv, Count count, int n,
                  std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex);
  return cv.wait_for(lock, timeout, [&] { return count() >= n; });
}

inline eprosima::fastrtps::Duration_t ToDuration(std::chrono::milliseconds ms) {
  return {static_cast<int32_t>(ms.count() / 1000),
          static_cast<uint32_t>((ms.count() % 1000) * 1000000)};
}
}  // namespace detail

template <typename PubSubT>
class Publisher {
 public:
  using Type = typename PubSubT::type;

  Publisher(std::shared_ptr<Participant> participant, const std::string& topic_name,
            const fdds::DataWriterQos& qos)
      : participant_(std::move(participant)), listener_(this) {
    fdds::TypeSupport type(new PubSubT());
    topic_ = participant_->GetTopic(topic_name, type);
    writer_ = participant_->publisher()->create_datawriter(topic_, qos, &listener_,
                                                           fdds::StatusMask::all());
    if (writer_ == nullptr) {
      Fail("DDS: could not create a writer on '{}' ({})", topic_name, type.get_type_name());
    }
  }
  Publisher(std::shared_ptr<Participant> participant, const std::string& topic_name,
            TopicClass topic_class)
      : Publisher(participant, topic_name, WriterQos(*participant, topic_class)) {}

  ~Publisher() {
    writer_->set_listener(nullptr);
    participant_->publisher()->delete_datawriter(writer_);
  }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // Throws dart::Error when the sample cannot be written (e.g. too large for its bounds).
  void Write(const Type& sample) {
    if (!writer_->write(const_cast<Type*>(&sample))) {
      Fail("DDS: write on '{}' failed", topic_->get_name());
    }
  }
  // Marks the instance of a keyed sample as disposed (readers see NOT_ALIVE_DISPOSED).
  void Dispose(const Type& sample) {
    writer_->dispose(const_cast<Type*>(&sample), fdds::HANDLE_NIL);
  }
  // Waits until n readers have matched.
  bool WaitForReaders(int n, std::chrono::milliseconds timeout) {
    return detail::WaitForCount(
        mutex_, cv_, [this] { return matched_; }, n, timeout);
  }
  // Waits until every matched reliable reader acknowledged everything written.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) {
    return writer_->wait_for_acknowledgments(detail::ToDuration(timeout)) ==
           detail::ReturnCode_t::RETCODE_OK;
  }
  int matched() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
  }
  // Whether a reader of the participant with this GUID prefix is matched now, i.e. whether what
  // is written next reaches it (a reliable writer sends a sample only to the readers matched
  // when it is written). Fast DDS 2.9's DataWriter::get_matched_subscriptions is unsupported, so
  // the writer's listener keeps the set.
  bool MatchedReaderIn(const eprosima::fastrtps::rtps::GuidPrefix_t& participant) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& guid : readers_) {
      if (guid.guidPrefix == participant) return true;
    }
    return false;
  }
  fdds::DataWriter* writer() const { return writer_; }
  fdds::Topic* topic() const { return topic_; }

 private:
  class Listener : public fdds::DataWriterListener {
   public:
    explicit Listener(Publisher* owner) : owner_(owner) {}
    void on_publication_matched(fdds::DataWriter*,
                                const fdds::PublicationMatchedStatus& status) override {
      {
        std::lock_guard<std::mutex> lock(owner_->mutex_);
        owner_->matched_ = status.current_count;
        const auto reader = eprosima::fastrtps::rtps::iHandle2GUID(status.last_subscription_handle);
        if (status.current_count_change > 0) owner_->readers_.insert(reader);
        if (status.current_count_change < 0) owner_->readers_.erase(reader);
      }
      owner_->cv_.notify_all();
    }

   private:
    Publisher* owner_;
  };

  std::shared_ptr<Participant> participant_;
  Listener listener_;
  fdds::Topic* topic_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  int matched_ = 0;
  std::set<eprosima::fastrtps::rtps::GUID_t> readers_;  // matched now
};

template <typename PubSubT>
class Subscriber {
 public:
  using Type = typename PubSubT::type;
  // All optional. on_sample gets every valid sample (taken from the reader, so Take then
  // returns nothing); on_instance gets samples without data (an instance disposed or left
  // without writers); the others report matching and writer liveliness.
  struct Callbacks {
    std::function<void(const Type&, const fdds::SampleInfo&)> on_sample;
    std::function<void(const fdds::SampleInfo&)> on_instance;
    std::function<void(const fdds::LivelinessChangedStatus&)> on_liveliness;
    std::function<void(const fdds::SubscriptionMatchedStatus&)> on_matched;
  };

  Subscriber(std::shared_ptr<Participant> participant, const std::string& topic_name,
             const fdds::DataReaderQos& qos, Callbacks callbacks = {})
      : participant_(std::move(participant)), callbacks_(std::move(callbacks)), listener_(this) {
    fdds::TypeSupport type(new PubSubT());
    topic_ = participant_->GetTopic(topic_name, type);
    reader_ = participant_->subscriber()->create_datareader(topic_, qos, &listener_,
                                                            fdds::StatusMask::all());
    if (reader_ == nullptr) {
      Fail("DDS: could not create a reader on '{}' ({})", topic_name, type.get_type_name());
    }
  }
  Subscriber(std::shared_ptr<Participant> participant, const std::string& topic_name,
             TopicClass topic_class, Callbacks callbacks = {})
      : Subscriber(participant, topic_name, ReaderQos(*participant, topic_class),
                   std::move(callbacks)) {}

  ~Subscriber() {
    reader_->set_listener(nullptr);
    participant_->subscriber()->delete_datareader(reader_);
  }
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  // The next valid sample, if any (only useful without on_sample).
  std::optional<Type> Take(fdds::SampleInfo* info_out = nullptr) {
    Type sample;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == detail::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        if (info_out != nullptr) *info_out = info;
        return sample;
      }
    }
    return std::nullopt;
  }
  // Waits until a sample is available to Take (only without on_sample).
  bool WaitForData(std::chrono::milliseconds timeout) {
    return reader_->wait_for_unread_message(detail::ToDuration(timeout));
  }
  bool WaitForWriters(int n, std::chrono::milliseconds timeout) {
    return detail::WaitForCount(
        mutex_, cv_, [this] { return matched_; }, n, timeout);
  }
  int matched() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
  }
  fdds::DataReader* reader() const { return reader_; }

 private:
  class Listener : public fdds::DataReaderListener {
   public:
    explicit Listener(Subscriber* owner) : owner_(owner) {}
    void on_data_available(fdds::DataReader* reader) override {
      const Callbacks& cb = owner_->callbacks_;
      if (!cb.on_sample && !cb.on_instance) return;
      Type sample;
      fdds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) == detail::ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) {
          if (cb.on_sample) cb.on_sample(sample, info);
        } else if (cb.on_instance) {
          cb.on_instance(info);
        }
      }
    }
    void on_subscription_matched(fdds::DataReader*,
                                 const fdds::SubscriptionMatchedStatus& status) override {
      {
        std::lock_guard<std::mutex> lock(owner_->mutex_);
        owner_->matched_ = status.current_count;
      }
      owner_->cv_.notify_all();
      if (owner_->callbacks_.on_matched) owner_->callbacks_.on_matched(status);
    }
    void on_liveliness_changed(fdds::DataReader*,
                               const fdds::LivelinessChangedStatus& status) override {
      if (owner_->callbacks_.on_liveliness) owner_->callbacks_.on_liveliness(status);
    }

   private:
    Subscriber* owner_;
  };

  std::shared_ptr<Participant> participant_;
  Callbacks callbacks_;
  Listener listener_;
  fdds::Topic* topic_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  int matched_ = 0;
};

}  // namespace dart::dds
