#include "maglev/runtime/dds_context.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <chrono>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "maglev/security/check.hpp"
#include "maglev/security/fastdds_properties.hpp"

namespace maglev::runtime {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {
namespace rtps = eprosima::fastrtps::rtps;
using namespace maglev::deployment;

// Fast DDS probes participant ids 0..N-1 at each unicast peer (its default N is 4): enough for
// the processes of a run on one host, with room for a second launch.
constexpr std::uint32_t kPeerParticipantIds = 32;

// DDS-Security: fail closed — the identity's files are checked (check_security_files throws
// naming the file and what is wrong) before the builtin plugins are given them.
void apply_security(DomainParticipantQos& qos, const std::filesystem::path& dir,
                    const std::string& identity) {
  const auto files = security::check_security_files(dir, identity);
  for (const auto& [name, value] : security::fastdds_security_properties(files))
    qos.properties().properties().emplace_back(name, value);
}

rtps::Locator_t udp_locator(const std::string& address, std::uint16_t port) {
  rtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(locator, address);
  locator.port = port;  // 0: the domain's well-known port for each participant id
  return locator;
}

// The run's transports and discovery (DdsSettings) on top of the XML profile's timing.
void apply_transport(DomainParticipantQos& qos, const DdsSettings& settings, DiscoveryRole role) {
  auto& transport = qos.transport();
  transport.use_builtin_transports = false;
  transport.user_transports.clear();
  const bool local = settings.transport == TransportProfile::kLocal;
  if (local || settings.shared_memory)
    transport.user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  const std::vector<std::string> addresses =
      local ? std::vector<std::string>{"127.0.0.1"} : resolve_interfaces(settings.interfaces);
  udp->interfaceWhiteList = addresses;  // empty: every interface
  // Fast DDS sends to a peer whose address is one of this host's own through loopback (a
  // discovery server on the clock's host, a second process on it): loopback must be allowed
  // too, or those messages are silently dropped. It never leaves the host.
  if (!addresses.empty() &&
      std::find(addresses.begin(), addresses.end(), "127.0.0.1") == addresses.end())
    udp->interfaceWhiteList.push_back("127.0.0.1");
  if (settings.transport == TransportProfile::kPeers)
    udp->maxInitialPeersRange = kPeerParticipantIds;
  transport.user_transports.push_back(udp);

  auto& builtin = qos.wire_protocol().builtin;
  switch (settings.transport) {
    case TransportProfile::kLocal:
    case TransportProfile::kLan:
      break;  // simple discovery: multicast on the allowed interfaces (and shared memory)
    case TransportProfile::kPeers:
      // Unicast only: our own metatraffic locators, no multicast, the peers probed directly.
      for (const auto& address : addresses)
        builtin.metatrafficUnicastLocatorList.push_back(udp_locator(address, 0));
      if (addresses.empty())
        for (const auto& i : host_interfaces())
          builtin.metatrafficUnicastLocatorList.push_back(udp_locator(i.address, 0));
      for (const auto& peer : settings.peers)
        builtin.initialPeersList.push_back(udp_locator(peer.address, peer.port));
      break;
    case TransportProfile::kDiscoveryServer: {
      auto& discovery = builtin.discovery_config;
      discovery.discoveryProtocol = role == DiscoveryRole::kSuperClient
                                        ? rtps::DiscoveryProtocol_t::SUPER_CLIENT
                                        : rtps::DiscoveryProtocol_t::CLIENT;
      // Clients ping their servers every 50 ms until matched (450 ms by default): start-up
      // in ≈ 0.25 s instead of ≈ 0.9 s (../shared/reference/fastdds_notes.md).
      discovery.discoveryServer_client_syncperiod = eprosima::fastrtps::Duration_t(0, 50'000'000);
      for (const auto& server : settings.discovery_servers) {
        eprosima::fastdds::rtps::RemoteServerAttributes remote;
        eprosima::fastdds::rtps::get_server_client_default_guidPrefix(static_cast<int>(server.id),
                                                                      remote.guidPrefix);
        remote.metatrafficUnicastLocatorList.push_back(
            udp_locator(server.endpoint.address, server.endpoint.port));
        discovery.m_DiscoveryServers.push_back(remote);
      }
      break;
    }
  }
}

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

// Every match of this participant's writers and readers, and the names of the participants
// they are matched with. Entities without a listener of their own for matches (all of ours)
// report them here.
class DdsContext::Matches final : public DomainParticipantListener {
 public:
  void on_participant_discovery(
      DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const std::lock_guard lock(mutex_);
    const auto prefix = info.info.m_guid.guidPrefix;
    if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT)
      names_.erase(prefix);
    else
      names_[prefix] = info.info.m_participantName.to_string();
  }
  void on_publication_matched(DataWriter* writer, const PublicationMatchedStatus& status) override {
    record(readers_of_[writer], status.last_subscription_handle, status.current_count_change);
  }
  void on_subscription_matched(DataReader* reader,
                               const SubscriptionMatchedStatus& status) override {
    record(writers_of_[reader], status.last_publication_handle, status.current_count_change);
  }

  std::vector<std::string> names(const void* entity, bool writer) const {
    const std::lock_guard lock(mutex_);
    std::vector<std::string> found;
    const auto& table = writer ? readers_of_ : writers_of_;
    const auto matched = table.find(entity);
    if (matched == table.end()) return found;
    for (const auto& guid : matched->second) {
      const auto name = names_.find(guid.guidPrefix);
      found.push_back(name == names_.end() ? "?" : name->second);
    }
    return found;
  }

 private:
  using Guid = eprosima::fastrtps::rtps::GUID_t;
  void record(std::set<Guid>& set, const InstanceHandle_t& handle, int change) {
    const std::lock_guard lock(mutex_);
    const Guid guid = eprosima::fastrtps::rtps::iHandle2GUID(handle);
    if (change > 0)
      set.insert(guid);
    else if (change < 0)
      set.erase(guid);
  }
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, std::string> names_;
  std::map<const void*, std::set<Guid>> readers_of_;  // per writer
  std::map<const void*, std::set<Guid>> writers_of_;  // per reader
};

std::vector<std::string> DdsContext::matched_reader_participants(const DataWriter* writer) const {
  return matches_->names(writer, true);
}

std::vector<std::string> DdsContext::matched_writer_participants(const DataReader* reader) const {
  return matches_->names(reader, false);
}

DdsContext::DdsContext(const std::string& participant_name, const DdsSettings& settings,
                       DiscoveryRole role, const std::string& security_identity)
    : matches_(std::make_unique<Matches>()), data_sharing_(settings.data_sharing) {
  const auto& qos_file = settings.qos_file;
  load_profiles_once(qos_file);
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipantQos participant_qos;
  if (factory->get_participant_qos_from_profile("maglev_participant", participant_qos) !=
      ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("QoS file " + qos_file.string() +
                             " has no participant profile 'maglev_participant'");
  participant_qos.name(participant_name);
  apply_transport(participant_qos, settings, role);
  if (!settings.security_dir.empty())
    apply_security(participant_qos, settings.security_dir,
                   security_identity.empty() ? participant_name : security_identity);
  participant_ = factory->create_participant(
      static_cast<DomainId_t>(settings.domain_id), participant_qos, matches_.get(),
      StatusMask::publication_matched() << StatusMask::subscription_matched());
  if (participant_ == nullptr)
    throw std::runtime_error("cannot create a DDS participant on domain " +
                             std::to_string(settings.domain_id) + " (transport " +
                             std::string(profile_name(settings.transport)) + ")");

  PublisherQos publisher_qos = participant_->get_default_publisher_qos();
  const std::string partition = run_partition(settings);
  publisher_qos.partition().push_back(partition.c_str());
  publisher_ = participant_->create_publisher(publisher_qos);
  SubscriberQos subscriber_qos = participant_->get_default_subscriber_qos();
  subscriber_qos.partition().push_back(partition.c_str());
  subscriber_ = participant_->create_subscriber(subscriber_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr)
    throw std::runtime_error("cannot create the DDS publisher/subscriber");
}

DdsContext::~DdsContext() {
  if (participant_ == nullptr) return;
  if (!shared_readers_.empty()) quiesce_shared_readers();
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
  if (data_sharing_ && profile == kDataWriterProfile) qos.data_sharing().automatic();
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
  const bool shared = data_sharing_ && profile == kDataReaderProfile;
  if (shared) qos.data_sharing().automatic();
  DataReader* reader = subscriber_->create_datareader(topic, qos, listener, mask);
  if (reader == nullptr)
    throw std::runtime_error("cannot create a DataReader on " + topic->get_name());
  if (shared) shared_readers_.push_back(reader);
  return reader;
}

// Fast DDS 2.9.1's data-sharing listener spins forever when its reader rejects a sample, and
// a reader being deleted rejects every one (StatefulReader::processDataMsg returns false once
// it is not alive; DataSharingListener::process_new_data retries the same payload without
// checking that it was told to stop, so the deletion's join never returns: eProsima/Fast-DDS
// #6490). A sample can only arrive from a matched writer: so first our writers go (the other
// processes' readers then unmatch them), then we wait until no writer is matched with any of
// our data-sharing readers, and only then delete them. A peer that is gone without unmatching
// (killed: its lease has not expired) writes nothing; the wait ends after kQuiesce anyway.
void DdsContext::quiesce_shared_readers() {
  constexpr auto kQuiesce = std::chrono::seconds(2);
  publisher_->delete_contained_entities();
  const auto deadline = std::chrono::steady_clock::now() + kQuiesce;
  const auto any_matched = [this] {
    return std::any_of(shared_readers_.begin(), shared_readers_.end(), [](DataReader* reader) {
      SubscriptionMatchedStatus status;
      reader->get_subscription_matched_status(status);
      return status.current_count > 0;
    });
  };
  while (any_matched() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

}  // namespace maglev::runtime
