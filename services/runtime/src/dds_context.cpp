#include "maglev/runtime/dds_context.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <mutex>
#include <stdexcept>

namespace maglev::runtime {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::string run_partition(std::uint32_t run_id) {
  return "maglev-run-" + std::to_string(run_id);
}

namespace {
void load_profiles_once(const std::filesystem::path& qos_file) {
  static std::once_flag loaded;
  static bool ok = false;
  std::call_once(loaded, [&] {
    ok = DomainParticipantFactory::get_instance()->load_XML_profiles_file(qos_file.string()) ==
         ReturnCode_t::RETCODE_OK;
  });
  if (!ok) throw std::runtime_error("cannot load the QoS profile file " + qos_file.string());
}
}  // namespace

DdsContext::DdsContext(const std::string& participant_name, std::uint32_t domain_id,
                       std::uint32_t run_id, const std::filesystem::path& qos_file) {
  load_profiles_once(qos_file);
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipantQos participant_qos;
  if (factory->get_participant_qos_from_profile("maglev_participant", participant_qos) !=
      ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("QoS file " + qos_file.string() +
                             " has no participant profile 'maglev_participant'");
  participant_qos.name(participant_name);
  participant_ = factory->create_participant(static_cast<DomainId_t>(domain_id), participant_qos);
  if (participant_ == nullptr)
    throw std::runtime_error("cannot create a DDS participant on domain " +
                             std::to_string(domain_id));

  PublisherQos publisher_qos = participant_->get_default_publisher_qos();
  publisher_qos.partition().push_back(run_partition(run_id).c_str());
  publisher_ = participant_->create_publisher(publisher_qos);
  SubscriberQos subscriber_qos = participant_->get_default_subscriber_qos();
  subscriber_qos.partition().push_back(run_partition(run_id).c_str());
  subscriber_ = participant_->create_subscriber(subscriber_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr)
    throw std::runtime_error("cannot create the DDS publisher/subscriber");
}

DdsContext::~DdsContext() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

Topic* DdsContext::topic(const std::string& name, const TypeSupport& type) {
  if (const auto found = topics_.find(name); found != topics_.end()) return found->second;
  TypeSupport registered = type;
  if (participant_->find_type(type.get_type_name()).empty()) registered.register_type(participant_);
  Topic* created =
      participant_->create_topic(name, type.get_type_name(), participant_->get_default_topic_qos());
  if (created == nullptr) throw std::runtime_error("cannot create DDS topic " + name);
  topics_.emplace(name, created);
  return created;
}

DataWriter* DdsContext::create_writer(Topic* topic, const std::string& profile,
                                      DataWriterListener* listener, const StatusMask& mask) {
  DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("QoS profile '" + profile + "' not found");
  DataWriter* writer = publisher_->create_datawriter(topic, qos, listener, mask);
  if (writer == nullptr)
    throw std::runtime_error("cannot create a DataWriter on " + topic->get_name());
  return writer;
}

DataReader* DdsContext::create_reader(Topic* topic, const std::string& profile,
                                      DataReaderListener* listener, const StatusMask& mask) {
  DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("QoS profile '" + profile + "' not found");
  DataReader* reader = subscriber_->create_datareader(topic, qos, listener, mask);
  if (reader == nullptr)
    throw std::runtime_error("cannot create a DataReader on " + topic->get_name());
  return reader;
}

}  // namespace maglev::runtime
