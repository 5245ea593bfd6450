#pragma once
// A Fast DDS 2.9.1 participant for the security tests and maglev-bench-security, made as the
// runtime will make it: the shipped QoS profiles, the run's partition on its publisher and
// subscriber, the dds.sec.* properties of a checked identity (or none: an unsecured
// participant) — and confined to this machine: shared memory plus UDP on 127.0.0.1 only,
// discovery by unicast to 127.0.0.1.

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include "maglev/security/check.hpp"
#include "maglev/security/fastdds_properties.hpp"

namespace maglev::security::test {

namespace dds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

inline const char* kDataWriterProfile = "maglev_data_writer";
inline const char* kDataReaderProfile = "maglev_data_reader";
inline const char* kControlWriterProfile = "maglev_control_writer";
inline const char* kControlReaderProfile = "maglev_control_reader";

inline void load_project_qos() {
  static std::once_flag once;
  std::call_once(once, [] {
    const auto file =
        std::filesystem::path(MAGLEV_SOURCE_DIR) / "services/runtime/qos/maglev_qos.xml";
    if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file.string()) !=
        ReturnCode::RETCODE_OK)
      throw std::runtime_error("cannot load " + file.string());
  });
}

// Polls `done` every 5 ms until it holds or `timeout` passes; returns whether it held.
inline bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// The participant ids of this process on one host: unicast discovery reaches ids < kPeerIds
// only, and Fast DDS numbers participants per process across domains. The lowest free id is
// handed out and given back when its participant is deleted — except the id of a participant
// Fast DDS refused to create, which 2.9.1 keeps taken.
class ParticipantIds {
 public:
  static constexpr std::uint32_t kPeerIds = 32;
  static int acquire() {
    const std::lock_guard lock(mutex());
    for (int id = 0; id < static_cast<int>(kPeerIds); ++id)
      if (taken().insert(id).second) return id;
    throw std::logic_error("more live participants than ParticipantIds::kPeerIds");
  }
  static void release(int id) {
    const std::lock_guard lock(mutex());
    taken().erase(id);
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::set<int>& taken() {
    static std::set<int> ids;
    return ids;
  }
};

class TestParticipant {
 public:
  // Unsecured when `files` is empty; created() is false when Fast DDS refuses to create it.
  // The participant id from ParticipantIds, or `id` when given (processes sharing a domain
  // must each give their own).
  TestParticipant(int domain, const std::string& name, const std::optional<SecurityFiles>& files,
                  const std::string& partition, std::optional<int> id = std::nullopt)
      : id_(id.value_or(-1)) {
    if (!id) id_ = ParticipantIds::acquire();
    load_project_qos();
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile("maglev_participant", qos) !=
        ReturnCode::RETCODE_OK)
      throw std::runtime_error("no participant profile");
    qos.name(name);
    qos.wire_protocol().participant_id = id_;
    qos.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList = {"127.0.0.1"};
    udp->maxInitialPeersRange = ParticipantIds::kPeerIds;
    qos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    qos.transport().user_transports.push_back(udp);
    eprosima::fastrtps::rtps::Locator_t peer;
    peer.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
    qos.wire_protocol().builtin.initialPeersList.push_back(peer);
    if (files)
      for (const auto& [key, value] : fastdds_security_properties(*files))
        qos.properties().properties().emplace_back(key, value);
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(domain), qos);
    if (participant_ == nullptr) return;
    pooled_ = !id;
    dds::PublisherQos publisher_qos = participant_->get_default_publisher_qos();
    dds::SubscriberQos subscriber_qos = participant_->get_default_subscriber_qos();
    if (!partition.empty()) {
      publisher_qos.partition().push_back(partition.c_str());
      subscriber_qos.partition().push_back(partition.c_str());
    }
    publisher_ = participant_->create_publisher(publisher_qos);
    subscriber_ = participant_->create_subscriber(subscriber_qos);
    if (publisher_ == nullptr || subscriber_ == nullptr)
      throw std::runtime_error("cannot create the publisher/subscriber of " + name);
  }
  ~TestParticipant() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    if (pooled_) ParticipantIds::release(id_);
  }
  TestParticipant(const TestParticipant&) = delete;
  TestParticipant& operator=(const TestParticipant&) = delete;

  bool created() const { return participant_ != nullptr; }

  // A writer on `topic`, or null when access control refuses it.
  dds::DataWriter* writer(const std::string& topic, const dds::TypeSupport& type,
                          const std::string& profile = kDataWriterProfile) {
    if (!created()) throw std::logic_error("no participant");
    dds::DataWriterQos qos;
    if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK)
      throw std::runtime_error("no profile " + profile);
    return publisher_->create_datawriter(this->topic(topic, type), qos);
  }
  dds::DataReader* reader(const std::string& topic, const dds::TypeSupport& type,
                          const std::string& profile = kDataReaderProfile,
                          dds::DataReaderListener* listener = nullptr) {
    if (!created()) throw std::logic_error("no participant");
    dds::DataReaderQos qos;
    if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK)
      throw std::runtime_error("no profile " + profile);
    return subscriber_->create_datareader(
        this->topic(topic, type), qos, listener,
        listener == nullptr ? dds::StatusMask::none() : dds::StatusMask::data_available());
  }

 private:
  dds::Topic* topic(const std::string& name, const dds::TypeSupport& type) {
    if (const auto found = topics_.find(name); found != topics_.end()) return found->second;
    dds::TypeSupport registered = type;
    if (participant_->find_type(type.get_type_name()).empty())
      registered.register_type(participant_);
    dds::Topic* created = participant_->create_topic(name, type.get_type_name(),
                                                     participant_->get_default_topic_qos());
    if (created == nullptr) throw std::runtime_error("cannot create the topic " + name);
    topics_.emplace(name, created);
    return created;
  }

  int id_;
  bool pooled_ = false;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, dds::Topic*> topics_;
};

inline int matched(dds::DataWriter* writer) {
  dds::PublicationMatchedStatus status;
  writer->get_publication_matched_status(status);
  return status.current_count;
}

inline int matched(dds::DataReader* reader) {
  dds::SubscriptionMatchedStatus status;
  reader->get_subscription_matched_status(status);
  return status.current_count;
}

}  // namespace maglev::security::test
