// Records every status sample and liveliness change seen on dart/status (tests of services).
#pragma once

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "dart/dds/pubsub.h"
#include "dart/dds/service.h"
#include "dart/dds/topics.h"
#include "statusPubSubTypes.h"

namespace dart::dds::testing {

using std::chrono::milliseconds;

class StatusWatcher {
 public:
  explicit StatusWatcher(std::shared_ptr<Participant> participant) {
    Subscriber<dart::msg::ServiceStatusPubSubType>::Callbacks cb;
    cb.on_sample = [this](const dart::msg::ServiceStatus& s, const fdds::SampleInfo&) {
      std::lock_guard<std::mutex> lock(mutex_);
      states_[s.service_id().c_str()].push_back(s.state());
      last_[s.service_id().c_str()] = s;
      cv_.notify_all();
    };
    cb.on_liveliness = [this](const fdds::LivelinessChangedStatus& status) {
      std::lock_guard<std::mutex> lock(mutex_);
      alive_ = status.alive_count;
      not_alive_ = status.not_alive_count;
      cv_.notify_all();
    };
    reader_ = std::make_unique<Subscriber<dart::msg::ServiceStatusPubSubType>>(
        participant, topics::kStatus, TopicClass::kStatus, cb);
  }
  bool WaitForState(const std::string& id, ServiceState state, milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout,
                        [&] { return last_.count(id) > 0 && last_.at(id).state() == state; });
  }
  bool WaitForHeartbeats(const std::string& id, uint64_t n, milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout,
                        [&] { return last_.count(id) > 0 && last_.at(id).heartbeat() >= n; });
  }
  bool WaitForLiveliness(int alive, int not_alive, milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return alive_ == alive && not_alive_ == not_alive; });
  }
  std::vector<ServiceState> States(const std::string& id) {
    std::lock_guard<std::mutex> lock(mutex_);
    return states_[id];
  }
  dart::msg::ServiceStatus Last(const std::string& id) {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_.at(id);
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, std::vector<ServiceState>> states_;
  std::map<std::string, dart::msg::ServiceStatus> last_;
  int alive_ = 0;
  int not_alive_ = 0;
  std::unique_ptr<Subscriber<dart::msg::ServiceStatusPubSubType>> reader_;
};

}  // namespace dart::dds::testing
