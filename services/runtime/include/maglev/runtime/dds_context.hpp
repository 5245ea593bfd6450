#pragma once
// Owns one process's DDS entities: the participant (from the shipped XML profile, with the
// transports and discovery of the run's DdsSettings, and DDS-Security when it names a lab's
// security directory), one publisher and one subscriber in the
// run's partition, and every topic. Deletes them all, in reverse order, when it goes.
// Listeners passed in must outlive the context. With DdsSettings::data_sharing the lockstep
// data profiles use Fast DDS data-sharing between processes of one host, and the teardown
// waits for the readers' writers to go first (quiesce_shared_readers).

#include <cstdint>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "maglev/core/topics.hpp"
#include "maglev/deployment/dds_settings.hpp"

namespace maglev::runtime {

using deployment::DdsSettings;
using deployment::DiscoveryRole;

using topics::kGrantTopic;
using topics::status_topic;  // each participant reports on a topic of its own
inline constexpr const char* kDataWriterProfile = "maglev_data_writer";
inline constexpr const char* kDataReaderProfile = "maglev_data_reader";
// Best effort: a writer never waits for, repairs for or keeps anything for such a reader.
inline constexpr const char* kObserverReaderProfile = "maglev_observer_reader";
inline constexpr const char* kControlWriterProfile = "maglev_control_writer";
inline constexpr const char* kControlReaderProfile = "maglev_control_reader";

class DdsContext {
 public:
  // With settings.security_dir set, the participant authenticates as `security_identity`
  // ("" = its own name; observers such as the monitor and the live server use "observer"):
  // its files are checked first, and a missing or bad one throws security::SecurityError
  // naming the file, before anything joins the domain.
  DdsContext(const std::string& participant_name, const DdsSettings& settings,
             DiscoveryRole role = DiscoveryRole::kClient,
             const std::string& security_identity = {});
  ~DdsContext();
  DdsContext(const DdsContext&) = delete;
  DdsContext& operator=(const DdsContext&) = delete;

  // The topic of that name, created (and its type registered) on first use.
  eprosima::fastdds::dds::Topic* topic(const std::string& name,
                                       const eprosima::fastdds::dds::TypeSupport& type);
  eprosima::fastdds::dds::DataWriter* create_writer(
      eprosima::fastdds::dds::Topic* topic, const std::string& profile,
      eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::none());
  eprosima::fastdds::dds::DataReader* create_reader(
      eprosima::fastdds::dds::Topic* topic, const std::string& profile,
      eprosima::fastdds::dds::DataReaderListener* listener,
      const eprosima::fastdds::dds::StatusMask& mask);
  eprosima::fastdds::dds::DomainParticipant& participant() { return *participant_; }

  // The names of the participants whose readers are matched with `writer` (whose writers with
  // `reader`), as they announced themselves ("?" for one not discovered yet). Readiness counts
  // the scenario's own consumers by name, so a monitor or viewer on the same topic never
  // stands in for one.
  std::vector<std::string> matched_reader_participants(
      const eprosima::fastdds::dds::DataWriter* writer) const;
  std::vector<std::string> matched_writer_participants(
      const eprosima::fastdds::dds::DataReader* reader) const;

 private:
  class Matches;
  void quiesce_shared_readers();

  std::unique_ptr<Matches> matches_;  // outlives the participant (its listener)
  bool data_sharing_ = false;
  std::vector<eprosima::fastdds::dds::DataReader*> shared_readers_;  // data-sharing readers
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace maglev::runtime
